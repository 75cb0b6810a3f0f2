"""Conversions between swqa_core objects and swqa_msgs messages (float64 both ways,
so a round trip is exact).

The nodes publish and take CDR bytes through the CdrCodec of each type (``*_cdr`` and
``decode_*``): rclpy's per-field message conversion was the largest cost of a lock-step
step. A decoded message is a Record with the message's top-level field names, so
``msg_to_state`` and ``msg_to_reference`` read a Record and an rclpy message alike. The
``*_to_msg`` functions build the rclpy messages of the same values, for tests and tools.
"""

from builtin_interfaces.msg import Time
from swqa_msgs.msg import (ControlCommand, ControllerStatus, MeasuredState, PlantState,
                           ReferenceState)

from swqa_core.design.reference import MESSAGE_FIELDS, ReferenceSample
from swqa_graph.cdr import CdrCodec, MalformedMessage

__all__ = ["stamp", "reference_to_msg", "msg_to_reference", "plant_state_to_msg",
           "measured_state_to_msg", "msg_to_state", "reference_cdr", "plant_state_cdr",
           "measured_state_cdr", "command_cdr", "status_cdr", "decode_reference",
           "decode_plant_state", "decode_measured_state", "decode_command",
           "decode_or_reject", "MalformedMessage"]

REFERENCE_CODEC = CdrCodec(ReferenceState)
PLANT_STATE_CODEC = CdrCodec(PlantState)
MEASURED_STATE_CODEC = CdrCodec(MeasuredState)
COMMAND_CODEC = CdrCodec(ControlCommand)
STATUS_CODEC = CdrCodec(ControllerStatus)

decode_reference = REFERENCE_CODEC.decode
decode_plant_state = PLANT_STATE_CODEC.decode
decode_measured_state = MEASURED_STATE_CODEC.decode
decode_command = COMMAND_CODEC.decode


def decode_or_reject(decode, data, reject, what):
    """``decode(data)``, or None after ``reject(reason)`` when the bytes are malformed."""
    try:
        return decode(data)
    except MalformedMessage as exc:
        reject(f"malformed {what} ({exc})")
        return None

def _stamp_ns(t):
    ns = int(round(t * 1e9))
    return ns // 1_000_000_000, ns % 1_000_000_000


def stamp(t):
    """builtin_interfaces/Time of t [s] (t >= 0), rounded to the nanosecond."""
    sec, nanosec = _stamp_ns(t)
    return Time(sec=sec, nanosec=nanosec)


def _header(t, frame_id):
    sec, nanosec = _stamp_ns(t)
    return {"header_stamp_sec": sec, "header_stamp_nanosec": nanosec,
            "header_frame_id": frame_id}


def reference_record(ref, sequence):
    """The ReferenceState Record of a swqa_core ReferenceSample at tick ``sequence``."""
    fields = {fld: getattr(ref, attr) for attr, fld in MESSAGE_FIELDS.items()}
    return REFERENCE_CODEC.Record(**_header(ref.t, "earth"), sequence=sequence, **fields)


def reference_cdr(ref, sequence):
    return REFERENCE_CODEC.encode(reference_record(ref, sequence))


def reference_to_msg(ref, sequence):
    return REFERENCE_CODEC.to_msg(reference_record(ref, sequence))


def msg_to_reference(msg):
    """The ReferenceSample of a ReferenceState (message or Record)."""
    return ReferenceSample(**{attr: getattr(msg, fld) for attr, fld in MESSAGE_FIELDS.items()})


def plant_state_record(sequence, t, state, air, applied, disturbance, health):
    """PlantState Record of tick ``sequence``; ``air`` an AeroSample, ``applied`` (F, Tq)
    held over the period that ended at t, ``disturbance`` (dx, dz), ``health`` a dict of
    counters."""
    x, z, x_dot, z_dot, pitch, pitch_rate = (float(v) for v in state)
    return PLANT_STATE_CODEC.Record(
        **_header(t, "earth"), sequence=sequence, t=t, x=x, z=z, x_dot=x_dot, z_dot=z_dot,
        pitch=pitch, pitch_rate=pitch_rate, airspeed=air.speed,
        flight_path_angle=air.flight_path, angle_of_attack=air.alpha, lift=air.lift,
        drag=air.drag, aero_moment=air.moment, thrust=applied[0], pitch_moment=applied[1],
        disturbance_x=disturbance[0], disturbance_z=disturbance[1],
        commands_rejected=health["rejected"], commands_foreign=health["foreign"],
        commands_late=health["late"],
        command_stale=health["stale"], actuator_limited=health["limited"])


def plant_state_cdr(*args):
    return PLANT_STATE_CODEC.encode(plant_state_record(*args))


def plant_state_to_msg(*args):
    return PLANT_STATE_CODEC.to_msg(plant_state_record(*args))


def measured_state_record(sequence, t, state, sample_sequence):
    """MeasuredState Record of tick ``sequence``: ``state`` as the sensors report it, a
    measurement of the true state of tick ``sample_sequence``."""
    x, z, x_dot, z_dot, pitch, pitch_rate = (float(v) for v in state)
    return MEASURED_STATE_CODEC.Record(
        **_header(t, "earth"), sequence=sequence, t=t, sample_sequence=sample_sequence,
        x=x, z=z, x_dot=x_dot, z_dot=z_dot, pitch=pitch, pitch_rate=pitch_rate)


def measured_state_cdr(*args):
    return MEASURED_STATE_CODEC.encode(measured_state_record(*args))


def measured_state_to_msg(*args):
    return MEASURED_STATE_CODEC.to_msg(measured_state_record(*args))


def msg_to_state(msg):
    """The state tuple (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt) of a PlantState or a
    MeasuredState (message or Record)."""
    return (msg.x, msg.z, msg.x_dot, msg.z_dot, msg.pitch, msg.pitch_rate)


def command_record(out, sequence, t):
    """ControlCommand Record of a swqa_core ControlOutput answering state ``sequence``."""
    return COMMAND_CODEC.Record(
        **_header(t, "body"), sequence=sequence, thrust=out.thrust,
        pitch_moment=out.moment, trim_thrust=out.trim[0], trim_pitch_moment=out.trim[1],
        feedback_thrust=float(out.feedback[0]), feedback_pitch_moment=float(out.feedback[1]),
        rejection_thrust=float(out.rejection[0]),
        rejection_pitch_moment=float(out.rejection[1]))


def command_cdr(out, sequence, t):
    return COMMAND_CODEC.encode(command_record(out, sequence, t))


def status_record(out, sequence, t, margin, compute_time):
    return STATUS_CODEC.Record(
        **_header(t, ""), sequence=sequence,
        incremental_state=tuple(float(v) for v in out.x),
        filter_state=tuple(float(v) for v in out.filter_state), interval=out.interval,
        stability_margin=float(margin), compute_time=float(compute_time))


def status_cdr(*args):
    return STATUS_CODEC.encode(status_record(*args))
