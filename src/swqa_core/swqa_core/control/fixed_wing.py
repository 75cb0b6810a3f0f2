"""The fixed-wing altitude and airspeed control of the baselines: PX4's TECS with its
altitude reference model, and ArduPilot's AP_TECS with its height and speed demand
filters. Both are Riseborough's total-energy control: thrust holds the specific total
energy rate STE' = g dh/dt + V dV/dt, pitch the balance SEB' = w_h g dh/dt - w_V V dV/dt;
each autopilot shapes its demands and maps them to a normalized throttle its own way.

These are ports of the control laws (the formulas and their order, with the file and
lines they come from), not of the estimators: height, climb rate and airspeed are the
measured states (no wind), and the airspeed rate is the measured estimate of
control.loops.SpeedRate where an autopilot reads an accelerometer. Throttle is
normalized here as in the autopilots; the baselines multiply it by the full thrust
``controller.thrust_full`` [N]. Left out: turns (load factor 1), landing, take-off and
gliding stages, and the airspeed-less modes.
"""

import math
from dataclasses import dataclass

from .loops import clamp, slew

__all__ = ["AIRSPEED_TARGETS", "airspeed_setpoint", "VelocitySmoothing",
           "max_speed_from_distance", "Px4TecsParams", "Px4Tecs", "ApTecsParams", "ApTecs",
           "G", "FLT_EPSILON"]

AIRSPEED_TARGETS = ("path", "final")
G = 9.80665                 # [m/s^2] CONSTANTS_ONE_G (PX4) and GRAVITY_MSS (ArduPilot)
FLT_EPSILON = 1.1920929e-07


def airspeed_setpoint(policy, ref, final_speed):
    """(V_sp [m/s], dV_sp/dt feed-forward [m/s^2]) of the baselines' path setpoints: the
    path's ``ref.speed`` and its rate (``path``), or the path's final speed VN [m/s]
    held (``final``)."""
    if policy == "path":
        return ref.speed, ref.speed_rate
    return final_speed, 0.0


# -- PX4 -------------------------------------------------------------------------------
def max_speed_from_distance(jerk, accel, distance, final_speed):
    """PX4's ``math::trajectory::computeMaxSpeedFromDistance`` (TrajMath.hpp:61-71): the
    largest speed [m/s] from which a jerk- and acceleration-limited stop ends at
    ``final_speed`` within ``distance`` [m]."""
    b = 4.0 * accel * accel / jerk
    c = -2.0 * accel * distance - final_speed * final_speed
    return max(0.5 * (-b + math.sqrt(b * b - 4.0 * c)), final_speed)


def _sign(value):
    return (value > 0.0) - (value < 0.0)


class VelocitySmoothing:
    """PX4's jerk-limited velocity trajectory (lib/motion_planning/VelocitySmoothing.cpp,
    v1.14.0): a velocity setpoint reached in three phases of constant jerk +-j, zero and
    -+j, the acceleration limited to a_max, the velocity to v_max; position, velocity and
    acceleration integrated exactly over each step."""

    def __init__(self, max_jerk, max_accel, max_vel):
        self.max_jerk, self.max_accel, self.max_vel = max_jerk, max_accel, max_vel
        self.reset(0.0, 0.0, 0.0)

    def reset(self, accel, vel, pos):
        self.a, self.v, self.x = float(accel), float(vel), float(pos)
        self.init = (self.a, self.v, self.x)
        self.t1 = self.t2 = self.t3 = 0.0
        self.direction = 0
        self.local_time = 0.0

    def _saturate_t1(self, a0, jerk, t1):
        accel = a0 + jerk * t1
        if accel > self.max_accel:
            return (self.max_accel - a0) / jerk
        if accel < -self.max_accel:
            return (-self.max_accel - a0) / jerk
        return t1

    def _compute_t1(self, a0, v3, jerk):
        delta = 2.0 * a0 * a0 + 4.0 * jerk * v3
        if delta < 0.0:
            return 0.0
        root = math.sqrt(delta)
        t1_plus, t1_minus = (-a0 + 0.5 * root) / jerk, (-a0 - 0.5 * root) / jerk
        t3_plus, t3_minus = a0 / jerk + t1_plus, a0 / jerk + t1_minus
        t1 = 0.0
        if t1_plus >= 0.0 and t3_plus >= 0.0:
            t1 = t1_plus
        elif t1_minus >= 0.0 and t3_minus >= 0.0:
            t1 = t1_minus
        return max(self._saturate_t1(a0, jerk, t1), 0.0)

    @staticmethod
    def _compute_t2(t1, t3, a0, v3, jerk):
        den = a0 + jerk * t1
        t2 = 0.0
        if abs(den) > FLT_EPSILON:
            t2 = (-0.5 * t1 * t1 * jerk - t1 * t3 * jerk - t1 * a0 + 0.5 * t3 * t3 * jerk
                  - t3 * a0 + v3) / den
        return max(t2, 0.0)

    def _velocity_at_zero_accel(self):
        vel = self.v
        if abs(self.a) > FLT_EPSILON:
            jerk = -_sign(self.a) * self.max_jerk
            t = -self.a / jerk
            vel = self.v + self.a * t + 0.5 * jerk * t * t
        return vel

    def update_durations(self, vel_setpoint):
        """Plan the three phases towards ``vel_setpoint`` [m/s] from the present state."""
        self.vel_sp = clamp(vel_setpoint, -self.max_vel, self.max_vel)
        self.local_time = 0.0
        self.init = (self.a, self.v, self.x)
        direction = _sign(self.vel_sp - self._velocity_at_zero_accel())
        self.direction = direction if direction != 0 else _sign(self.a)
        if self.direction == 0:
            self.t1 = self.t2 = self.t3 = 0.0
            return
        jerk = self.direction * self.max_jerk
        delta_v = self.vel_sp - self.v
        self.t1 = self._compute_t1(self.a, delta_v, jerk)
        self.t3 = max(self.a / jerk + self.t1, 0.0)
        self.t2 = self._compute_t2(self.t1, self.t3, self.a, delta_v, jerk)

    @staticmethod
    def _poly(jerk, a0, v0, x0, t, direction):
        j = direction * jerk
        return (a0 + j * t, v0 + a0 * t + 0.5 * j * t * t,
                x0 + v0 * t + 0.5 * a0 * t * t + j * t * t * t / 6.0)

    def update_traj(self, dt):
        """Advance the planned trajectory by ``dt`` [s]."""
        self.local_time += dt
        remain = self.local_time
        a, v, x = self.init
        t = min(remain, self.t1)
        a, v, x = self._poly(self.max_jerk, a, v, x, t, self.direction)
        remain -= t
        if remain > 0.0:
            t = min(remain, self.t2)
            a, v, x = self._poly(0.0, a, v, x, t, 0)
            remain -= t
        if remain > 0.0:
            t = min(remain, self.t3)
            a, v, x = self._poly(self.max_jerk, a, v, x, t, -self.direction)
            remain -= t
        if remain > 0.0:
            a, v, x = self._poly(0.0, 0.0, v, x, remain, 0)
        self.a, self.v, self.x = a, v, x


@dataclass(frozen=True)
class Px4TecsParams:
    """PX4's TECS parameters (v1.15 names; FW_*): rates m/s, accelerations m/s^2, time
    constants s, pitch rad (already offset by FW_PSP_OFF), throttle normalized [0, 1]."""

    climb_max: float            # FW_T_CLMB_MAX: climb rate at full throttle
    sink_min: float             # FW_T_SINK_MIN: sink rate at the lowest throttle
    sink_max: float             # FW_T_SINK_MAX
    climb_target: float         # FW_T_CLMB_R_SP: the reference model's climb rate
    sink_target: float          # FW_T_SINK_R_SP
    vert_accel: float           # FW_T_VERT_ACC
    altitude_tc: float          # FW_T_ALT_TC
    height_rate_ff: float       # FW_T_HRATE_FF
    speed_tc: float             # FW_T_TAS_TC
    speed_weight: float         # FW_T_SPDWEIGHT
    throttle_damping: float     # FW_T_THR_DAMPING
    throttle_integ: float       # FW_T_THR_INTEG
    pitch_damping: float        # FW_T_PTCH_DAMP
    pitch_integ: float          # FW_T_I_GAIN_PIT
    ste_rate_tc: float          # FW_T_STE_R_TC
    seb_rate_ff: float          # FW_T_SEB_R_FF
    speed_std: float            # FW_T_SPD_STD
    speed_rate_std: float       # FW_T_SPD_DEV_STD
    speed_process_std: float    # FW_T_SPD_PRC_STD
    airspeed_trim: float        # FW_AIRSPD_TRIM
    airspeed_min: float         # FW_AIRSPD_MIN
    airspeed_max: float         # FW_AIRSPD_MAX
    throttle_trim: float        # FW_THR_TRIM
    throttle_min: float         # FW_THR_MIN
    throttle_max: float         # FW_THR_MAX
    throttle_slew: float        # FW_THR_SLEW_MAX [1/s], 0: none
    pitch_min: float            # FW_P_LIM_MIN - FW_PSP_OFF
    pitch_max: float            # FW_P_LIM_MAX - FW_PSP_OFF
    jerk_max: float = 1000.0    # TECS.hpp:687, the reference model's jerk limit [m/s^3]
    tas_error_percentage: float = 0.15     # TECS.hpp:708


class Px4Tecs:
    """PX4's TECS (lib/tecs/TECS.cpp, TECS.hpp of v1.14.0; the same law in v1.15 with the
    throttle gains renamed FW_T_THR_DAMPING, FW_T_THR_INTEG), altitude-setpoint path.

    Altitude reference (TECSAltitudeReferenceModel::update, TECS.cpp:136-200): a
    VelocitySmoothing trajectory (jerk 1000 m/s^3, acceleration FW_T_VERT_ACC, speed
    max(FW_T_CLMB_MAX, FW_T_SINK_MAX)) driven towards the altitude setpoint at the
    height rate sign(d) v_stop(|d|), d the setpoint's distance from the trajectory,
    clamped to [-min(FW_T_SINK_R_SP, FW_T_SINK_MAX), min(FW_T_CLMB_R_SP, FW_T_CLMB_MAX)].
    ``reference`` (h_ref, dh_ref) replaces it with a given reference (the path setpoints).

    Control (TECSControl, TECS.cpp:305-622), with STE_max = FW_T_CLMB_MAX g,
    STE_min = -FW_T_SINK_MIN g, weights w_h = clamp(2 - w, 0, 1), w_V = clamp(w, 0, 1):

        dh_sp = clamp((h_ref - h) / FW_T_ALT_TC + FW_T_HRATE_FF dh_ref, -sink_max, climb_max)
        dV_sp = clamp((V_sp - V) / FW_T_TAS_TC [+ dV_ff], 0.5 STE_min / V, 0.5 STE_max / V)
        Th_sp = (FW_T_PTCH_DAMP e_SEB' + FW_T_SEB_R_FF SEB'_sp) / (g V) + I_Th,
                I_Th' = FW_T_I_GAIN_PIT e_SEB' / (g V), rate-limited by FW_T_VERT_ACC / V
        thr   = thr_trim + STE'_sp (thr_max - thr_trim) / STE_max     (STE'_sp >= 0; below
                trim: (thr_trim - thr_min) / STE_min) + FW_T_THR_DAMPING e_STE' / (STE_max -
                STE_min) + I_thr,  I_thr' = FW_T_THR_INTEG e_STE' / (STE_max - STE_min)

    with STE' low-passed by FW_T_STE_R_TC, the underspeed ramp, and the airspeed filter
    (TECSAirspeedFilter, TECS.cpp:61-129) fed with an airspeed rate of 0, as
    FixedwingPositionControl does (FixedwingPositionControl.cpp:2594). The first step
    after ``initialize`` returns the initialization's outputs (TECS::update sees dt ~ 0).
    """

    def __init__(self, params, dt):
        self.p = params
        self.dt = float(dt)
        self.traj = VelocitySmoothing(params.jerk_max, params.vert_accel,
                                      max(params.climb_max, params.sink_max))
        self.initialized = False

    # -- the parts of TECSControl ---------------------------------------------------
    def _ste_limits(self):
        p = self.p
        return max(p.climb_max, FLT_EPSILON) * G, -max(p.sink_min, FLT_EPSILON) * G

    def _speed_rate_output(self, tas_sp, tas, speed_rate_ff):
        p = self.p
        ste_max, ste_min = self._ste_limits()
        gain = 1.0 / max(p.speed_tc, 0.1)
        tas = max(tas, FLT_EPSILON)
        return clamp((tas_sp - tas) * gain + speed_rate_ff, 0.5 * ste_min / tas,
                     0.5 * ste_max / tas)

    def _altitude_rate_output(self, ref_alt, ref_rate, altitude):
        p = self.p
        gain = 1.0 / max(p.altitude_tc, 0.1)
        return clamp((ref_alt - altitude) * gain + p.height_rate_ff * ref_rate,
                     -p.sink_max, p.climb_max)

    def _underspeed(self, tas):
        p = self.p
        bound = p.tas_error_percentage * p.airspeed_trim
        fully = max(p.airspeed_min - 2.0 * bound, 0.0)
        starting = max(p.airspeed_min - bound, fully)
        return 1.0 - clamp((tas - fully) / max(starting - fully, FLT_EPSILON), 0.0, 1.0)

    def _weights(self):
        w = clamp(self.p.speed_weight, 0.0, 2.0)
        if self.ratio_undersped > FLT_EPSILON:
            w = 2.0 * self.ratio_undersped + (1.0 - self.ratio_undersped) * w
        return clamp(2.0 - w, 0.0, 1.0), clamp(w, 0.0, 1.0)

    def _pitch_output(self, tas, seb_sp, seb_error):
        p = self.p
        unconstrained = ((seb_error * p.pitch_damping + p.seb_rate_ff * seb_sp) / (tas * G)
                         + self.pitch_integ)
        return clamp(unconstrained, p.pitch_min, p.pitch_max)

    def _throttle_output(self, ste_sp, ste_error):
        p = self.p
        ste_max, ste_min = self._ste_limits()
        to_throttle = 1.0 / (ste_max - ste_min)
        if ste_sp >= FLT_EPSILON:
            predicted = p.throttle_trim + ste_sp * (p.throttle_max - p.throttle_trim) / ste_max
        else:
            predicted = p.throttle_trim - ste_sp * (p.throttle_trim - p.throttle_min) / ste_min
        throttle = ste_error * p.throttle_damping * to_throttle + predicted + self.throttle_integ
        return (self.ratio_undersped * p.throttle_max
                + (1.0 - self.ratio_undersped) * throttle)

    def _energy(self, altitude_rate_sp, speed_rate_sp, climb, tas, tas_rate):
        spe_sp, ske_sp = altitude_rate_sp * G, tas * speed_rate_sp
        spe, ske = climb * G, tas * tas_rate
        w_h, w_v = self._weights()
        return (spe_sp, ske_sp, spe, ske,
                spe_sp * w_h - ske_sp * w_v, spe * w_h - ske * w_v)

    # -- TECS ----------------------------------------------------------------------
    def initialize(self, altitude, climb, airspeed):
        """TECS::initialize (TECS.cpp:650-681): reference model and airspeed filter at the
        present state, integrators zero, outputs for the present state."""
        self.traj.reset(0.0, climb, altitude)
        self.speed, self.speed_rate = float(airspeed), 0.0
        self.pitch_integ = self.throttle_integ = 0.0
        tas = max(airspeed, FLT_EPSILON)
        self.ratio_undersped = self._underspeed(tas)
        altitude_rate_sp = self._altitude_rate_output(altitude, climb, altitude)
        _, _, spe, ske, seb_sp, seb = self._energy(altitude_rate_sp, 0.0, climb, tas, 0.0)
        self.pitch_setpoint = self._pitch_output(tas, seb_sp, seb_sp - seb)
        self.ste_rate = spe + ske
        ste_max, ste_min = self._ste_limits()
        ste_sp = clamp(altitude_rate_sp * G, ste_min, ste_max)
        self.throttle_unlimited = self._throttle_output(ste_sp, ste_sp - self.ste_rate)
        self.throttle_setpoint = clamp(self.throttle_unlimited, self.p.throttle_min,
                                       self.p.throttle_max)
        self.altitude_rate_setpoint = altitude_rate_sp
        self.reference = (altitude, climb)
        self.initialized = True

    def _update_airspeed_filter(self, airspeed):
        """TECSAirspeedFilter::update with an airspeed rate measurement of 0."""
        p, dt = self.p, self.dt
        pred_speed, pred_rate = self.speed + dt * self.speed_rate, self.speed_rate
        n_inv, rn_inv = 1.0 / p.speed_std, 1.0 / p.speed_rate_std
        rn_proc = rn_inv * rn_inv * p.speed_process_std
        denom = n_inv + rn_proc
        common = math.sqrt(p.speed_process_std * (2.0 * n_inv + rn_proc))
        k00, k01 = n_inv * common / denom, rn_proc / denom
        k10, k11 = n_inv * n_inv * p.speed_process_std / denom, rn_proc * common / denom
        e0, e1 = airspeed - pred_speed, 0.0 - pred_rate
        speed = pred_speed + dt * (k00 * e0 + k01 * e1)
        rate = pred_rate + dt * (k10 * e0 + k11 * e1)
        if speed < FLT_EPSILON:
            speed = 0.0
            desired = (-pred_speed / dt - k01 * e1) / k00
            rate = pred_rate + dt * (k10 * desired + k11 * e1)
        self.speed, self.speed_rate = speed, rate

    def _update_reference(self, altitude_setpoint):
        p = self.p
        delta = altitude_setpoint - self.traj.x
        rate = (1.0 if delta >= 0.0 else -1.0) * max_speed_from_distance(
            p.jerk_max, p.vert_accel, abs(delta), 0.0)
        rate = clamp(rate, -min(p.sink_target, p.sink_max), min(p.climb_target, p.climb_max))
        self.traj.update_durations(rate)
        self.traj.update_traj(self.dt)
        return self.traj.x, self.traj.v

    def step(self, altitude, climb, airspeed, altitude_setpoint, airspeed_setpoint,
             reference=None, speed_rate_ff=0.0):
        """(throttle [-], throttle before slew and limits [-], pitch setpoint [rad], dh_sp
        [m/s]) for the measured altitude [m], climb rate [m/s] and airspeed [m/s].

        altitude_setpoint : m, through the reference model; reference : (h_ref [m],
        dh_ref [m/s]) in its place (path setpoints); airspeed_setpoint : m/s;
        speed_rate_ff : m/s^2 added to the airspeed-rate demand (path setpoints; 0 in PX4).
        The first call initializes (``initialize``) and returns its outputs.
        """
        if not self.initialized:
            self.initialize(altitude, climb, airspeed)
            if reference is not None:
                self.reference = reference
            return (self.throttle_setpoint, self.throttle_unlimited, self.pitch_setpoint,
                    self.altitude_rate_setpoint)
        p, dt = self.p, self.dt
        self._update_airspeed_filter(airspeed)
        ref_alt, ref_rate = (self._update_reference(altitude_setpoint) if reference is None
                             else reference)
        self.reference = (ref_alt, ref_rate)
        tas = self.speed
        tas_sp = clamp(airspeed_setpoint, p.airspeed_min, p.airspeed_max)
        ratio = self.ratio_undersped
        if ratio > FLT_EPSILON:
            tas_sp = clamp(p.airspeed_min * ratio + (1.0 - ratio) * tas_sp, p.airspeed_min,
                           p.airspeed_max)
        speed_rate_sp = self._speed_rate_output(tas_sp, tas, speed_rate_ff)
        altitude_rate_sp = self._altitude_rate_output(ref_alt, ref_rate, altitude)
        self.ratio_undersped = self._underspeed(tas)
        spe_sp, ske_sp, spe, ske, seb_sp, seb = self._energy(
            altitude_rate_sp, speed_rate_sp, climb, max(tas, FLT_EPSILON), self.speed_rate)
        tas_c = max(tas, FLT_EPSILON)
        # pitch (TECS.cpp:400-491)
        if p.pitch_integ > FLT_EPSILON:
            integ_input = (seb_sp - seb) * p.pitch_integ / (tas_c * G)
            if self.pitch_setpoint >= p.pitch_max:
                integ_input = min(integ_input, 0.0)
            elif self.pitch_setpoint <= p.pitch_min:
                integ_input = max(integ_input, 0.0)
            self.pitch_integ += integ_input * dt
        else:
            self.pitch_integ = 0.0
        pitch = self._pitch_output(tas_c, seb_sp, seb_sp - seb)
        increment = dt * p.vert_accel / tas_c
        self.pitch_setpoint = clamp(slew(pitch, self.pitch_setpoint, increment), p.pitch_min,
                                    p.pitch_max)
        # throttle (TECS.cpp:493-622)
        ste_max, ste_min = self._ste_limits()
        alpha = dt / (p.ste_rate_tc + dt)
        self.ste_rate = (1.0 - alpha) * self.ste_rate + alpha * (spe + ske)
        ste_sp = clamp(spe_sp + ske_sp, ste_min, ste_max)
        ste_error = ste_sp - self.ste_rate
        if p.throttle_integ > FLT_EPSILON:
            integ_input = (ste_error * p.throttle_integ * dt / (ste_max - ste_min)
                           * (1.0 - self.ratio_undersped))
            if self.throttle_setpoint >= p.throttle_max:
                integ_input = min(0.0, integ_input)
            elif self.throttle_setpoint <= p.throttle_min:
                integ_input = max(0.0, integ_input)
            self.throttle_integ += integ_input
        else:
            self.throttle_integ = 0.0
        self.throttle_unlimited = self._throttle_output(ste_sp, ste_error)
        throttle = clamp(self.throttle_unlimited, p.throttle_min, p.throttle_max)
        if abs(p.throttle_slew) > FLT_EPSILON:
            throttle = slew(throttle, self.throttle_setpoint,
                            dt * (p.throttle_max - p.throttle_min) * p.throttle_slew)
        self.throttle_setpoint = clamp(throttle, p.throttle_min, p.throttle_max)
        self.altitude_rate_setpoint = altitude_rate_sp
        return (self.throttle_setpoint, self.throttle_unlimited, self.pitch_setpoint,
                altitude_rate_sp)


# -- ArduPilot -------------------------------------------------------------------------
@dataclass(frozen=True)
class ApTecsParams:
    """ArduPilot's AP_TECS and Plane parameters (TECS_*, AIRSPEED_*, THR_*, PTCH_LIM_*):
    rates m/s, accelerations m/s^2, time constants s, angles rad, throttle normalized."""

    climb_max: float            # TECS_CLMB_MAX
    sink_min: float             # TECS_SINK_MIN
    sink_max: float             # TECS_SINK_MAX
    time_const: float           # TECS_TIME_CONST
    throttle_damping: float     # TECS_THR_DAMP
    integ_gain: float           # TECS_INTEG_GAIN
    vert_accel: float           # TECS_VERT_ACC
    speed_omega: float          # TECS_SPD_OMEGA
    speed_weight: float         # TECS_SPDWEIGHT
    pitch_damping: float        # TECS_PTCH_DAMP
    pitch_max: float            # min(TECS_PITCH_MAX, PTCH_LIM_MAX_DEG) (TECS_PITCH_MAX 0: the latter)
    pitch_min: float            # max(TECS_PITCH_MIN, PTCH_LIM_MIN_DEG) (TECS_PITCH_MIN >= 0: the latter)
    height_demand_tc: float     # TECS_HDEM_TCONST
    airspeed_cruise: float      # AIRSPEED_CRUISE
    airspeed_min: float         # AIRSPEED_MIN
    airspeed_max: float         # AIRSPEED_MAX
    throttle_cruise: float      # TRIM_THROTTLE
    throttle_min: float         # THR_MIN
    throttle_max: float         # THR_MAX
    throttle_slewrate: float    # THR_SLEWRATE [%/s], 0: none


def _linear_interpolate(out_low, out_high, value, in_low, in_high):
    """AP_Math's ``linear_interpolate`` (either polarity of the input range)."""
    if in_low > in_high:
        in_low, in_high, out_low, out_high = in_high, in_low, out_high, out_low
    if value <= in_low:
        return out_low
    if value > in_high:
        return out_high
    return out_low + (value - in_low) / (in_high - in_low) * (out_high - out_low)


class ApTecs:
    """ArduPilot's AP_TECS (libraries/AP_TECS/AP_TECS.cpp of 2024-08-27, ArduPlane
    4.6.0-dev), airspeed-sensor path, normal and VTOL flight stages.

    Speed (``_update_speed`` 374-461): the 2nd-order complementary filter of the airspeed
    with the airspeed rate (TECS_SPD_OMEGA); demand (``_update_speed_demand`` 463-520):
    rate-limited to 0.5 STE'_max / V up and the interpolated 0.9 STE'_min / V down.
    Height demand (``_update_height_demand`` 522-595): a 2-point average, rate limits
    TECS_CLMB_MAX (scaled down while the demand cannot be followed) and TECS_SINK_MAX,
    then a first-order lag of TECS_HDEM_TCONST whose input rate is the climb-rate demand
    dh_dem = (h_ltd - h_lpf) / TECS_HDEM_TCONST. ``reference`` (h, dh) replaces the whole
    demand chain (path setpoints).
    Pitch (``_update_pitch`` 937-1070), T = TECS_TIME_CONST:

        SEB'_dem = clamp(dh_dem g w_h + (SEB_dem - SEB) / T, -sink_max g, climb_max g)
        Th_dem   = (SEB'_dem + TECS_PTCH_DAMP e_SEB' + I_SEB + I_KE) / (g V), clamped,
                   rate-limited by TECS_VERT_ACC / V
    Throttle (``_update_throttle_with_airspeed`` 708-831), K = (STE'_max - STE'_min) /
    (thr_max - thr_min):

        thr = (e_STE + TECS_THR_DAMP e_STE') / (T K) + TRIM_THROTTLE + STE'_dem / K,
              slew-limited at THR_SLEWRATE, + I_thr,  I_thr' = TECS_INTEG_GAIN e_STE / (T K)

    with e_STE' low-passed over 0.5 s. In the VTOL stage (the tailsitter's transition,
    assisted flight) pitch holds height only and the throttle ignores height errors.
    """

    def __init__(self, params, dt):
        self.p = params
        self.dt = float(dt)
        self.started = False

    def _initialise(self, height, airspeed, pitch):
        """``_initialise_states`` (1113-1156) and the first speed update."""
        p = self.p
        self.integ_thr = self.integ_seb = self.integ_ke = 0.0
        self.last_throttle = p.throttle_cruise
        self.last_pitch = float(pitch)
        self.hgt_dem_in_prev = self.hgt_dem_lpf = self.hgt_dem_rate_ltd = float(height)
        self.hgt_dem_prev = self.hgt_dem = float(height)
        self.hgt_rate_dem = 0.0
        self.max_climb_scaler = self.max_sink_scaler = 1.0
        self.climb_rate_limit = 0.0
        self.tas = max(airspeed, 3.0)
        self.integ_dtas = 0.0
        self.tas_max = p.airspeed_max
        self.vel_dot_lpf = 0.0
        self.tas_dem_adj = self.tas_rate_dem = self.tas_rate_dem_lpf = 0.0
        self.pitch_unc = float(pitch)
        self.thr_clip = 0          # -1: at THR_MIN, 1: at THR_MAX
        self.seb_dot_clip = 0
        self.ste_dot_error_last = 0.0
        self.underspeed = False
        self.underspeed_time = 0.0
        self.throttle = p.throttle_cruise
        self.pitch = float(pitch)
        self.time = 0.0
        self.started = True

    def _update_speed(self, airspeed, speed_rate, reset):
        p, dt = self.p, self.dt
        self.vel_dot = speed_rate
        if reset:
            self.vel_dot_lpf = speed_rate
        else:
            alpha = dt / (dt + p.time_const)
            self.vel_dot_lpf = self.vel_dot_lpf * (1.0 - alpha) + speed_rate * alpha
        if reset:
            self.tas_max = p.airspeed_max
        elif self.thr_clip == 1:
            self.tas_max += dt * 0.5 * self.ste_dot_min / max(self.tas, p.airspeed_min)
            self.tas_max = max(self.tas_max, p.airspeed_cruise)
        else:
            self.tas_max += dt * 0.5 * self.ste_dot_max / max(self.tas, p.airspeed_min)
        self.tas_max = max(min(self.tas_max, p.airspeed_max), p.airspeed_min)
        if reset:
            self.tas = max(airspeed, 3.0)
            self.integ_dtas = 0.0
            return
        error = airspeed - self.tas
        integ_input = error * p.speed_omega * p.speed_omega
        if self.tas < 3.1:
            integ_input = max(integ_input, 0.0)
        self.integ_dtas += integ_input * dt
        self.tas += (self.integ_dtas + self.vel_dot + error * p.speed_omega * 1.4142) * dt
        self.tas = max(self.tas, 3.0)

    def _update_speed_demand(self, tas_dem, reset):
        p, dt = self.p, self.dt
        if self.underspeed:
            tas_dem = p.airspeed_min
        tas_dem = clamp(tas_dem, p.airspeed_min, self.tas_max)
        rate_max = 0.5 * self.ste_dot_max / self.tas
        rate_neg_max = 0.9 * self.ste_dot_neg_max / self.tas_max
        rate_neg_cruise = 0.9 * self.ste_dot_min / p.airspeed_cruise
        rate_min = _linear_interpolate(rate_neg_max, rate_neg_cruise, self.tas, self.tas_max,
                                       p.airspeed_cruise)
        previous = self.tas_dem_adj
        if tas_dem - previous > rate_max * dt:
            self.tas_dem_adj, self.tas_rate_dem = previous + rate_max * dt, rate_max
        elif tas_dem - previous < rate_min * dt:
            self.tas_dem_adj, self.tas_rate_dem = previous + rate_min * dt, rate_min
        else:
            self.tas_rate_dem, self.tas_dem_adj = (tas_dem - previous) / dt, tas_dem
        if reset:
            self.tas_dem_adj = self.tas
            self.tas_rate_dem_lpf = self.tas_rate_dem
        else:
            alpha = dt / (dt + p.time_const)
            self.tas_rate_dem_lpf = (self.tas_rate_dem_lpf * (1.0 - alpha)
                                     + self.tas_rate_dem * alpha)
        self.tas_dem_adj = clamp(self.tas_dem_adj, p.airspeed_min, self.tas_max)

    def _update_height_demand(self, hgt_dem_in):
        p, dt = self.p, self.dt
        self.climb_rate_limit = p.climb_max * self.max_climb_scaler
        sink_rate_limit = p.sink_max * self.max_sink_scaler
        hgt_dem = 0.5 * (hgt_dem_in + self.hgt_dem_in_prev)
        self.hgt_dem_in_prev = hgt_dem_in
        if hgt_dem - self.hgt_dem_rate_ltd > self.climb_rate_limit * dt:
            self.hgt_dem_rate_ltd += self.climb_rate_limit * dt
        elif hgt_dem - self.hgt_dem_rate_ltd < -sink_rate_limit * dt:
            self.hgt_dem_rate_ltd -= sink_rate_limit * dt
        else:
            self.hgt_dem_rate_ltd = hgt_dem
        tconst = p.height_demand_tc
        coef = min(dt / (dt + max(tconst, dt)), 1.0)
        self.hgt_rate_dem = (self.hgt_dem_rate_ltd - self.hgt_dem_lpf) / tconst
        self.hgt_dem_lpf = self.hgt_dem_rate_ltd * coef + (1.0 - coef) * self.hgt_dem_lpf
        self.hgt_dem = self.hgt_dem_lpf
        max_climb = self.pitch_unc > p.pitch_max or self.seb_dot_clip == 1 or self.thr_clip == 1
        max_descent = (self.pitch_unc < p.pitch_min or self.seb_dot_clip == -1
                       or self.thr_clip == -1)
        alpha = dt / max(dt + tconst, dt)
        if max_climb and self.hgt_dem > self.hgt_dem_prev:
            self.max_climb_scaler *= 1.0 - alpha
        elif max_descent and self.hgt_dem < self.hgt_dem_prev:
            self.max_sink_scaler *= 1.0 - alpha
        else:
            self.max_climb_scaler = self.max_climb_scaler * (1.0 - alpha) + alpha
            self.max_sink_scaler = self.max_sink_scaler * (1.0 - alpha) + alpha
        self.hgt_dem_prev = self.hgt_dem

    def _detect_underspeed(self, height, vtol):
        p = self.p
        if self.underspeed and self.tas >= p.airspeed_min * 1.15 and \
                self.time - self.underspeed_time > 3.0:
            self.underspeed = False
        if vtol:
            self.underspeed = False
        elif ((self.tas < p.airspeed_min * 0.9 and self.throttle >= p.throttle_max * 0.95)
              or (height < self.hgt_dem and self.underspeed)):
            self.underspeed = True
            if self.tas < p.airspeed_min * 0.9:
                self.underspeed_time = self.time
        else:
            self.underspeed = False

    def step(self, height, climb, airspeed, speed_rate, pitch, hgt_dem_in, tas_dem, vtol,
             reference=None):
        """(throttle [-], throttle before its limits [-], pitch demand [rad], climb-rate
        demand [m/s]) for the measured height [m], climb rate [m/s], airspeed [m/s], its
        rate [m/s^2] and pitch [rad]; the height demand [m] (or ``reference`` (h, dh)),
        the airspeed demand [m/s] and the flight stage (``vtol``: the transition)."""
        p, dt = self.p, self.dt
        reset = not self.started
        if reset:
            self._initialise(height, airspeed, pitch)
        else:
            self.time += dt
        self._update_speed(airspeed, speed_rate, reset)                # update_50hz
        self.ste_dot_max = self.climb_rate_limit * G                  # _update_STE_rate_lim
        self.ste_dot_min = -p.sink_min * G
        self.ste_dot_neg_max = -p.sink_max * G
        if not reset:        # freeze a demand the vehicle cannot follow (1237-1248)
            if (self.pitch_unc > p.pitch_max or self.thr_clip == 1) and \
                    hgt_dem_in > self.hgt_dem_in_prev:
                hgt_dem_in = self.hgt_dem_in_prev
            elif (self.pitch_unc < p.pitch_min or self.thr_clip == -1) and \
                    hgt_dem_in < self.hgt_dem_in_prev:
                hgt_dem_in = self.hgt_dem_in_prev
        self._update_speed_demand(tas_dem, reset)
        if reference is None:
            self._update_height_demand(hgt_dem_in)
        else:
            self.climb_rate_limit = p.climb_max
            self.hgt_dem, self.hgt_rate_dem = reference
        self._detect_underspeed(height, vtol)
        tas, g = self.tas, G
        spe_dem, ske_dem = self.hgt_dem * g, 0.5 * self.tas_dem_adj ** 2
        ske_dot_dem = tas * (self.tas_rate_dem - self.tas_rate_dem_lpf)
        spe_est, ske_est = height * g, 0.5 * tas * tas
        spe_dot, ske_dot = climb * g, tas * (self.vel_dot - self.vel_dot_lpf)
        tc = max(p.time_const, 0.1)
        # pitch (937-1070)
        ske_w = clamp(p.speed_weight, 0.0, 2.0)
        if vtol:
            ske_w = 0.0
        elif self.underspeed:
            ske_w = 2.0
        spe_w, ske_w = min(2.0 - ske_w, 1.0), min(ske_w, 1.0)
        seb_error = (spe_dem * spe_w - ske_dem * ske_w) - (spe_est * spe_w - ske_est * ske_w)
        seb_dot_dem = self.hgt_rate_dem * g * spe_w + seb_error / tc
        if seb_dot_dem < -p.sink_max * g:
            seb_dot_dem, self.seb_dot_clip = -p.sink_max * g, -1
        elif seb_dot_dem > p.climb_max * g:
            seb_dot_dem, self.seb_dot_clip = p.climb_max * g, 1
        else:
            self.seb_dot_clip = 0
        seb_dot_error = seb_dot_dem - (spe_dot * spe_w - ske_dot * ske_w)
        total = seb_dot_dem + seb_dot_error * p.pitch_damping
        gain_inv = tas * g
        integ_min = gain_inv * (p.pitch_min - 5.0 * math.pi / 180.0) - total
        integ_max = gain_inv * (p.pitch_max + 5.0 * math.pi / 180.0) - total
        integ_range = integ_max - integ_min
        delta = clamp(seb_dot_error * p.integ_gain * dt, -0.1 * integ_range, 0.1 * integ_range)
        self.pitch_unc = (total + self.integ_seb + delta + self.integ_ke) / gain_inv
        if (self.pitch_unc > p.pitch_max and delta > 0.0) or \
                (self.pitch_unc < p.pitch_min and delta < 0.0):
            coef = 1.0 - dt / (dt + tc)
            self.integ_seb *= coef
            self.integ_ke *= coef
        else:
            self.integ_seb += delta
            self.integ_ke += (ske_est - ske_dem) * ske_w * dt / tc
        self.integ_seb = clamp(self.integ_seb, integ_min, integ_max)
        ke_limit = 0.25 * (p.pitch_max - p.pitch_min) * gain_inv
        self.integ_ke = clamp(self.integ_ke, -ke_limit, ke_limit)
        self.pitch_unc = (total + self.integ_seb + self.integ_ke) / gain_inv
        pitch_dem = clamp(self.pitch_unc, p.pitch_min, p.pitch_max)
        self.pitch = slew(pitch_dem, self.last_pitch, dt * p.vert_accel / tas)
        self.last_pitch = self.pitch
        # throttle (708-831)
        spe_err_max = max(ske_est - 0.5 * p.airspeed_min ** 2, 0.0)
        spe_err_min = min(ske_est - 0.5 * self.tas_max ** 2, 0.0)
        if vtol:
            spe_err_max = spe_err_min = 0.0
        spe_dot_dem = (spe_dem - spe_est) / tc
        if reference is not None:       # path setpoints: their climb rate fed forward (ours)
            spe_dot_dem += self.hgt_rate_dem * g
        ste_error = clamp(spe_dem - spe_est, spe_err_min, spe_err_max) + ske_dem - ske_est
        ste_dot_dem = clamp(spe_dot_dem + ske_dot_dem, self.ste_dot_min, self.ste_dot_max)
        ste_dot_error = ste_dot_dem - spe_dot - ske_dot
        coef = 2.0 * dt
        ste_dot_error = coef * ste_dot_error + (1.0 - coef) * self.ste_dot_error_last
        self.ste_dot_error_last = ste_dot_error
        if self.underspeed:
            throttle = 1.0
            unlimited = throttle
        else:
            k_thr2ste = (self.ste_dot_max - self.ste_dot_min) / (p.throttle_max - p.throttle_min)
            k_ste2thr = 1.0 / (tc * k_thr2ste)
            ff = p.throttle_cruise + ste_dot_dem / k_thr2ste
            throttle = (ste_error + ste_dot_error * p.throttle_damping) * k_ste2thr + ff
            thr_min0 = clamp(p.throttle_min, 0.0, p.throttle_max)
            max_amp = 0.5 * (p.throttle_max - thr_min0)
            i_max = clamp(p.throttle_max - throttle + 0.1, -max_amp, max_amp)
            i_min = clamp(p.throttle_min - throttle - 0.1, -max_amp, max_amp)
            self.integ_thr = clamp(self.integ_thr + ste_error * p.integ_gain * dt * k_ste2thr,
                                   i_min, i_max)
            if p.throttle_slewrate != 0.0:
                increment = dt * (p.throttle_max - thr_min0) * p.throttle_slewrate * 0.01
                throttle = slew(throttle, self.last_throttle, increment)
                self.last_throttle = throttle
            throttle += self.integ_thr
            unlimited = throttle
        if throttle > p.throttle_max:
            throttle, self.thr_clip = p.throttle_max, 1
        elif throttle < p.throttle_min:
            throttle, self.thr_clip = p.throttle_min, -1
        else:
            self.thr_clip = 0
        self.throttle = throttle
        return throttle, unlimited, self.pitch, self.hgt_rate_dem
