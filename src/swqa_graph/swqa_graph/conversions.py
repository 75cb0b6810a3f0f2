"""Conversions between swqa_core objects and swqa_msgs messages (float64 both ways,
so a round trip is exact)."""

import math

from builtin_interfaces.msg import Time
from swqa_msgs.msg import ControlCommand, ControllerStatus, PlantState, ReferenceState

from swqa_core.reference import ReferenceSample

__all__ = ["stamp", "reference_to_msg", "msg_to_reference", "plant_state_to_msg",
           "msg_to_state", "command_to_msg", "status_to_msg", "command_is_finite"]

# ReferenceSample attribute -> ReferenceState field.
_REF_FIELDS = {
    "t": "t", "speed": "speed", "gamma": "flight_path_angle", "speed_rate": "speed_rate",
    "gamma_rate": "flight_path_rate", "gamma_accel": "flight_path_accel", "X": "x",
    "Z": "z", "X_dot": "x_dot", "Z_dot": "z_dot", "X_ddot": "x_ddot", "Z_ddot": "z_ddot",
    "theta": "pitch", "theta_rate": "pitch_rate", "theta_accel": "pitch_accel",
    "alpha": "angle_of_attack", "thrust": "thrust", "moment": "pitch_moment",
    "lift": "lift", "drag": "drag", "aero_moment": "aero_moment", "interval": "interval",
    "frame_angle": "frame_angle",
}


def stamp(t):
    """builtin_interfaces/Time of t [s] (t >= 0), rounded to the nanosecond."""
    ns = int(round(t * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def reference_to_msg(ref, sequence):
    msg = ReferenceState()
    msg.header.stamp = stamp(ref.t)
    msg.header.frame_id = "earth"
    msg.sequence = sequence
    for attr, fld in _REF_FIELDS.items():
        setattr(msg, fld, getattr(ref, attr))
    return msg


def msg_to_reference(msg):
    return ReferenceSample(**{attr: getattr(msg, fld) for attr, fld in _REF_FIELDS.items()})


def plant_state_to_msg(sequence, t, state, air, applied, disturbance, health):
    """PlantState of tick ``sequence``; ``air`` an AeroSample, ``applied`` (F, Tq) held over
    the period that ended at t, ``disturbance`` (dx, dz), ``health`` a dict of counters."""
    msg = PlantState()
    msg.header.stamp = stamp(t)
    msg.header.frame_id = "earth"
    msg.sequence = sequence
    msg.t = t
    (msg.x, msg.z, msg.x_dot, msg.z_dot, msg.pitch, msg.pitch_rate) = state
    msg.airspeed, msg.flight_path_angle, msg.angle_of_attack = air.speed, air.flight_path, air.alpha
    msg.lift, msg.drag, msg.aero_moment = air.lift, air.drag, air.moment
    msg.thrust, msg.pitch_moment = applied
    msg.disturbance_x, msg.disturbance_z = disturbance
    msg.commands_rejected = health["rejected"]
    msg.commands_late = health["late"]
    msg.command_stale = health["stale"]
    msg.actuator_limited = health["limited"]
    return msg


def msg_to_state(msg):
    """The plant state tuple (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt) of a PlantState."""
    return (msg.x, msg.z, msg.x_dot, msg.z_dot, msg.pitch, msg.pitch_rate)


def command_to_msg(out, sequence, t):
    msg = ControlCommand()
    msg.header.stamp = stamp(t)
    msg.header.frame_id = "body"
    msg.sequence = sequence
    msg.thrust, msg.pitch_moment = out.thrust, out.moment
    msg.trim_thrust, msg.trim_pitch_moment = out.trim
    msg.feedback_thrust, msg.feedback_pitch_moment = (float(v) for v in out.feedback)
    msg.rejection_thrust, msg.rejection_pitch_moment = (float(v) for v in out.rejection)
    return msg


def status_to_msg(out, sequence, t, margin, compute_time):
    msg = ControllerStatus()
    msg.header.stamp = stamp(t)
    msg.sequence = sequence
    msg.incremental_state = [float(v) for v in out.x]
    msg.filter_state = [float(v) for v in out.filter_state]
    msg.interval = out.interval
    msg.stability_margin = float(margin)
    msg.compute_time = float(compute_time)
    return msg


def command_is_finite(msg):
    return math.isfinite(msg.thrust) and math.isfinite(msg.pitch_moment)
