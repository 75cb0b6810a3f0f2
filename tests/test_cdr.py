"""The nodes' CDR codec writes what rclpy's serialization reads and reads what it writes,
for every graph message, whatever the length of the header's frame id (which shifts the
alignment of everything after it)."""

import math
import random

import pytest
from rclpy.serialization import deserialize_message, serialize_message
from std_msgs.msg import String
from swqa_msgs.msg import (ControlCommand, ControllerStatus, MeasuredState, PlantState,
                           ReferenceState)

from swqa_graph.cdr import CdrCodec, MalformedMessage
from swqa_graph.conversions import decode_command, plant_state_cdr, plant_state_to_msg

TYPES = [PlantState, MeasuredState, ControlCommand, ControllerStatus, ReferenceState]


def random_record(codec, frame_id, rng):
    """A Record of ``codec``'s type with random values of each field's type."""
    values = []
    for name, default in zip(codec.Record._fields, codec.from_msg(codec.msg_class())):
        if name == "header_frame_id":
            values.append(frame_id)
        elif isinstance(default, str):                  # the other strings: any text
            values.append(rng.choice(["", "trim,feedback,rejection", "fixed_wing", "é"]))
        elif isinstance(default, bool):
            values.append(rng.random() < 0.5)
        elif isinstance(default, float):
            values.append(rng.uniform(-1e6, 1e6))
        elif isinstance(default, tuple):
            values.append(tuple(rng.uniform(-1.0, 1.0) for _ in default))
        elif name == "header_stamp_sec":
            values.append(rng.randrange(-2**31, 2**31))
        else:                                           # unsigned integers
            values.append(rng.randrange(0, 2**32))
    return codec.Record._make(values)


@pytest.mark.parametrize("msg_class", TYPES, ids=lambda t: t.__name__)
@pytest.mark.parametrize("frame_id", ["", "a", "body", "earth", "abcdefg", "x" * 13, "Zürich"])
def test_codec_agrees_with_rclpy_serialization(msg_class, frame_id):
    codec = CdrCodec(msg_class)
    rng = random.Random(f"{msg_class.__name__}{frame_id}")
    for _ in range(20):
        record = random_record(codec, frame_id, rng)
        msg = codec.to_msg(record)
        ours = codec.encode(record)
        assert deserialize_message(ours, msg_class) == msg
        theirs = serialize_message(msg)
        assert len(ours) == len(theirs)
        assert codec.decode(theirs) == record
        assert codec.from_msg(msg) == record


def test_codec_keeps_special_floats():
    codec = CdrCodec(ControlCommand)
    msg = ControlCommand(thrust=math.nan, pitch_moment=-math.inf, part_names="trim")
    msg.part_thrust[0] = 5e-324
    back = decode_command(serialize_message(codec.to_msg(codec.from_msg(msg))))
    assert math.isnan(back.thrust) and back.pitch_moment == -math.inf
    assert back.part_thrust[0] == 5e-324 and back.part_names == "trim"


def test_plant_publishes_the_bytes_of_its_message():
    """What the plant node publishes (plant_state_cdr) reads back, through rclpy, as the
    message plant_state_to_msg builds from the same values."""
    from swqa_core.scenario import load_scenario
    from swqa_core.sim.plant import initial_state
    sc = load_scenario("S2")
    model = sc.model()
    state = initial_state(sc.reference_path(model).sample(0.0))
    from swqa_core.sim.plant import PeriodReport
    health = {"rejected": 3, "foreign": 2, "late": 1, "stale": True}
    period = PeriodReport(15.5, -0.01, True, 16.0, -0.02, 15.4, -0.01, True, False, False, True)
    args = (42, 0.21, state, model.air_data(state, (0.5, -0.1)), (0.5, -0.1), period,
            (0.3, -0.2), health)
    msg = deserialize_message(plant_state_cdr(*args), PlantState)
    assert msg == plant_state_to_msg(*args)
    assert (msg.sequence, msg.t, msg.commands_rejected, msg.command_stale) == (42, 0.21, 3, True)
    assert msg.header.frame_id == "earth" and msg.header.stamp.nanosec == 210_000_000


@pytest.mark.parametrize("data", [
    b"",                                                  # empty
    b"\x00\x01\x00\x00\x05",                              # truncated
    b"\x00\x00\x00\x00" + bytes(80),                      # big-endian encapsulation
    b"\x00\x01\x00\x00" + bytes(8) + b"\xff\xff\xff\x7f" + bytes(80),  # string too long
    b"\x00\x01\x00\x00" + bytes(8) + b"\x02\x00\x00\x00ab" + bytes(80),  # no NUL
])
def test_malformed_bytes_are_rejected(data):
    with pytest.raises(MalformedMessage):
        decode_command(data)


def test_codec_reads_the_scenario_string():
    """The recorder reads /swqa/scenario (std_msgs/String) with the same codec."""
    text = "name: S2\npath: {t_N: 5.0}\n" + "x" * 1000
    assert CdrCodec(String).decode(serialize_message(String(data=text))).data == text


def test_the_status_constants_are_the_cores_laws_and_phases():
    """ControllerStatus.law and .phase carry the core's names: the message's LAW_* and
    PHASE_* constants are exactly swqa_core's LAWS and PHASES, and a status built by
    the controller's conversion carries one of them."""
    from swqa_msgs.msg import ControllerStatus
    from swqa_core.control.base import PHASES
    from swqa_core.control.factory import LAWS
    from swqa_core.scenario import load_scenario
    from swqa_graph.conversions import STATUS_CODEC, status_record

    def constants(prefix):
        return {getattr(ControllerStatus, n) for n in dir(ControllerStatus)
                if n.startswith(prefix) and n.isupper()}

    assert constants("LAW_") == set(LAWS)
    assert constants("PHASE_") == set(PHASES)
    sc = load_scenario("S2")
    from swqa_core.control.factory import make_controller
    law = make_controller(sc, 1.0 / sc.simulation.control_rate)
    ref = sc.reference_path().sample(0.0)
    cmd = law.step(0.0, (0.0, 0.0, 0.0, -1.0, 1.5707963267948966, 0.0), ref)
    record = STATUS_CODEC.decode(STATUS_CODEC.encode(
        status_record(cmd, 0, 0.0, sc.controller.law, 0.0)))
    assert record.law == ControllerStatus.LAW_LQ and record.phase == ControllerStatus.PHASE_TRACK
