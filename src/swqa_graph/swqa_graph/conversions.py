"""Conversions between swqa_core objects and swqa_msgs messages (float64 both ways,
so a round trip is exact).

The nodes publish and take CDR bytes through the CdrCodec of each type (``*_cdr`` and
``decode_*``): rclpy's per-field message conversion was the largest cost of a lock-step
step. A decoded message is a Record with the message's top-level field names, so
``msg_to_state`` and ``msg_to_reference`` read a Record and an rclpy message alike. The
``*_to_msg`` functions build the rclpy messages of the same values, for tests and tools.
"""

import math

from builtin_interfaces.msg import Time
from rosgraph_msgs.msg import Clock
from swqa_msgs.msg import (ControlCommand, ControllerStatus, MeasuredState, PlantState,
                           ReferenceState)

from swqa_core.control.lq_bj import LQDetails
from swqa_core.design.reference import MESSAGE_FIELDS, ReferenceSample
from swqa_core.sim.plant import PeriodReport
from swqa_graph.cdr import CdrCodec, MalformedMessage

__all__ = ["stamp", "reference_to_msg", "msg_to_reference", "plant_state_to_msg",
           "measured_state_to_msg", "msg_to_state", "reference_cdr", "plant_state_cdr",
           "measured_state_cdr", "command_cdr", "status_cdr", "decode_reference",
           "decode_plant_state", "decode_measured_state", "decode_command",
           "decode_or_reject", "clock_cdr", "MalformedMessage"]

REFERENCE_CODEC = CdrCodec(ReferenceState)
PLANT_STATE_CODEC = CdrCodec(PlantState)
MEASURED_STATE_CODEC = CdrCodec(MeasuredState)
COMMAND_CODEC = CdrCodec(ControlCommand)
CLOCK_CODEC = CdrCodec(Clock)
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


def clock_cdr(t):
    """The rosgraph_msgs/Clock bytes of sim time t [s]."""
    sec, nanosec = _stamp_ns(t)
    return CLOCK_CODEC.encode(CLOCK_CODEC.Record(clock_sec=sec, clock_nanosec=nanosec))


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


def plant_state_record(sequence, t, state, air, wind, period, disturbance, health):
    """PlantState Record of tick ``sequence``: ``air`` the AeroSample in ``wind`` (wx, wz)
    at t, ``period`` the PeriodReport of the period that ended at t (None at tick 0),
    ``disturbance`` (dx, dz), ``health`` a dict of counters."""
    x, z, x_dot, z_dot, pitch, pitch_rate = (float(v) for v in state)
    p = period if period is not None else _NO_PERIOD
    return PLANT_STATE_CODEC.Record(
        **_header(t, "earth"), sequence=sequence, t=t, x=x, z=z, x_dot=x_dot, z_dot=z_dot,
        pitch=pitch, pitch_rate=pitch_rate, airspeed=air.speed,
        flight_path_angle=air.flight_path, angle_of_attack=air.alpha, lift=air.lift,
        drag=air.drag, aero_moment=air.moment, wind_x=wind[0], wind_z=wind[1],
        thrust=p.thrust, pitch_moment=p.moment, commanded_thrust=p.commanded_thrust,
        commanded_pitch_moment=p.commanded_moment, actual_thrust=p.actual_thrust,
        actual_pitch_moment=p.actual_moment,
        disturbance_x=disturbance[0], disturbance_z=disturbance[1],
        commands_rejected=health["rejected"], commands_foreign=health["foreign"],
        commands_late=health["late"], command_stale=health["stale"],
        thrust_clipped=p.thrust_clipped, moment_clipped=p.moment_clipped,
        thrust_rate_limited=p.thrust_rate_limited, moment_rate_limited=p.moment_rate_limited)


# Tick 0 follows no period: no command was held, and the one the body feels from t_0 on
# is not known yet (it answers this very state). Its input fields are NaN, not a value
# that reads as a thrust of 0 N; its flags false.
_NAN = float("nan")
_NO_PERIOD = PeriodReport(_NAN, _NAN, False, _NAN, _NAN, _NAN, _NAN, False, False, False,
                          False)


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


def _parts(cmd):
    names = [name for name, _, _ in cmd.parts]
    if len(names) > ControlCommand.MAX_PARTS:
        raise ValueError(f"a command has at most {ControlCommand.MAX_PARTS} parts, got {names}")
    pad = (0.0,) * (ControlCommand.MAX_PARTS - len(names))
    return (",".join(names), tuple(float(f) for _, f, _ in cmd.parts) + pad,
            tuple(float(m) for _, _, m in cmd.parts) + pad)


def command_record(cmd, sequence, t):
    """ControlCommand Record of a swqa_core Command answering measured state ``sequence``."""
    names, thrusts, moments = _parts(cmd)
    return COMMAND_CODEC.Record(
        **_header(t, "body"), sequence=sequence, thrust=cmd.thrust, pitch_moment=cmd.moment,
        part_names=names, part_thrust=thrusts, part_pitch_moment=moments)


def command_cdr(cmd, sequence, t):
    return COMMAND_CODEC.encode(command_record(cmd, sequence, t))


def status_record(cmd, sequence, t, law, compute_time, margin=0.0):
    """ControllerStatus Record of a Command: what every law has, the LQ law's diagnostics
    (LQDetails) or a baseline's (BaselineDetails) where the command has them."""
    d = cmd.details
    lq = isinstance(d, LQDetails)
    zeros = (0.0,) * 6
    return STATUS_CODEC.Record(
        **_header(t, ""), sequence=sequence, law=law, phase=cmd.phase,
        event=getattr(d, "event", ""), compute_time=float(compute_time),
        incremental_state=tuple(float(v) for v in d.x) if lq else zeros,
        filter_state=tuple(float(v) for v in d.filter_state) if lq else zeros,
        interval=d.interval if lq else 0, stability_margin=float(margin) if lq else 0.0,
        pitch_setpoint=float(getattr(d, "pitch_setpoint", math.nan)),
        climb_setpoint=float(getattr(d, "climb_setpoint", math.nan)))


def status_cdr(*args, **kwargs):
    return STATUS_CODEC.encode(status_record(*args, **kwargs))
