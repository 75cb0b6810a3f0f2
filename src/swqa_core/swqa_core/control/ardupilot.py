"""ArduPilot-style tail-sitter forward transition: a stand-in of ArduPlane's logic, not its
code.

It mirrors ArduPlane's tailsitter.cpp (``Tailsitter_Transition::update``,
``Tailsitter::transition_fw_complete``, ``set_FW_roll_pitch``):

hover (t < controller.ardupilot.transition_start)
    Theta_sp = 90 deg; thrust from the VTOL altitude loop (Q_P_POSZ_P, Q_P_VELZ_P, with
    the setpoint's climb rate and acceleration fed forward); pitch moment from the VTOL
    attitude and rate loops (Q_A_ANG_PIT_P, Q_A_RAT_PIT_*).
transition (TRANSITION_ANGLE_WAIT_FW)
    The pitch setpoint tilts at the fixed rate Q_TAILSIT_RAT_FW from hover (ArduPilot's
    ``nav_pitch_cd = initial - RAT_FW dt``, limited to 85 deg of tilt), its rate fed
    forward to the rate loop (ATC_RATE_FF_ENAB); the throttle is held at the larger of
    the hover throttle and the throttle at the start of the transition ("set throttle at
    either hover throttle or current throttle, whichever is higher, through the
    transition"). Fixed-wing flight starts when the tilt from vertical passes
    Q_TAILSIT_ANGLE, or on the timeout (Q_TAILSIT_ANGLE + initial tilt) / RAT_FW x 1.5,
    which ArduPilot treats as complete too: this law never aborts.
fixed_wing (TRANSITION_DONE)
    Thrust and pitch setpoint from the shared energy hold (control/fixed_wing.py, TECS_*
    parameters); the pitch setpoint may not fall faster than Q_TAILSIT_RAT_FW from the
    pitch at the switch until that limit passes 0 or the demand rises above it (ArduPilot's
    ``fw_limit``); the moment from the fixed-wing loops (PTCH2SRV_TCONST, PTCH_RATE_*).

Setpoints: altitude -Z-bar(t) of the reference path with its climb rate fed forward
(ArduPilot's TECS feeds the demand's rate forward: TECS height-rate feedforward 1), the
airspeed per ``controller.airspeed_target``. Gains in SI (N m), tuned for the 1.6 kg SWQA
(docs/baselines.md). Not modelled: Q_ASSIST, the VTOL acceleration loop (Q_P_ACCZ_*: it
needs a measured acceleration; the learnt hover throttle, the weight, stands in), the
TECS height-demand filter (TECS_HDEM_TCONST) and underspeed logic, gain scaling.
"""

import math
from dataclasses import dataclass

from ..schema import param
from .base import Command, Controller, airspeed
from .fixed_wing import EnergyHold, EnergyHoldGains, airspeed_setpoint
from .loops import (DEG, HOVER_PITCH, BaselineDetails, PitchControl, PitchGains,
                    VerticalControl, VerticalGains)

__all__ = ["ArduPilotConfig", "ArduPilotTailsitterTransition", "AP_MAX_TILT",
           "AP_TIMEOUT_FACTOR"]

AP_MAX_TILT = 85.0 * DEG        # [rad] nav_pitch_cd is constrained to +-8500 cdeg
AP_TIMEOUT_FACTOR = 1.5         # transition_fw_complete: (angle + initial) / rate x 1.5


def _rate_limit(value_deg_s):
    """A rate limit [deg/s] as rad/s; 0 means none (ArduPilot's convention)."""
    return value_deg_s * DEG if value_deg_s > 0.0 else math.inf


@dataclass(frozen=True)
class ArduPilotConfig:
    """``controller.ardupilot``: ArduPilot parameter names (SI where ArduPilot uses cm,
    centidegrees or normalized outputs; docs/baselines.md)."""

    transition_start: float = param(1.5, "s", "time the front transition is commanded; "
                                    "hover before (ours, not an autopilot parameter)", ge=0.0)
    Q_TAILSIT_RAT_FW: float = param(50.0, "deg/s", "pitch-down rate of the forward "
                                    "transition (ArduPilot default 50)", gt=0.0)
    Q_TAILSIT_ANGLE: float = param(45.0, "deg", "tilt from vertical that completes the "
                                   "forward transition (ArduPilot default 45)", gt=0.0, lt=90.0)
    Q_P_POSZ_P: float = param(1.0, "1/s", "VTOL altitude error -> climb rate (ArduPilot "
                              "default 1)", ge=0.0)
    Q_P_VELZ_P: float = param(5.0, "1/s", "VTOL climb-rate error -> acceleration (ArduPilot "
                              "default 5)", ge=0.0)
    Q_WP_SPEED_UP: float = param(6.0, "m/s", "highest VTOL climb-rate setpoint (ArduPilot: "
                                 "250 cm/s; the path climbs at up to 5.7)", gt=0.0)
    Q_WP_SPEED_DN: float = param(1.5, "m/s", "highest VTOL sink-rate setpoint (ArduPilot: "
                                 "150 cm/s)", gt=0.0)
    thrust_min: float = param(0.0, "N", "lowest VTOL thrust (ArduPilot: Q_M_SPIN_MIN, a "
                              "throttle share)", ge=0.0)
    thrust_max: float = param(31.4, "N", "highest VTOL thrust (2 x the weight)", gt=0.0)
    Q_A_ANG_PIT_P: float = param(4.5, "1/s", "VTOL pitch error -> rate setpoint (ArduPilot "
                                 "default 4.5)", ge=0.0)
    Q_A_RATE_P_MAX: float = param(0.0, "deg/s", "largest VTOL pitch-rate setpoint; 0: none "
                                  "(ArduPilot default 0)", ge=0.0)
    Q_A_RATE_FF_ENAB: bool = param(True, "", "feed the attitude target's rate forward to "
                                   "the rate loop (ArduPilot ATC_RATE_FF_ENAB, default on)")
    Q_A_RAT_PIT_P: float = param(1.2, "N m s/rad", "VTOL pitch-rate error -> moment (I_y x "
                                 "25 rad/s)", ge=0.0)
    Q_A_RAT_PIT_I: float = param(1.2, "N m/rad", "integral of the VTOL rate error -> moment",
                                 ge=0.0)
    Q_A_RAT_PIT_D: float = param(0.002, "N m s^2/rad", "VTOL pitch acceleration -> moment",
                                 ge=0.0)
    Q_A_RAT_PIT_IMAX: float = param(0.5, "N m", "limit of the VTOL rate integrator", gt=0.0)
    PTCH2SRV_TCONST: float = param(0.4, "s", "fixed-wing attitude time constant: rate "
                                   "setpoint = error / TCONST (ArduPilot default 0.5)", gt=0.0)
    PTCH2SRV_RMAX_UP: float = param(0.0, "deg/s", "largest nose-up fixed-wing rate; 0: none "
                                    "(ArduPilot default 0)", ge=0.0)
    PTCH2SRV_RMAX_DN: float = param(0.0, "deg/s", "largest nose-down fixed-wing rate; 0: none "
                                    "(ArduPilot default 0)", ge=0.0)
    PTCH_RATE_P: float = param(0.72, "N m s/rad", "fixed-wing pitch-rate error -> moment "
                               "(I_y x 15 rad/s)", ge=0.0)
    PTCH_RATE_I: float = param(2.0, "N m/rad", "integral of the fixed-wing rate error -> "
                               "moment", ge=0.0)
    PTCH_RATE_D: float = param(0.0, "N m s^2/rad", "fixed-wing pitch acceleration -> moment",
                               ge=0.0)
    PTCH_RATE_FF: float = param(0.0, "N m s/rad", "fixed-wing rate setpoint -> moment",
                                ge=0.0)
    PTCH_RATE_IMAX: float = param(0.5, "N m", "limit of the fixed-wing rate integrator",
                                  gt=0.0)
    TECS_TIME_CONST: float = param(5.0, "s", "TECS time constant of altitude and airspeed "
                                   "(ArduPilot default 5)", gt=0.0)
    TECS_THR_DAMP: float = param(0.5, "-", "TECS total-energy-rate error -> thrust "
                                 "(ArduPilot default 0.5)", ge=0.0)
    TECS_INTEG_GAIN: float = param(0.3, "1/s", "TECS integrator gain, thrust and pitch "
                                   "(ArduPilot default 0.3)", ge=0.0)
    TECS_PTCH_DAMP: float = param(1.0, "-", "TECS energy-balance-rate error -> pitch "
                                  "(ArduPilot default 0.3)", ge=0.0)
    TECS_SPDWEIGHT: float = param(0.0, "-", "TECS speed weight: 0 pitch holds altitude "
                                  "(ArduPilot default 1)", ge=0.0, le=2.0)
    TECS_CLMB_MAX: float = param(8.0, "m/s", "TECS highest climb-rate setpoint (ArduPilot "
                                 "default 5)", gt=0.0)
    TECS_SINK_MAX: float = param(5.0, "m/s", "TECS highest sink-rate setpoint (ArduPilot "
                                 "default 5)", gt=0.0)
    TECS_PITCH_MAX: float = param(45.0, "deg", "highest fixed-wing pitch setpoint (ArduPilot "
                                  "default 15)")
    TECS_PITCH_MIN: float = param(-25.0, "deg", "lowest fixed-wing pitch setpoint (ArduPilot "
                                  "PTCH_LIM_MIN_DEG default -25)")
    PTCH_TRIM_DEG: float = param(3.0, "deg", "pitch offset added to the fixed-wing pitch "
                                 "setpoint: level flight at 15 m/s (ArduPilot default 0)")
    TRIM_THROTTLE: float = param(1.18, "N", "fixed-wing trim thrust: level flight at 15 m/s",
                                 ge=0.0)
    THR_MIN: float = param(0.0, "N", "lowest fixed-wing thrust (ArduPilot default 0 %)", ge=0.0)
    THR_MAX: float = param(31.4, "N", "highest fixed-wing thrust (ArduPilot: 100 %)", gt=0.0)

    def vertical_gains(self):
        return VerticalGains(self.Q_P_POSZ_P, self.Q_P_VELZ_P, 0.0, 0.0, self.Q_WP_SPEED_UP,
                             self.Q_WP_SPEED_DN, self.thrust_min, self.thrust_max)

    def vtol_pitch_gains(self):
        return PitchGains(self.Q_A_ANG_PIT_P, _rate_limit(self.Q_A_RATE_P_MAX),
                          self.Q_A_RAT_PIT_P, self.Q_A_RAT_PIT_I, self.Q_A_RAT_PIT_D, 0.0,
                          self.Q_A_RAT_PIT_IMAX, setpoint_rate_ff=self.Q_A_RATE_FF_ENAB)

    def fixed_wing_pitch_gains(self):
        return PitchGains(1.0 / self.PTCH2SRV_TCONST, _rate_limit(self.PTCH2SRV_RMAX_UP),
                          self.PTCH_RATE_P, self.PTCH_RATE_I, self.PTCH_RATE_D,
                          self.PTCH_RATE_FF, self.PTCH_RATE_IMAX,
                          rate_min=-_rate_limit(self.PTCH2SRV_RMAX_DN))

    def energy_gains(self):
        return EnergyHoldGains(
            height_tc=self.TECS_TIME_CONST, height_rate_ff=1.0, speed_tc=self.TECS_TIME_CONST,
            climb_max=self.TECS_CLMB_MAX, sink_max=self.TECS_SINK_MAX,
            speed_weight=self.TECS_SPDWEIGHT, throttle_damping=self.TECS_THR_DAMP,
            throttle_integ=self.TECS_INTEG_GAIN, pitch_damping=self.TECS_PTCH_DAMP,
            pitch_integ=self.TECS_INTEG_GAIN, thrust_trim=self.TRIM_THROTTLE,
            thrust_min=self.THR_MIN, thrust_max=self.THR_MAX,
            pitch_offset=self.PTCH_TRIM_DEG * DEG, pitch_min=self.TECS_PITCH_MIN * DEG,
            pitch_max=self.TECS_PITCH_MAX * DEG)


class ArduPilotTailsitterTransition(Controller):
    """The ArduPilot-style forward transition of the module docstring.

    Parameters
    ----------
    config : ArduPilotConfig.
    aircraft : AircraftParams the autopilot is tuned for (mass, gravity).
    control_period : float, s.
    airspeed_target : ``path`` or ``final`` (control.fixed_wing.airspeed_setpoint).
    final_speed : float, m/s; VN of the path.
    """

    def __init__(self, config, aircraft, control_period, airspeed_target="path",
                 final_speed=15.0):
        self.config = config
        self.control_period = float(control_period)
        self.transition_start = config.transition_start
        self.airspeed_target = airspeed_target
        self.final_speed = float(final_speed)
        dt = self.control_period
        self.vertical = VerticalControl(config.vertical_gains(), aircraft.mass * aircraft.gravity,
                                        aircraft.gravity, dt)
        self.vtol_pitch = PitchControl(config.vtol_pitch_gains(), dt)
        self.fw_pitch = PitchControl(config.fixed_wing_pitch_gains(), dt)
        self.energy = EnergyHold(config.energy_gains(), aircraft.mass, aircraft.gravity, dt)
        self.tilt_rate = config.Q_TAILSIT_RAT_FW * DEG             # [rad/s]
        self.reset()

    def reset(self):
        """Hover, before the transition command; every loop reset."""
        self.phase = "hover"
        self.phase_start = 0.0
        self.event = ""
        self.last_thrust = None
        self.transition_thrust = 0.0
        self.fw_limit_pitch = None      # [rad] Theta at the switch; None: limiter off
        for loop in (self.vertical, self.vtol_pitch, self.fw_pitch, self.energy):
            loop.reset()

    # -- phase logic ------------------------------------------------------------------
    def transition_pitch_setpoint(self, elapsed):
        """(Theta_sp [rad], dTheta_sp/dt [rad/s]) at ``elapsed`` [s] into the transition."""
        tilt = self.tilt_rate * elapsed
        if tilt >= AP_MAX_TILT:
            return HOVER_PITCH - AP_MAX_TILT, 0.0
        return HOVER_PITCH - tilt, -self.tilt_rate

    def transition_timeout(self):
        """[s]: (Q_TAILSIT_ANGLE + initial tilt 0) / Q_TAILSIT_RAT_FW x 1.5."""
        return AP_TIMEOUT_FACTOR * self.config.Q_TAILSIT_ANGLE / self.config.Q_TAILSIT_RAT_FW

    def transition_complete(self, pitch, elapsed):
        """'' while waiting, else why fixed-wing flight starts: the tilt passed
        Q_TAILSIT_ANGLE or the timeout ran out."""
        if HOVER_PITCH - pitch > self.config.Q_TAILSIT_ANGLE * DEG:
            return "Q_TAILSIT_ANGLE reached"
        if elapsed > self.transition_timeout():
            return "transition timeout"
        return ""

    def fixed_wing_pitch_limit(self, pitch_sp, elapsed):
        """The pitch setpoint [rad] after ArduPilot's post-transition limiter: at least
        Theta_switch - RAT_FW elapsed while that limit is above 0 and above the demand."""
        if self.fw_limit_pitch is None:
            return pitch_sp
        limit = self.fw_limit_pitch - self.tilt_rate * elapsed
        if limit <= 0.0 or pitch_sp >= limit:
            self.fw_limit_pitch = None
            return pitch_sp
        return limit

    def _enter(self, phase, t, event):
        self.phase, self.phase_start, self.event = phase, t, event

    def _update_phase(self, t, pitch):
        if self.phase == "hover" and t >= self.transition_start:
            self._enter("transition", t, "transition command")
            hover = self.vertical.hover_thrust
            self.transition_thrust = max(hover, self.last_thrust or hover)
        if self.phase == "transition":
            reason = self.transition_complete(pitch, t - self.phase_start)
            if reason:
                self._enter("fixed_wing", t, reason)
                self.fw_limit_pitch = min(pitch, AP_MAX_TILT)

    # -- one step ---------------------------------------------------------------------
    def step(self, t, measured_state, ref):
        _, z, _, z_dot, pitch, rate = measured_state
        altitude, climb, speed = -z, -z_dot, airspeed(measured_state)
        self._update_phase(t, pitch)
        elapsed = t - self.phase_start
        if self.phase == "fixed_wing":
            speed_sp, speed_rate_ff = airspeed_setpoint(self.airspeed_target, ref,
                                                        self.final_speed)
            thrust, unlimited, tecs_pitch, climb_sp, _ = self.energy.step(
                -ref.Z, -ref.Z_dot, speed_sp, speed_rate_ff, altitude, climb, speed)
            pitch_sp = self.fixed_wing_pitch_limit(tecs_pitch, elapsed)
            moment, rate_sp = self.fw_pitch.step(pitch_sp, pitch, rate)
            trim = self.config.TRIM_THROTTLE
            parts = (("trim", trim, 0.0), ("energy", unlimited - trim, 0.0),
                     ("limit", thrust - unlimited, 0.0), ("pitch", 0.0, moment))
        elif self.phase == "transition":
            pitch_sp, pitch_rate_sp = self.transition_pitch_setpoint(elapsed)
            thrust, climb_sp = self.transition_thrust, math.nan
            moment, rate_sp = self.vtol_pitch.step(pitch_sp, pitch, rate, pitch_rate_sp)
            parts = (("transition_throttle", thrust, 0.0), ("pitch", 0.0, moment))
        else:
            pitch_sp = HOVER_PITCH
            thrust, unlimited, climb_sp = self.vertical.step(-ref.Z, -ref.Z_dot, -ref.Z_ddot,
                                                             altitude, climb)
            moment, rate_sp = self.vtol_pitch.step(pitch_sp, pitch, rate)
            hover = self.vertical.hover_thrust
            parts = (("hover", hover, 0.0), ("vertical", unlimited - hover, 0.0),
                     ("limit", thrust - unlimited, 0.0), ("pitch", 0.0, moment))
        self.last_thrust = thrust
        return Command(thrust, moment, parts, self.phase,
                       BaselineDetails(pitch_sp, rate_sp, climb_sp, speed, elapsed, self.event))
