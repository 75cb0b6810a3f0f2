"""What the autopilot baselines share: the cascaded loops pitch attitude -> rate -> moment
and multicopter altitude -> climb rate -> acceleration -> thrust, and the diagnostics of
their commands. SI units throughout.

Each loop is a small stepper with explicit state (integrator, previous measurement) and a
``reset()``; its gains are a frozen dataclass that each autopilot's section fills from its
own parameter names (control/px4.py, control/ardupilot.py). One implementation of each
formula, used by both baselines.
"""

import math
from dataclasses import dataclass
from typing import NamedTuple

from ..model.dynamics import wrap_angle

__all__ = ["PitchGains", "PitchControl", "VerticalGains", "VerticalControl", "clamp",
           "BaselineDetails", "HOVER_PITCH", "DEG"]

DEG = math.pi / 180.0           # [rad] per degree
HOVER_PITCH = math.pi / 2.0     # [rad] Theta of hover: the body axis vertical


class BaselineDetails(NamedTuple):
    """Diagnostics of a baseline command (both autopilot stand-ins)."""

    pitch_setpoint: float   # [rad] Theta_sp
    rate_setpoint: float    # [rad/s] q_sp of the attitude loop
    climb_setpoint: float   # [m/s] of the altitude loop or the energy hold (nan: none)
    airspeed: float         # [m/s] measured |(dX/dt, dZ/dt)|
    phase_time: float       # [s] since the phase began
    event: str              # why the last phase change happened ("" before any)


def clamp(value, low, high):
    """``value`` limited to [low, high]."""
    return low if value < low else high if value > high else value


@dataclass(frozen=True)
class PitchGains:
    """Gains of ``PitchControl``.

    angle_p : 1/s, attitude error -> rate setpoint.
    rate_max : rad/s, highest (nose-up) rate setpoint (inf: none).
    rate_min : rad/s, lowest (nose-down) rate setpoint; None: -rate_max.
    rate_p : N m s/rad; rate_i : N m/rad; rate_d : N m s^2/rad (on the measured rate).
    rate_ff : N m s/rad, moment per rad/s of rate setpoint.
    integrator_limit : N m, limit of |integrator| (inf: none).
    setpoint_rate_ff : add the attitude setpoint's own rate to the rate setpoint.
    """

    angle_p: float
    rate_max: float
    rate_p: float
    rate_i: float
    rate_d: float = 0.0
    rate_ff: float = 0.0
    integrator_limit: float = math.inf
    setpoint_rate_ff: bool = False
    rate_min: float = None

    def __post_init__(self):
        if self.rate_min is None:
            object.__setattr__(self, "rate_min", -self.rate_max)


class PitchControl:
    """Pitch attitude P loop around a rate PID, producing the pitch moment:

        q_sp = clamp(K_a wrap(Theta_sp - Theta) + [dTheta_sp/dt], q_min, q_max)
        Tq   = K_p (q_sp - q) + I - K_d dq/dt + K_ff q_sp
        I   <- clamp(I + K_i (q_sp - q) dt, -I_max, I_max)        (after the output)

    with dq/dt the backward difference of the measured rate q over the period dt (zero at
    the first step). Theta in rad, rates in rad/s, Tq in N m.
    """

    def __init__(self, gains, dt):
        self.gains = gains
        self.dt = float(dt)
        self.reset()

    def reset(self):
        """Integrator zero, no previous rate."""
        self.integrator = 0.0
        self.previous_rate = None

    def step(self, pitch_setpoint, pitch, rate, setpoint_rate=0.0):
        """(Tq [N m], q_sp [rad/s]) for the setpoint and measured pitch [rad], rate [rad/s]."""
        g = self.gains
        rate_sp = g.angle_p * wrap_angle(pitch_setpoint - pitch)
        if g.setpoint_rate_ff:
            rate_sp += setpoint_rate
        rate_sp = clamp(rate_sp, g.rate_min, g.rate_max)
        error = rate_sp - rate
        rate_dot = 0.0 if self.previous_rate is None else (rate - self.previous_rate) / self.dt
        moment = g.rate_p * error + self.integrator - g.rate_d * rate_dot + g.rate_ff * rate_sp
        self.integrator = clamp(self.integrator + g.rate_i * error * self.dt,
                                -g.integrator_limit, g.integrator_limit)
        self.previous_rate = rate
        return moment, rate_sp


@dataclass(frozen=True)
class VerticalGains:
    """Gains and limits of ``VerticalControl``.

    position_p : 1/s, altitude error -> climb-rate correction.
    velocity_p : 1/s, climb-rate error -> vertical acceleration.
    velocity_i : 1/s^2, integral of the climb-rate error -> vertical acceleration.
    velocity_d : -, vertical acceleration (measured, by difference) -> acceleration.
    climb_max, sink_max : m/s, limits of the climb-rate setpoint.
    thrust_min, thrust_max : N, limits of the thrust.
    """

    position_p: float
    velocity_p: float
    velocity_i: float
    velocity_d: float
    climb_max: float
    sink_max: float
    thrust_min: float
    thrust_max: float


class VerticalControl:
    """Multicopter altitude loop: altitude h = -Z [m] and climb rate -dZ/dt [m/s] -> thrust.

        w_sp = clamp(w_ff + K_h (h_sp - h), -w_sink, w_climb)
        a_sp = a_ff + K_w (w_sp - w) + I - K_d dw/dt
        F    = clamp(F_hover (1 + a_sp / g), F_min, F_max)
        I   <- I + K_i (w_sp - w) dt, unless F is at a limit the error pushes further

    w_ff [m/s] and a_ff [m/s^2] are the setpoint's climb rate and vertical acceleration
    (a multicopter trajectory setpoint carries both). The thrust is the collective along
    the body axis, scaled from the hover thrust
    F_hover [N] as a multicopter does; it is not divided by sin(Theta) (no tilt
    compensation: the transition's tilt is left to the integrator, as in PX4).
    """

    def __init__(self, gains, hover_thrust, gravity, dt):
        self.gains = gains
        self.hover_thrust = float(hover_thrust)
        self.gravity = float(gravity)
        self.dt = float(dt)
        self.reset()

    def reset(self):
        """Integrator zero, no previous climb rate."""
        self.integrator = 0.0
        self.previous_climb = None

    def step(self, altitude_setpoint, climb_feedforward, accel_feedforward, altitude, climb):
        """(F [N], F before the limits [N], w_sp [m/s]) for the setpoint (altitude [m],
        climb rate [m/s], vertical acceleration [m/s^2]) and the measured altitude [m] and
        climb rate [m/s]."""
        g = self.gains
        climb_sp = clamp(climb_feedforward + g.position_p * (altitude_setpoint - altitude),
                         -g.sink_max, g.climb_max)
        error = climb_sp - climb
        climb_dot = 0.0 if self.previous_climb is None else (climb - self.previous_climb) / self.dt
        accel_sp = (accel_feedforward + g.velocity_p * error + self.integrator
                    - g.velocity_d * climb_dot)
        unlimited = self.hover_thrust * (1.0 + accel_sp / self.gravity)
        thrust = clamp(unlimited, g.thrust_min, g.thrust_max)
        if not ((unlimited >= g.thrust_max and error > 0.0)
                or (unlimited <= g.thrust_min and error < 0.0)):
            self.integrator += g.velocity_i * error * self.dt
        self.previous_climb = climb
        return thrust, unlimited, climb_sp
