"""What the autopilot baselines share below their phase logic: the pitch attitude -> rate
-> moment loops (PX4's P attitude loop, ArduPilot's shaped attitude target), the
multicopter vertical loop, PX4's first-order setpoint filter, ArduPilot's angle boost,
slew limits, the airspeed-rate estimate, and the diagnostics of their commands. SI units
throughout, plain floats (the baselines are flown one flight at a time).

Each loop is a small stepper with explicit state and a ``reset()``; its gains are a frozen
dataclass that each autopilot's section fills from its own parameter names
(control/px4.py, control/ardupilot.py). Where a formula is an autopilot's, its docstring
names the upstream file (PX4 v1.14.0 sources, ArduPilot master of 2024-08-27,
ArduPlane 4.6.0-dev: docs/baselines.md says which version each baseline mirrors).
"""

import math
from dataclasses import dataclass
from typing import NamedTuple

from ..model.dynamics import wrap_angle
from ..schema import ConstraintError

__all__ = ["PitchGains", "PitchControl", "RateGains", "RateControl", "VerticalGains",
           "VerticalControl", "AlphaFilter", "ShapedAttitude", "ShapingGains",
           "sqrt_controller", "input_shaping_angle", "angle_boost", "slew", "SpeedRate",
           "clamp", "ordered_keys", "BaselineDetails", "HOVER_PITCH", "DEG"]

DEG = math.pi / 180.0           # [rad] per degree
HOVER_PITCH = math.pi / 2.0     # [rad] Theta of hover: the body axis vertical


class BaselineDetails(NamedTuple):
    """Diagnostics of a baseline command (both autopilot stand-ins)."""

    pitch_setpoint: float   # [rad] Theta_sp
    rate_setpoint: float    # [rad/s] q_sp of the attitude loop
    climb_setpoint: float   # [m/s] of the vertical loop or TECS (nan: none)
    airspeed: float         # [m/s] measured |(dX/dt, dZ/dt)|
    phase_time: float       # [s] since the phase began
    event: str              # why the last phase change happened ("" before any)


def clamp(value, low, high):
    """``value`` limited to [low, high]."""
    return low if value < low else high if value > high else value


def ordered_keys(config, law, *pairs, strict=True):
    """The cross-key check of a baseline's section: each (low, high) pair of key names of
    ``config`` must have low < high (``strict``) or low <= high; ConstraintError naming
    both keys (``controller.<law>.<key>``) otherwise."""
    for low, high in pairs:
        a, b = getattr(config, low), getattr(config, high)
        if not (a < b if strict else a <= b):
            names = (f"controller.{law}.{low}", f"controller.{law}.{high}")
            relation = "below" if strict else "at most"
            raise ConstraintError(f"{names[0]} ({a:g}) must be {relation} {names[1]} ({b:g})",
                                  names)


def slew(value, previous, max_step):
    """``value`` limited to ``previous`` +- ``max_step`` (a rate limit over one period)."""
    return clamp(value, previous - max_step, previous + max_step)


@dataclass(frozen=True)
class RateGains:
    """Gains of ``RateControl``.

    rate_p : N m s/rad; rate_i : N m/rad; rate_d : N m s^2/rad (on the measured rate).
    rate_ff : N m s/rad, moment per rad/s of rate setpoint.
    integrator_limit : N m, limit of |integrator| (inf: none).
    """

    rate_p: float
    rate_i: float
    rate_d: float = 0.0
    rate_ff: float = 0.0
    integrator_limit: float = math.inf


class RateControl:
    """Pitch-rate PID with feed-forward, the moment of both autopilots' rate loops:

        Tq = K_p (q_sp - q) + I - K_d dq/dt + K_ff q_sp
        I <- clamp(I + K_i (q_sp - q) dt, -I_max, I_max)        (after the output)

    with dq/dt the backward difference of the measured rate q over the period dt (zero at
    the first step). The autopilots' gains are normalized to their actuators; these are
    sized from the aircraft's I_y (docs/baselines.md).
    """

    def __init__(self, gains, dt):
        self.gains = gains
        self.dt = float(dt)
        self.reset()

    def reset(self):
        """Integrator zero, no previous rate."""
        self.integrator = 0.0
        self.previous_rate = None

    def step(self, rate_sp, rate):
        """Tq [N m] for the rate setpoint and the measured rate [rad/s]."""
        g = self.gains
        error = rate_sp - rate
        rate_dot = 0.0 if self.previous_rate is None else (rate - self.previous_rate) / self.dt
        moment = g.rate_p * error + self.integrator - g.rate_d * rate_dot + g.rate_ff * rate_sp
        self.integrator = clamp(self.integrator + g.rate_i * error * self.dt,
                                -g.integrator_limit, g.integrator_limit)
        self.previous_rate = rate
        return moment


@dataclass(frozen=True)
class PitchGains:
    """Gains of ``PitchControl``.

    angle_p : 1/s, attitude error -> rate setpoint.
    rate_max : rad/s, highest (nose-up) rate setpoint (inf: none).
    rate_min : rad/s, lowest (nose-down) rate setpoint; None: -rate_max.
    rate : RateGains of the rate loop.
    setpoint_rate_ff : add the attitude setpoint's own rate to the rate setpoint.
    """

    angle_p: float
    rate_max: float
    rate: RateGains
    setpoint_rate_ff: bool = False
    rate_min: float = None

    def __post_init__(self):
        if self.rate_min is None:
            object.__setattr__(self, "rate_min", -self.rate_max)


class PitchControl:
    """Pitch attitude P loop around ``RateControl``:

        q_sp = clamp(K_a wrap(Theta_sp - Theta) + [dTheta_sp/dt], q_min, q_max)

    PX4's multicopter attitude loop (``MC_PITCH_P``, ``MC_PITCHRATE_MAX``,
    mc_att_control/AttitudeControl/AttitudeControl.cpp:55-109, on the pitch axis) and both
    autopilots' fixed-wing loops (K_a = 1 / tau:
    ``FW_P_TC``, ``PTCH2SRV_TCONST``). Theta in rad, rates in rad/s.
    """

    def __init__(self, gains, dt):
        self.gains = gains
        self.rate = RateControl(gains.rate, dt)

    def reset(self):
        self.rate.reset()

    def step(self, pitch_setpoint, pitch, rate, setpoint_rate=0.0):
        """(Tq [N m], q_sp [rad/s]) for the setpoint and measured pitch [rad], rate [rad/s]."""
        g = self.gains
        rate_sp = g.angle_p * wrap_angle(pitch_setpoint - pitch)
        if g.setpoint_rate_ff:
            rate_sp += setpoint_rate
        rate_sp = clamp(rate_sp, g.rate_min, g.rate_max)
        return self.rate.step(rate_sp, rate), rate_sp


def sqrt_controller(error, p, second_order_limit, dt):
    """ArduPilot's ``sqrt_controller`` (libraries/AP_Math/control.cpp:401-433): a P
    controller p e [unit/s] whose output near a large error is sqrt(2 a (|e| - a / (2 p^2)))
    so that it stops with deceleration a = ``second_order_limit``, limited to |e| / dt.

    error : the error; p : 1/s; second_order_limit : unit/s^2 (<= 0: P only); dt : s.
    """
    if second_order_limit <= 0.0:
        correction = error * p
    elif p == 0.0:
        correction = math.copysign(math.sqrt(2.0 * second_order_limit * abs(error)), error) \
            if error != 0.0 else 0.0
    else:
        linear_dist = second_order_limit / (p * p)
        if error > linear_dist:
            correction = math.sqrt(2.0 * second_order_limit * (error - linear_dist / 2.0))
        elif error < -linear_dist:
            correction = -math.sqrt(2.0 * second_order_limit * (-error - linear_dist / 2.0))
        else:
            correction = error * p
    if dt > 0.0:
        return clamp(correction, -abs(error) / dt, abs(error) / dt)
    return correction


def input_shaping_angle(error, input_tc, accel_max, target_rate, dt):
    """ArduPilot's ``input_shaping_angle`` with no desired rate and no rate limit
    (AC_AttitudeControl.cpp:876-904): the rate [rad/s] that brings the angle target to
    its command, ``sqrt_controller(error, 1 / max(tc, 0.01), a_max)``, moved from the
    previous ``target_rate`` by at most a_max dt (a_max <= 0: no limit)."""
    desired = sqrt_controller(error, 1.0 / max(input_tc, 0.01), accel_max, dt)
    if accel_max > 0.0:
        return slew(desired, target_rate, accel_max * dt)
    return desired


@dataclass(frozen=True)
class ShapingGains:
    """Gains of ``ShapedAttitude`` (ArduPilot's AC_AttitudeControl on the pitch axis).

    input_tc : s, ``ATC_INPUT_TC`` (Q_A_INPUT_TC). accel_max : rad/s^2, ``ATC_ACCEL_P_MAX``
    (0: none). angle_p : 1/s, ``ATC_ANG_PIT_P``. rate_max : rad/s, ``ATC_RATE_P_MAX``
    (inf: none). rate_ff : ``ATC_RATE_FF_ENAB`` (shape the target and feed its rate
    forward; off: the target is the command, no feed-forward). rate : RateGains.
    """

    input_tc: float
    accel_max: float
    angle_p: float
    rate_max: float
    rate_ff: bool
    rate: RateGains


class ShapedAttitude:
    """ArduPilot's pitch attitude control with input shaping (AC_AttitudeControl.cpp:
    ``input_euler_angle_roll_pitch_euler_rate_yaw`` 310-358, ``attitude_controller_run_quat``
    749-797, ``update_ang_vel_target_from_att_error`` 1060-1090), on the pitch axis of a
    wings-level attitude:

        w_t   <- input_shaping_angle(wrap(Theta_cmd - Theta_t), tc, a_max, w_t)
        q_sp   = clamp(sqrt_controller(wrap(Theta_t - Theta), K_a, a_c, dt), +-q_max) + w_t
        Theta_t <- Theta_t + w_t dt

    with a_c = clamp(a_max / 2, 40, 720 deg/s^2) (the stability controller's limit), then
    ``RateControl``. Without rate feed-forward the target is the command and w_t = 0.
    """

    def __init__(self, gains, dt):
        self.gains = gains
        self.dt = float(dt)
        self.rate = RateControl(gains.rate, dt)
        self.reset(HOVER_PITCH)

    def reset(self, pitch_target=HOVER_PITCH):
        """Target at ``pitch_target`` [rad], its rate zero, the rate loop reset."""
        self.target = float(pitch_target)
        self.target_rate = 0.0
        self.rate.reset()

    def step(self, pitch_command, pitch, rate):
        """(Tq [N m], q_sp [rad/s]) for the commanded and measured pitch [rad] and rate."""
        g, dt = self.gains, self.dt
        if g.rate_ff:
            self.target_rate = input_shaping_angle(wrap_angle(pitch_command - self.target),
                                                   g.input_tc, g.accel_max, self.target_rate, dt)
            self.target_rate = clamp(self.target_rate, -g.rate_max, g.rate_max)
        else:
            self.target, self.target_rate = float(pitch_command), 0.0
        accel = clamp(g.accel_max / 2.0, 40.0 * DEG, 720.0 * DEG) if g.accel_max > 0.0 else 0.0
        correction = sqrt_controller(wrap_angle(self.target - pitch), g.angle_p, accel, dt)
        rate_sp = clamp(correction, -g.rate_max, g.rate_max) + self.target_rate
        if g.rate_ff:
            self.target += self.target_rate * dt
        return self.rate.step(rate_sp, rate), rate_sp


def angle_boost(throttle, tilt):
    """ArduPilot's angle boost (AC_AttitudeControl_Multi.cpp:374-391, ``Q_A_ANGLE_BOOST``):
    ``throttle`` [-] divided by cos(tilt), with cos(tilt) at least 0.1, and faded out by
    clamp(10 cos(tilt), 0, 1) beyond 84 deg; ``tilt`` [rad] of the thrust axis from the
    vertical."""
    cos_tilt = math.cos(tilt)
    inverted = clamp(10.0 * cos_tilt, 0.0, 1.0)
    return throttle * inverted / clamp(cos_tilt, 0.1, 1.0)


class AlphaFilter:
    """PX4's first-order filter (lib/mathlib/math/filter/AlphaFilter.hpp:67-119):
    x <- (1 - a) x + a u with a = dt / (tau + dt), time constant ``tau`` [s]."""

    def __init__(self, tau):
        self.tau = float(tau)
        self.state = 0.0

    def reset(self, value):
        self.state = float(value)

    def update(self, sample, dt):
        alpha = dt / (self.tau + dt)
        self.state = (1.0 - alpha) * self.state + alpha * sample
        return self.state


class SpeedRate:
    """The airspeed rate [m/s^2] the 6 measured states allow: the backward difference of
    |V| over the period, low-passed with time constant ``tc`` [s] (the autopilots derive
    it from the accelerometer, which the states do not carry)."""

    def __init__(self, tc, dt):
        self.blend = dt / (dt + tc)
        self.dt = float(dt)
        self.reset()

    def reset(self):
        self.previous = None
        self.rate = 0.0

    def update(self, speed):
        if self.previous is not None:
            self.rate += self.blend * ((speed - self.previous) / self.dt - self.rate)
        self.previous = speed
        return self.rate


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
    """Multicopter vertical loop, PX4's PositionControl on the vertical axis
    (mc_pos_control/PositionControl/PositionControl.cpp:124-215), with h = -Z [m] and the
    climb rate w = -dZ/dt [m/s]:

        w_sp = clamp([w_ff] + [K_h (h_sp - h)], -w_sink, w_climb)
        a_sp = [a_ff] + K_w (w_sp - w) + I - K_d dw/dt,         I clamped to +-g first
        F    = clamp(F_hover (1 + a_sp / g) / c, F_min, F_max)
        I   <- I + K_i (w_sp - w) dt, unless F is at a limit the error pushes further

    A bracketed term is left out when its setpoint is None (PX4's NAN setpoints: the
    transition flies a climb rate with no position and no acceleration). c is the cosine
    of the tilt PX4 plans for the collective (1 unless a horizontal acceleration is
    asked, PositionControl.cpp:207-212); the thrust is the collective along the body axis,
    scaled from the hover thrust F_hover [N], with no compensation of the body's real tilt.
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

    def step(self, altitude_setpoint, climb_feedforward, accel_feedforward, altitude, climb,
             planned_cos_tilt=1.0):
        """(F [N], F before the limits [N], w_sp [m/s]) for the setpoints (altitude [m],
        climb rate [m/s], vertical acceleration [m/s^2]; None: none) and the measured
        altitude [m] and climb rate [m/s]."""
        g = self.gains
        climb_sp = 0.0 if climb_feedforward is None else climb_feedforward
        if altitude_setpoint is not None:
            climb_sp += g.position_p * (altitude_setpoint - altitude)
        climb_sp = clamp(climb_sp, -g.sink_max, g.climb_max)
        self.integrator = clamp(self.integrator, -self.gravity, self.gravity)
        error = climb_sp - climb
        climb_dot = 0.0 if self.previous_climb is None else (climb - self.previous_climb) / self.dt
        accel_sp = ((accel_feedforward or 0.0) + g.velocity_p * error + self.integrator
                    - g.velocity_d * climb_dot)
        unlimited = self.hover_thrust * (1.0 + accel_sp / self.gravity) / planned_cos_tilt
        thrust = clamp(unlimited, g.thrust_min, g.thrust_max)
        if not ((thrust <= g.thrust_min and error <= 0.0)
                or (thrust >= g.thrust_max and error >= 0.0)):
            self.integrator += g.velocity_i * error * self.dt
        self.previous_climb = climb
        return thrust, unlimited, climb_sp
