"""ArduPlane's tail-sitter forward transition, as ArduPlane 4.6 flies a quad tail-sitter:
a stand-in of ArduPilot's logic on the SWQA's longitudinal plane, not its code.

Sources (docs/baselines.md has the table): ArduPilot master of 2024-08-27 (ArduPlane
V4.6.0-dev, commit 51fe703 of the mirror qwdr123/4.3.8): ArduPlane/tailsitter.cpp,
libraries/AC_AttitudeControl, libraries/AP_TECS, ArduPlane/Parameters.cpp and config.h.
A copter-style quad tail-sitter (Q_TAILSIT_MOTMX set, not Q_FRAME_CLASS 10) keeps the
quadplane defaults: defaults_table_tailsitter (tailsitter.cpp:174-193) applies to dual and
single-motor tail-sitters only, so Q_TRANSITION_MS stays 5000 and Q_A_ANGLE_BOOST 1.

hover (a Q mode, before ``transition_start``)
    The VTOL altitude loop (Q_P_POSZ_P, Q_P_VELZ_P; the hover throttle learnt,
    Q_M_HOVER_LEARN, i.e. the weight) holds the altitude where the flight began, the
    throttle with angle boost; attitude through ArduPilot's shaped target
    (``ShapedAttitude``: Q_A_INPUT_TC, Q_A_ACCEL_P_MAX, Q_A_ANG_PIT_P, rate feed-forward).
transition (TRANSITION_ANGLE_WAIT_FW, tailsitter.cpp:833-858)
    The pitch command tilts from the attitude target's pitch at the start at
    Q_TAILSIT_RAT_FW, at most 85 deg: nav_pitch = initial - RAT_FW dt. When RAT_FW was
    never set, Tailsitter::setup derives it (tailsitter.cpp:211-214): Q_TAILSIT_ANGLE /
    (Q_TRANSITION_MS / 2000) = 45 / 2.5 = 18 deg/s. Throttle: max(hover throttle,
    throttle in) "through the transition", set with angle boost: divided by cos(tilt)
    (``angle_boost``, AC_AttitudeControl_Multi.cpp:350-391). Fixed-wing flight when
    |pitch from the vertical| > Q_TAILSIT_ANGLE, or after the timeout
    (Q_TAILSIT_ANGLE + initial pitch) / RAT_FW x 1.5 s (``transition_fw_complete``,
    tailsitter.cpp:513-533), which counts as complete too: this law never aborts.
    The fixed-wing mode runs from the command on: AP_TECS (control/fixed_wing.py
    ``ApTecs``) in its VTOL stage, its throttle through THR_SLEWRATE (servos.cpp:25-59).
fixed_wing (TRANSITION_DONE)
    AP_TECS in its normal stage to the path's final altitude (a waypoint at the
    take-off's end) at AIRSPEED_CRUISE; the pitch demand may not fall faster than RAT_FW
    from the pitch at the switch until that limit passes 0 or the demand rises above it
    (``set_FW_roll_pitch``, tailsitter.cpp:933-949); + PTCH_TRIM_DEG, rate = error /
    PTCH2SRV_TCONST, the fixed-wing rate loop. Thrust: the slewed TECS throttle.

On a back-transition path (``takes_off`` False) the law starts in
fixed_wing, the aircraft trimmed in level flight, and from the command on (a Q mode
selected) flies back_transition (TRANSITION_ANGLE_WAIT_VTOL), then hover:

back_transition (TRANSITION_ANGLE_WAIT_VTOL, tailsitter.cpp:869-897)
    The fixed-wing attitude controller raises the nose: nav_pitch = initial + RAT_VT dt,
    within +-85 deg (``set_FW_roll_pitch``, tailsitter.cpp:920-931), the initial pitch
    the fixed-wing pitch demand of the last fixed-wing step (tailsitter.cpp:933-936; the
    trimmed pitch when the flight starts with the command), + PTCH_TRIM_DEG, rate = error
    / PTCH2SRV_TCONST, the fixed-wing rate loop. Q_TAILSIT_RAT_VT defaults to 50 deg/s
    (tailsitter.cpp:130-135) and, unlike RAT_FW, is never derived (Tailsitter::setup,
    tailsitter.cpp:211-214, derives RAT_FW only). Throttle: Q_TAILSIT_THR_VT = -1 (its
    default, tailsitter.cpp:137-142) means the hover throttle, or the cruise throttle
    when larger (tailsitter.cpp:297-312), without angle boost. VTOL flight (the
    transition ``done``) when |pitch| > the VTOL transition angle, Q_TAILSIT_ANG_VT = 0
    by default and so Q_TAILSIT_ANGLE (tailsitter.cpp:42-47, 618-624), or after the
    timeout (angle - initial pitch) / RAT_VT x 1.5 s (``transition_vtol_complete``,
    tailsitter.cpp:539-571).
hover (the Q mode, after the back-transition)
    The VTOL loops of the take-off's hover, the altitude where the back-transition ended
    held; the attitude target starts at the attitude of the switch (the VTOL controller
    was relaxed while the fixed-wing flew, quadplane.cpp:1026-1031,
    AC_AttitudeControl.cpp:189-197), and the pitch command may not rise towards the
    vertical faster than RAT_VT from the pitch at the switch (``set_VTOL_roll_pitch_limit``,
    tailsitter.cpp:965-997; the starting point, tailsitter.cpp:891-895).

``controller.ardupilot.setpoints: path`` (preset ``path``) replaces the setpoints by the
reference path's: altitude -Z-bar(t) with its climb rate and vertical acceleration fed
forward in the hover, and the path's altitude and climb rate as TECS's height demand (in
place of its demand filters) with the airspeed of ``controller.airspeed_target``. Thrust
in N (normalized throttle x ``controller.thrust_full``), moments in N m; the rate loops
sized from I_y (docs/baselines.md). Not modelled: Q_ASSIST (off by default), the VTOL
acceleration loop Q_P_ACCZ_* (it needs a measured acceleration: thrust = hover
(1 + a / g) instead), the altitude slope between waypoints, TECS's 10 Hz update (it runs
at the control rate here), gain scaling.
"""

import math
from dataclasses import dataclass

from ..schema import param
from .base import Command, PhasedLaw, airspeed
from .fixed_wing import AIRSPEED_TARGETS, ApTecs, ApTecsParams, airspeed_setpoint
from .loops import (DEG, HOVER_PITCH, BaselineDetails, PitchControl, PitchGains, RateGains,
                    ShapedAttitude, ShapingGains, SpeedRate, VerticalControl, VerticalGains,
                    angle_boost, clamp, ordered_keys, slew)

__all__ = ["ArduPilotConfig", "ArduPilotTailsitterTransition", "AP_MAX_TILT",
           "AP_TIMEOUT_FACTOR", "AP_RAT_VT", "AP_ANG_VT", "PRESETS", "SETPOINTS"]

PRESETS = ("stock", "path")
SETPOINTS = ("autopilot", "path")
AP_MAX_TILT = 85.0 * DEG        # [rad] nav_pitch_cd is constrained to +-8500 cdeg
AP_TIMEOUT_FACTOR = 1.5         # transition_fw_complete: (angle + initial) / rate x 1500 ms
AP_SPEED_RATE_TC = 0.1          # [s] low-pass of the measured airspeed rate (control.loops.SpeedRate)
AP_RAT_VT = 50.0                # [deg/s] Q_TAILSIT_RAT_VT default (tailsitter.cpp:135), never derived
AP_ANG_VT = 0.0                 # [deg] Q_TAILSIT_ANG_VT default; 0: Q_TAILSIT_ANGLE (tailsitter.cpp:47, 618-624)
AP_THR_VT = -1.0                # [%] Q_TAILSIT_THR_VT default; -1: the hover throttle (tailsitter.cpp:142)


def _p(default, unit, doc, path=None, **limits):
    """A key of the section: ArduPilot's default, and the ``path`` preset's value if it
    departs."""
    return param(default, unit, doc, presets=None if path is None else {"path": path}, **limits)


def _rate_limit(value_deg_s):
    """A rate limit [deg/s] as rad/s; 0 means none (ArduPilot's convention)."""
    return value_deg_s * DEG if value_deg_s > 0.0 else math.inf


@dataclass(frozen=True)
class ArduPilotConfig:
    """``controller.ardupilot``: ArduPilot parameter names and defaults (ArduPlane 4.6);
    SI where ArduPilot uses cm, centidegrees or normalized outputs (docs/baselines.md).
    The ``preset`` gives every key a scenario leaves out.

    The defaults are ArduPilot's (2024-08-27 files, the line of each in
    docs/baselines.md): ArduPlane/tailsitter.cpp (Q_TAILSIT_*), quadplane.cpp
    (Q_TRANSITION_MS), AC_AttitudeControl.cpp/.h (Q_A_*), AC_PosControl.cpp and
    AC_WPNav.cpp (Q_P_*, Q_WP_*), AP_TECS.cpp (TECS_*), Parameters.cpp and config.h
    (AIRSPEED_*, THR_*, TRIM_THROTTLE, PTCH_*). Thrust keys: ArduPilot's normalized
    default x ``controller.thrust_full``, TRIM_THROTTLE the SWQA's level-flight thrust;
    the rate loops (Q_A_RAT_PIT_*, PTCH_RATE_*) are sized from I_y; AIRSPEED_CRUISE is the
    SWQA's cruise.
    """

    preset: str = param("stock", "", "parameter set: stock (ArduPlane 4.6's defaults and its "
                        "own setpoints) or path (tuned to follow the reference path; "
                        "docs/baselines.md lists each departure)", choices=PRESETS)
    setpoints: str = _p("autopilot", "", "setpoints: autopilot (ArduPilot's: open-loop "
                        "transition, then TECS to the path's final altitude) or path (the "
                        "reference path's; ours)", "path", choices=SETPOINTS)
    transition_start: float = _p(0.0, "s", "time the front transition is commanded; hover "
                                 "before (ours, not an autopilot parameter)", 1.25, ge=0.0)
    Q_TAILSIT_RAT_FW: float = _p(0.0, "deg/s", "pitch-down rate of the forward transition; 0: "
                                 "never set, derived as Q_TAILSIT_ANGLE / (Q_TRANSITION_MS / "
                                 "2000) (ArduPilot's declared default 50 applies only when set)",
                                 50.0, ge=0.0)
    Q_TAILSIT_ANGLE: float = _p(45.0, "deg", "tilt from vertical that completes the forward "
                                "transition (ArduPilot default 45)", 60.0, gt=0.0, lt=90.0)
    Q_TRANSITION_MS: float = _p(5000.0, "ms", "transition time; derives Q_TAILSIT_RAT_FW when "
                                "that is not set (ArduPilot default 5000)", gt=0.0)
    Q_A_ANGLE_BOOST: bool = _p(True, "", "angle boost: the VTOL throttle divided by cos(tilt) "
                               "(ArduPilot default on)")
    Q_A_INPUT_TC: float = _p(0.2, "s", "attitude input shaping time constant (ArduPlane "
                             "default 0.2)", ge=0.0)
    Q_A_ACCEL_P_MAX: float = _p(1100.0, "deg/s^2", "largest pitch acceleration of the shaped "
                                "attitude target; 0: none (ArduPilot default 110000 cdeg/s^2)",
                                ge=0.0)
    Q_P_POSZ_P: float = _p(1.0, "1/s", "VTOL altitude error -> climb rate (ArduPilot default "
                           "1)", ge=0.0)
    Q_P_VELZ_P: float = _p(5.0, "1/s", "VTOL climb-rate error -> acceleration (ArduPilot "
                           "default 5)", ge=0.0)
    Q_WP_SPEED_UP: float = _p(2.5, "m/s", "highest VTOL climb-rate setpoint (ArduPilot: 250 "
                              "cm/s)", 6.0, gt=0.0)
    Q_WP_SPEED_DN: float = _p(1.5, "m/s", "highest VTOL sink-rate setpoint (ArduPilot: 150 "
                              "cm/s)", gt=0.0)
    thrust_min: float = _p(0.0, "N", "lowest VTOL thrust (ArduPilot: Q_M_SPIN_MIN, a throttle "
                           "share)", ge=0.0)
    thrust_max: float = _p(31.4, "N", "highest VTOL thrust (full thrust)", gt=0.0)
    Q_A_ANG_PIT_P: float = _p(4.5, "1/s", "VTOL pitch error -> rate setpoint (ArduPilot "
                              "default 4.5)", ge=0.0)
    Q_A_RATE_P_MAX: float = _p(0.0, "deg/s", "largest VTOL pitch-rate setpoint; 0: none "
                               "(ArduPilot default 0)", ge=0.0)
    Q_A_RATE_FF_ENAB: bool = _p(True, "", "shape the attitude target and feed its rate "
                                "forward (ArduPilot ATC_RATE_FF_ENAB, default on)")
    Q_A_RAT_PIT_P: float = _p(1.2, "N m s/rad", "VTOL pitch-rate error -> moment (I_y x 25 "
                              "rad/s)", ge=0.0)
    Q_A_RAT_PIT_I: float = _p(1.2, "N m/rad", "integral of the VTOL rate error -> moment",
                              ge=0.0)
    Q_A_RAT_PIT_D: float = _p(0.002, "N m s^2/rad", "VTOL pitch acceleration -> moment",
                              ge=0.0)
    Q_A_RAT_PIT_IMAX: float = _p(0.5, "N m", "limit of the VTOL rate integrator", gt=0.0)
    PTCH2SRV_TCONST: float = _p(0.5, "s", "fixed-wing attitude time constant: rate setpoint = "
                                "error / TCONST (ArduPilot default 0.5)", gt=0.0)
    PTCH2SRV_RMAX_UP: float = _p(0.0, "deg/s", "largest nose-up fixed-wing rate; 0: none "
                                 "(ArduPilot default 0)", ge=0.0)
    PTCH2SRV_RMAX_DN: float = _p(0.0, "deg/s", "largest nose-down fixed-wing rate; 0: none "
                                 "(ArduPilot default 0)", ge=0.0)
    PTCH_RATE_P: float = _p(0.72, "N m s/rad", "fixed-wing pitch-rate error -> moment (I_y x "
                            "15 rad/s)", ge=0.0)
    PTCH_RATE_I: float = _p(2.0, "N m/rad", "integral of the fixed-wing rate error -> moment",
                            ge=0.0)
    PTCH_RATE_D: float = _p(0.0, "N m s^2/rad", "fixed-wing pitch acceleration -> moment",
                            ge=0.0)
    PTCH_RATE_FF: float = _p(0.0, "N m s/rad", "fixed-wing rate setpoint -> moment", ge=0.0)
    PTCH_RATE_IMAX: float = _p(0.5, "N m", "limit of the fixed-wing rate integrator", gt=0.0)
    AIRSPEED_CRUISE: float = _p(15.0, "m/s", "cruise airspeed, TECS's demand (ArduPlane ships "
                                "12 for its default airframe; the SWQA's cruise, the path's VN)",
                                gt=0.0)
    AIRSPEED_MIN: float = _p(9.0, "m/s", "lowest airspeed demand (ArduPlane default 9)",
                             gt=0.0)
    AIRSPEED_MAX: float = _p(22.0, "m/s", "highest airspeed demand (ArduPlane default 22)",
                             gt=0.0)
    TECS_TIME_CONST: float = _p(5.0, "s", "TECS time constant (ArduPilot default 5)", gt=0.0)
    TECS_THR_DAMP: float = _p(0.5, "-", "TECS throttle damping (ArduPilot default 0.5)",
                              ge=0.0)
    TECS_INTEG_GAIN: float = _p(0.3, "1/s", "TECS integrator gain, throttle and pitch "
                                "(ArduPilot default 0.3)", ge=0.0)
    TECS_PTCH_DAMP: float = _p(0.3, "-", "TECS pitch damping (ArduPilot default 0.3)",
                               ge=0.0)
    TECS_SPDWEIGHT: float = _p(1.0, "-", "TECS speed weight: 0 pitch holds altitude "
                               "(ArduPilot default 1)", ge=0.0, le=2.0)
    TECS_CLMB_MAX: float = _p(5.0, "m/s", "TECS climb-rate limit, and the climb rate at full "
                              "throttle (ArduPilot default 5)", gt=0.0)
    TECS_SINK_MIN: float = _p(2.0, "m/s", "TECS sink rate at the lowest throttle (ArduPilot "
                              "default 2)", gt=0.0)
    TECS_SINK_MAX: float = _p(5.0, "m/s", "TECS sink-rate limit (ArduPilot default 5)", gt=0.0)
    TECS_VERT_ACC: float = _p(7.0, "m/s^2", "TECS vertical acceleration limit (ArduPilot "
                              "default 7)", gt=0.0)
    TECS_SPD_OMEGA: float = _p(2.0, "rad/s", "TECS airspeed complementary filter (ArduPilot "
                               "default 2)", gt=0.0)
    TECS_HDEM_TCONST: float = _p(3.0, "s", "TECS height-demand filter time constant "
                                 "(ArduPilot default 3)", gt=0.0)
    TECS_PITCH_MAX: float = _p(15.0, "deg", "highest TECS pitch demand; 0: PTCH_LIM_MAX_DEG "
                               "(ArduPilot default 15)", 45.0)
    TECS_PITCH_MIN: float = _p(0.0, "deg", "lowest TECS pitch demand; 0 or above: "
                               "PTCH_LIM_MIN_DEG (ArduPilot default 0)")
    PTCH_LIM_MAX_DEG: float = _p(20.0, "deg", "highest fixed-wing pitch demand (ArduPlane "
                                 "default 20)", 45.0)
    PTCH_LIM_MIN_DEG: float = _p(-25.0, "deg", "lowest fixed-wing pitch demand (ArduPlane "
                                 "default -25)")
    PTCH_TRIM_DEG: float = _p(0.0, "deg", "pitch offset added to the fixed-wing pitch demand "
                              "(ArduPilot default 0)")
    TRIM_THROTTLE: float = _p(1.18, "N", "cruise thrust: level flight at AIRSPEED_CRUISE "
                              "(ArduPlane: 45 % for its airframes)", ge=0.0)
    THR_MIN: float = _p(0.0, "N", "lowest fixed-wing thrust (ArduPilot default 0 %)", ge=0.0)
    THR_MAX: float = _p(31.4, "N", "highest fixed-wing thrust (ArduPilot: 100 %)", gt=0.0)
    THR_SLEWRATE: float = _p(100.0, "%/s", "fixed-wing throttle slew rate, of the full range; "
                             "0: none (ArduPilot default 100)", ge=0.0)

    def __post_init__(self):
        ordered_keys(self, "ardupilot", ("thrust_min", "thrust_max"), ("THR_MIN", "THR_MAX"),
                     ("PTCH_LIM_MIN_DEG", "PTCH_LIM_MAX_DEG"), ("AIRSPEED_MIN", "AIRSPEED_MAX"))
        ordered_keys(self, "ardupilot", ("AIRSPEED_MIN", "AIRSPEED_CRUISE"),
                     ("AIRSPEED_CRUISE", "AIRSPEED_MAX"), strict=False)

    def transition_rate(self):
        """[deg/s] Q_TAILSIT_RAT_FW, or when never set (0) the rate Tailsitter::setup
        derives: Q_TAILSIT_ANGLE / (Q_TRANSITION_MS / 2000)."""
        if self.Q_TAILSIT_RAT_FW > 0.0:
            return self.Q_TAILSIT_RAT_FW
        return self.Q_TAILSIT_ANGLE / (self.Q_TRANSITION_MS / 2000.0)

    def vertical_gains(self):
        return VerticalGains(self.Q_P_POSZ_P, self.Q_P_VELZ_P, 0.0, 0.0, self.Q_WP_SPEED_UP,
                             self.Q_WP_SPEED_DN, self.thrust_min, self.thrust_max)

    def shaping_gains(self):
        return ShapingGains(self.Q_A_INPUT_TC, self.Q_A_ACCEL_P_MAX * DEG, self.Q_A_ANG_PIT_P,
                            _rate_limit(self.Q_A_RATE_P_MAX), self.Q_A_RATE_FF_ENAB,
                            RateGains(self.Q_A_RAT_PIT_P, self.Q_A_RAT_PIT_I, self.Q_A_RAT_PIT_D,
                                      0.0, self.Q_A_RAT_PIT_IMAX))

    def fixed_wing_pitch_gains(self):
        return PitchGains(1.0 / self.PTCH2SRV_TCONST, _rate_limit(self.PTCH2SRV_RMAX_UP),
                          RateGains(self.PTCH_RATE_P, self.PTCH_RATE_I, self.PTCH_RATE_D,
                                    self.PTCH_RATE_FF, self.PTCH_RATE_IMAX),
                          rate_min=-_rate_limit(self.PTCH2SRV_RMAX_DN))

    def pitch_limits(self):
        """(min, max) [rad] of the TECS pitch demand (AP_TECS.cpp:1257-1267)."""
        high = (self.PTCH_LIM_MAX_DEG if self.TECS_PITCH_MAX == 0.0
                else min(self.TECS_PITCH_MAX, self.PTCH_LIM_MAX_DEG))
        low = (self.PTCH_LIM_MIN_DEG if self.TECS_PITCH_MIN >= 0.0
               else max(self.TECS_PITCH_MIN, self.PTCH_LIM_MIN_DEG))
        return low * DEG, max(high, low) * DEG

    def tecs_params(self, thrust_full):
        """ApTecsParams, the thrust keys [N] normalized by ``thrust_full`` [N]."""
        low, high = self.pitch_limits()
        return ApTecsParams(
            climb_max=self.TECS_CLMB_MAX, sink_min=self.TECS_SINK_MIN,
            sink_max=self.TECS_SINK_MAX, time_const=self.TECS_TIME_CONST,
            throttle_damping=self.TECS_THR_DAMP, integ_gain=self.TECS_INTEG_GAIN,
            vert_accel=self.TECS_VERT_ACC, speed_omega=self.TECS_SPD_OMEGA,
            speed_weight=self.TECS_SPDWEIGHT, pitch_damping=self.TECS_PTCH_DAMP,
            pitch_max=high, pitch_min=low, height_demand_tc=self.TECS_HDEM_TCONST,
            airspeed_cruise=self.AIRSPEED_CRUISE, airspeed_min=self.AIRSPEED_MIN,
            airspeed_max=self.AIRSPEED_MAX, throttle_cruise=self.TRIM_THROTTLE / thrust_full,
            throttle_min=self.THR_MIN / thrust_full, throttle_max=self.THR_MAX / thrust_full,
            throttle_slewrate=self.THR_SLEWRATE)


class ArduPilotTailsitterTransition(PhasedLaw):
    """ArduPlane's forward transition of the module docstring.

    Parameters
    ----------
    config : ArduPilotConfig.
    aircraft : AircraftParams the autopilot is tuned for (its weight: the learnt hover
        throttle).
    control_period : float, s.
    thrust_full : float, N; normalized throttle 1.
    final_altitude : float, m; the path's altitude at t_N, the fixed-wing target.
    airspeed_target : ``path`` or ``final`` (path setpoints only).
    final_speed : float, m/s; VN of the path.
    back_transition_start : float, s, or None; the back-transition is commanded from
        this time on. None: the take-off, never.
    takes_off : bool or None; the flight starts in hover and flies the transition (a
        take-off, a whole flight), else in fixed_wing (a back-transition path). None:
        ``back_transition_start is None``.
    back_transition_rate : float, deg/s; Q_TAILSIT_RAT_VT (ArduPilot default 50).
    back_transition_angle : float, deg; Q_TAILSIT_ANG_VT (0: Q_TAILSIT_ANGLE).
    """

    def __init__(self, config, aircraft, control_period, thrust_full=31.4, final_altitude=0.0,
                 airspeed_target="path", final_speed=15.0, back_transition_start=None,
                 takes_off=None, back_transition_rate=AP_RAT_VT, back_transition_angle=AP_ANG_VT):
        if airspeed_target not in AIRSPEED_TARGETS:
            raise ValueError(f"airspeed_target {airspeed_target!r}: one of {AIRSPEED_TARGETS}")
        self.config = config
        self.control_period = dt = float(control_period)
        self.thrust_full = float(thrust_full)
        self.final_altitude = float(final_altitude)
        self.airspeed_target = airspeed_target
        self.final_speed = float(final_speed)
        self.path_setpoints = config.setpoints == "path"
        self.transition_start = config.transition_start
        self.hover_thrust = aircraft.mass * aircraft.gravity
        self.vertical = VerticalControl(config.vertical_gains(), self.hover_thrust,
                                        aircraft.gravity, dt)
        self.attitude = ShapedAttitude(config.shaping_gains(), dt)
        self.fw_pitch = PitchControl(config.fixed_wing_pitch_gains(), dt)
        self.tecs = ApTecs(config.tecs_params(self.thrust_full), dt)
        self.speed_rate = SpeedRate(AP_SPEED_RATE_TC, dt)
        self.tilt_rate = config.transition_rate() * DEG        # [rad/s]
        self.back_rate = float(back_transition_rate) * DEG      # [rad/s] RAT_VT
        # [deg] get_transition_angle_vtol (tailsitter.cpp:618-624)
        self.back_angle = (config.Q_TAILSIT_ANGLE if back_transition_angle == 0.0
                           else float(back_transition_angle))
        self.set_commands(back_transition_start, takes_off)
        self.reset()

    def reset_loops(self):
        self.vertical.reset()
        self.attitude.reset(HOVER_PITCH)
        self.fw_pitch.reset()
        self.speed_rate.reset()
        self.tecs.started = False
        self.hold_altitude = None
        self.throttle_in = 0.0         # [N] the attitude controller's throttle before boost
        self.initial_tilt = 0.0        # [rad] attitude target's pitch from vertical at the start
        self.fw_throttle = None        # [-] the fixed-wing throttle output (slewed)
        self.fw_limit_pitch = None     # [rad] Theta at the switch; None: limiter off
        self.fw_nav_pitch = None       # [rad] the last fixed-wing pitch demand (nav_pitch)
        self.back_initial_pitch = 0.0  # [rad] nav_pitch at the back-transition's start
        self.vtol_limit_pitch = None   # [rad] Theta at the switch to VTOL; None: limiter off

    # -- phase logic ------------------------------------------------------------------
    def transition_pitch_command(self, elapsed):
        """Theta_cmd [rad] ``elapsed`` [s] into the transition: nav_pitch = initial -
        RAT_FW elapsed in the VTOL frame, within +-85 deg."""
        tilt = clamp(self.initial_tilt + self.tilt_rate * elapsed, -AP_MAX_TILT, AP_MAX_TILT)
        return HOVER_PITCH - tilt

    def transition_timeout(self):
        """[s]: (Q_TAILSIT_ANGLE + initial pitch) / RAT_FW x 1.5, the initial pitch [deg] in
        the VTOL frame, positive nose up (a tilt forward lowers it)."""
        initial_deg = -self.initial_tilt / DEG
        return AP_TIMEOUT_FACTOR * (self.config.Q_TAILSIT_ANGLE + initial_deg) / (
            self.tilt_rate / DEG)

    def transition_complete(self, pitch, elapsed):
        """'' while waiting, else why fixed-wing flight starts: the tilt passed
        Q_TAILSIT_ANGLE or the timeout ran out."""
        if abs(HOVER_PITCH - pitch) > self.config.Q_TAILSIT_ANGLE * DEG:
            return "Q_TAILSIT_ANGLE reached"
        if elapsed > self.transition_timeout():
            return "transition timeout"
        return ""

    def back_transition_pitch_command(self, elapsed):
        """nav_pitch [rad] ``elapsed`` [s] into the back-transition: initial + RAT_VT
        elapsed, within +-85 deg (tailsitter.cpp:928-930)."""
        return clamp(self.back_initial_pitch + self.back_rate * elapsed, -AP_MAX_TILT,
                     AP_MAX_TILT)

    def back_transition_timeout(self):
        """[s]: (angle - initial pitch) / RAT_VT x 1.5 (tailsitter.cpp:567)."""
        return AP_TIMEOUT_FACTOR * (self.back_angle - self.back_initial_pitch / DEG) / (
            self.back_rate / DEG)

    def back_transition_complete(self, pitch, elapsed):
        """'' while raising the nose, else why VTOL flight starts (tailsitter.cpp:554-571):
        |pitch| past the VTOL transition angle, or the timeout."""
        if abs(pitch) > self.back_angle * DEG:
            return "Q_TAILSIT_ANGLE reached"
        if elapsed > self.back_transition_timeout():
            return "transition timeout"
        return ""

    def vtol_pitch_command(self, elapsed):
        """Theta_cmd [rad] of the VTOL hover ``elapsed`` [s] after the switch: the vertical,
        but not nearer to it than RAT_VT elapsed from the pitch at the switch while that
        limit has not passed the vertical (``set_VTOL_roll_pitch_limit``,
        tailsitter.cpp:965-997; in its VTOL frame, pitch 0 is the vertical)."""
        if self.vtol_limit_pitch is None:
            return HOVER_PITCH
        initial = self.vtol_limit_pitch - HOVER_PITCH
        change = self.back_rate * elapsed
        if change > abs(initial):
            self.vtol_limit_pitch = None
            return HOVER_PITCH
        limit = initial + change if initial < 0.0 else initial - change
        if (initial < 0.0 and 0.0 > limit) or (initial >= 0.0 and 0.0 < limit):
            return HOVER_PITCH + limit
        self.vtol_limit_pitch = None
        return HOVER_PITCH

    def fixed_wing_pitch_limit(self, pitch_sp, elapsed):
        """The pitch demand [rad] after the post-transition limiter: at least Theta_switch -
        RAT_FW elapsed while that limit is above 0 and above the demand."""
        if self.fw_limit_pitch is None:
            return pitch_sp
        limit = self.fw_limit_pitch - self.tilt_rate * elapsed
        if limit <= 0.0 or pitch_sp >= limit:
            self.fw_limit_pitch = None
            return pitch_sp
        return limit

    def update_phase(self, t, measured_state, ref):
        pitch = measured_state[4]
        if self.hold_altitude is None:
            self.hold_altitude = -measured_state[1]
        if self.transition_commanded(t):
            self.enter("transition", t, "transition command")
            self.initial_tilt = clamp(HOVER_PITCH - self.attitude.target, -AP_MAX_TILT,
                                      AP_MAX_TILT)
        if self.phase == "transition":
            reason = self.transition_complete(pitch, t - self.phase_start)
            if reason:
                self.enter("fixed_wing", t, reason)
                self.fw_limit_pitch = clamp(pitch, -AP_MAX_TILT, AP_MAX_TILT)
        elif self.phase == "fixed_wing" and self.back_transition_commanded(t):
            self.enter("back_transition", t, "back-transition command")
            # tailsitter.cpp:933-936: nav_pitch of the last fixed-wing step; a flight that
            # starts with the command starts trimmed, its demand the pitch it flies
            start = pitch if self.fw_nav_pitch is None else self.fw_nav_pitch
            self.back_initial_pitch = clamp(start, -AP_MAX_TILT, AP_MAX_TILT)
        if self.phase == "back_transition":
            reason = self.back_transition_complete(pitch, t - self.phase_start)
            if reason:
                self.enter("hover", t, reason)
                self.hold_altitude = -measured_state[1]
                self.vtol_limit_pitch = pitch
                self.attitude.reset(pitch)
                self.vertical.reset()

    # -- the phases -------------------------------------------------------------------
    def _vtol_thrust(self, thrust_in, pitch):
        """(thrust [N], boosted thrust before the VTOL limits [N])."""
        c = self.config
        boosted = angle_boost(thrust_in, HOVER_PITCH - pitch) if c.Q_A_ANGLE_BOOST else thrust_in
        return clamp(boosted, c.thrust_min, c.thrust_max), boosted

    def _tecs(self, measured_state, ref, vtol):
        """AP_TECS and the slewed fixed-wing throttle of this step."""
        _, z, _, z_dot, pitch, _ = measured_state
        speed = airspeed(measured_state)
        if self.path_setpoints:
            speed_dem, _ = airspeed_setpoint(self.airspeed_target, ref, self.final_speed)
            reference = (-ref.Z, -ref.Z_dot)
        else:
            speed_dem, reference = self.config.AIRSPEED_CRUISE, None
        throttle, unlimited, pitch_dem, climb_dem = self.tecs.step(
            -z, -z_dot, speed, self.speed_rate.rate, pitch, self.final_altitude, speed_dem, vtol,
            reference)
        rate = self.config.THR_SLEWRATE
        if self.fw_throttle is None or rate <= 0.0:
            self.fw_throttle = throttle
        else:
            self.fw_throttle = slew(throttle, self.fw_throttle, rate * 0.01 * self.control_period)
        return throttle, unlimited, pitch_dem, climb_dem

    def _command(self, thrust, moment, parts, pitch_sp, rate_sp, climb_sp, measured_state,
                 elapsed):
        return Command(thrust, moment, parts, self.phase,
                       BaselineDetails(pitch_sp, rate_sp, climb_sp, airspeed(measured_state),
                                       elapsed, self.event))

    def step(self, t, measured_state, ref):
        self.speed_rate.update(airspeed(measured_state))
        return super().step(t, measured_state, ref)

    def fly_hover(self, t, measured_state, ref, elapsed):
        _, z, _, z_dot, pitch, rate = measured_state
        setpoints = ((-ref.Z, -ref.Z_dot, -ref.Z_ddot) if self.path_setpoints
                     else (self.hold_altitude, None, None))
        thrust_in, unlimited, climb_sp = self.vertical.step(*setpoints, -z, -z_dot)
        self.throttle_in = thrust_in
        thrust, boosted = self._vtol_thrust(thrust_in, pitch)
        command = self.vtol_pitch_command(elapsed)
        moment, rate_sp = self.attitude.step(command, pitch, rate)
        hover = self.hover_thrust
        parts = (("hover", hover, 0.0), ("vertical", unlimited - hover, 0.0),
                 ("boost", boosted - thrust_in, 0.0),
                 ("limit", thrust - boosted + thrust_in - unlimited, 0.0), ("pitch", 0.0, moment))
        return self._command(thrust, moment, parts, command, rate_sp, climb_sp,
                             measured_state, elapsed)

    def fly_back_transition(self, t, measured_state, ref, elapsed):
        pitch, rate = measured_state[4], measured_state[5]
        nav_pitch = self.back_transition_pitch_command(elapsed)
        pitch_sp = nav_pitch + self.config.PTCH_TRIM_DEG * DEG
        moment, rate_sp = self.fw_pitch.step(pitch_sp, pitch, rate)
        # Q_TAILSIT_THR_VT < 0: max(hover throttle, cruise throttle) (tailsitter.cpp:299-312)
        thrust = max(self.hover_thrust, self.config.TRIM_THROTTLE)
        parts = (("transition_throttle", thrust, 0.0), ("pitch", 0.0, moment))
        return self._command(thrust, moment, parts, pitch_sp, rate_sp, math.nan, measured_state,
                             elapsed)

    def fly_transition(self, t, measured_state, ref, elapsed):
        pitch, rate = measured_state[4], measured_state[5]
        command = self.transition_pitch_command(elapsed)
        moment, rate_sp = self.attitude.step(command, pitch, rate)
        self.throttle_in = max(self.hover_thrust, self.throttle_in)
        thrust, boosted = self._vtol_thrust(self.throttle_in, pitch)
        self._tecs(measured_state, ref, vtol=True)
        parts = (("transition_throttle", self.throttle_in, 0.0),
                 ("boost", boosted - self.throttle_in, 0.0), ("limit", thrust - boosted, 0.0),
                 ("pitch", 0.0, moment))
        return self._command(thrust, moment, parts, command, rate_sp, math.nan, measured_state,
                             elapsed)

    def fly_fixed_wing(self, t, measured_state, ref, elapsed):
        c = self.config
        pitch, rate = measured_state[4], measured_state[5]
        throttle, unlimited, pitch_dem, climb_sp = self._tecs(measured_state, ref, vtol=False)
        nav_pitch = self.fixed_wing_pitch_limit(pitch_dem, elapsed)
        self.fw_nav_pitch = nav_pitch
        pitch_sp = nav_pitch + c.PTCH_TRIM_DEG * DEG
        moment, rate_sp = self.fw_pitch.step(pitch_sp, pitch, rate)
        full = self.thrust_full
        thrust = self.fw_throttle * full
        trim = c.TRIM_THROTTLE
        parts = (("trim", trim, 0.0), ("energy", unlimited * full - trim, 0.0),
                 ("limit", (throttle - unlimited) * full, 0.0),
                 ("slew", thrust - throttle * full, 0.0), ("pitch", 0.0, moment))
        return self._command(thrust, moment, parts, pitch_sp, rate_sp, climb_sp, measured_state,
                             elapsed)
