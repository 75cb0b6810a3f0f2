"""PX4-style tail-sitter front transition: a stand-in of PX4's logic, not PX4's code.

It mirrors vtol_att_control (tailsitter.cpp, vtol_type.cpp) of PX4-Autopilot:

hover (t < controller.px4.transition_start)
    Theta_sp = 90 deg; thrust from the multicopter altitude loop (MPC_*); pitch moment
    from the multicopter attitude and rate loops (MC_PITCH_P, MC_PITCHRATE_*).
transition (TRANSITION_FRONT_P1)
    Theta_sp(t) = max(90 deg - (90 deg / VT_F_TRANS_DUR) (t - t_start), FW_PSP_OFF): the
    tilt grows at 90 deg per VT_F_TRANS_DUR and stops at the fixed-wing pitch, as
    PX4's ``trans_pitch_rate = pi/2 / VT_F_TRANS_DUR`` does. Thrust stays with the
    multicopter altitude loop (PX4 passes the MC collective through, with no tilt
    compensation); the moment with the MC attitude loops. Complete when the tilt from
    vertical reaches 60 deg (PX4 ``PITCH_THRESHOLD_AUTO_TRANSITION_TO_FW`` = -60 deg in the
    hover frame: Theta <= 30 deg here) and the airspeed is >= VT_ARSP_TRANS
    (``isFrontTransitionCompletedBase``); quad-chute when the transition lasts longer than
    VT_TRANS_TIMEOUT (``isFrontTransitionTimeout``; 0 disables it).
fixed_wing (FW_MODE)
    Thrust and pitch setpoint from the shared energy hold (control/fixed_wing.py, TECS
    parameters FW_T_*), the moment from the fixed-wing attitude and rate loops
    (FW_P_TC, FW_PR_*). The thrust is blended from the last multicopter thrust to the
    TECS thrust over 1 s (``THROTTLE_BLENDING_DUR_S``).
abort (quad-chute)
    Back to hover: Theta_sp = 90 deg, altitude held where the abort happened, MC loops.

Setpoints come from the reference path: altitude -Z-bar(t) with the feedforward of its
climb rate -dZ-bar/dt (and, in the multicopter loop, of its vertical acceleration
-d2Z-bar/dt2, as a PX4 trajectory setpoint carries), airspeed per
``controller.airspeed_target``. Measured airspeed |(dX/dt, dZ/dt)| (no wind). Gains are
in SI (moments in N m; PX4's are normalized) and tuned for the 1.6 kg SWQA;
docs/baselines.md gives each value and why. Not modelled: the horizontal position loop,
the other quad-chute triggers, the hover-thrust estimator (its converged value, the
weight, is used), PX4's TECS airspeed filter and underspeed logic.
"""

from dataclasses import dataclass

from ..schema import param
from .base import Command, Controller, airspeed
from .fixed_wing import EnergyHold, EnergyHoldGains, airspeed_setpoint
from .loops import (DEG, HOVER_PITCH, BaselineDetails, PitchControl, PitchGains,
                    VerticalControl, VerticalGains)

__all__ = ["Px4Config", "Px4FrontTransition", "PX4_FW_PITCH", "PX4_THROTTLE_BLEND_DURATION"]

# PITCH_THRESHOLD_AUTO_TRANSITION_TO_FW = -1.05 rad (-60 deg) in PX4's hover frame:
PX4_FW_PITCH = HOVER_PITCH - 1.05          # [rad] Theta at which the tilt condition holds
PX4_THROTTLE_BLEND_DURATION = 1.0          # [s] THROTTLE_BLENDING_DUR_S of vtol_type.cpp


@dataclass(frozen=True)
class Px4Config:
    """``controller.px4``: PX4 parameter names; SI where PX4 normalizes (see docs/baselines.md)."""

    transition_start: float = param(0.5, "s", "time the front transition is commanded; "
                                    "hover before (ours, not an autopilot parameter)", ge=0.0)
    VT_F_TRANS_DUR: float = param(3.5, "s", "front transition: the pitch setpoint tilts 90 deg "
                                  "over this time (PX4 default 5)", gt=0.0)
    VT_ARSP_TRANS: float = param(10.0, "m/s", "airspeed needed to complete the front "
                                 "transition (PX4 default 10)", gt=0.0)
    VT_TRANS_TIMEOUT: float = param(15.0, "s", "quad-chute when the front transition lasts "
                                    "longer; 0: off (PX4 default 15)", ge=0.0)
    FW_PSP_OFF: float = param(3.0, "deg", "fixed-wing pitch at level flight; the end of the "
                              "transition tilt (PX4 default 0)")
    MPC_Z_P: float = param(1.0, "1/s", "altitude error -> climb rate (PX4 default 1)", ge=0.0)
    MPC_Z_VEL_P_ACC: float = param(4.0, "1/s", "climb-rate error -> vertical acceleration "
                                   "(PX4 default 4)", ge=0.0)
    MPC_Z_VEL_I_ACC: float = param(2.0, "1/s^2", "integral of the climb-rate error -> "
                                   "vertical acceleration (PX4 default 2)", ge=0.0)
    MPC_Z_VEL_D_ACC: float = param(0.0, "-", "vertical acceleration -> acceleration "
                                   "(PX4 default 0)", ge=0.0)
    MPC_Z_VEL_MAX_UP: float = param(8.0, "m/s", "highest climb-rate setpoint (PX4 default 3, "
                                    "at most 8; the path climbs at up to 5.7)", gt=0.0)
    MPC_Z_VEL_MAX_DN: float = param(1.5, "m/s", "highest sink-rate setpoint (PX4 default 1.5)",
                                    gt=0.0)
    MPC_THR_MIN: float = param(3.77, "N", "lowest multicopter thrust (PX4: 0.12 of full "
                               "thrust; full thrust 31.4 N here)", ge=0.0)
    MPC_THR_MAX: float = param(31.4, "N", "highest multicopter thrust (PX4: 1 = full thrust; "
                               "2 x the weight here)", gt=0.0)
    MC_PITCH_P: float = param(6.5, "1/s", "pitch error -> pitch-rate setpoint (PX4 default "
                              "6.5)", ge=0.0)
    MC_PITCHRATE_MAX: float = param(220.0, "deg/s", "largest multicopter pitch-rate setpoint "
                                    "(PX4 default 220)", gt=0.0)
    MC_PITCHRATE_P: float = param(1.2, "N m s/rad", "pitch-rate error -> moment (I_y x 25 "
                                  "rad/s)", ge=0.0)
    MC_PITCHRATE_I: float = param(1.2, "N m/rad", "integral of the pitch-rate error -> "
                                  "moment", ge=0.0)
    MC_PITCHRATE_D: float = param(0.002, "N m s^2/rad", "pitch acceleration -> moment",
                                  ge=0.0)
    MC_PR_INT_LIM: float = param(0.5, "N m", "limit of the rate integrator", gt=0.0)
    FW_P_TC: float = param(0.2, "s", "fixed-wing attitude time constant: rate setpoint = "
                           "error / FW_P_TC (PX4 default 0.4)", gt=0.0)
    FW_P_RMAX_POS: float = param(60.0, "deg/s", "largest nose-up fixed-wing pitch rate "
                                 "(PX4 default 60)", gt=0.0)
    FW_P_RMAX_NEG: float = param(60.0, "deg/s", "largest nose-down fixed-wing pitch rate "
                                 "(PX4 default 60)", gt=0.0)
    FW_PR_P: float = param(0.72, "N m s/rad", "fixed-wing pitch-rate error -> moment (I_y x "
                           "15 rad/s)", ge=0.0)
    FW_PR_I: float = param(2.0, "N m/rad", "integral of the fixed-wing rate error -> moment",
                           ge=0.0)
    FW_PR_FF: float = param(0.0, "N m s/rad", "fixed-wing rate setpoint -> moment", ge=0.0)
    FW_PR_IMAX: float = param(0.5, "N m", "limit of the fixed-wing rate integrator", gt=0.0)
    FW_P_LIM_MAX: float = param(30.0, "deg", "highest fixed-wing pitch setpoint (PX4 default "
                                "30)")
    FW_P_LIM_MIN: float = param(-30.0, "deg", "lowest fixed-wing pitch setpoint (PX4 default "
                                "-30)")
    FW_T_ALT_TC: float = param(5.0, "s", "TECS altitude time constant (PX4 default 5)", gt=0.0)
    FW_T_HRATE_FF: float = param(1.0, "-", "TECS climb-rate feedforward share (PX4 default "
                                 "0.3)", ge=0.0, le=1.0)
    FW_T_TAS_TC: float = param(5.0, "s", "TECS airspeed time constant (PX4 default 5)", gt=0.0)
    FW_T_CLMB_MAX: float = param(8.0, "m/s", "TECS highest climb-rate setpoint (PX4 default "
                                 "5)", gt=0.0)
    FW_T_SINK_MAX: float = param(5.0, "m/s", "TECS highest sink-rate setpoint (PX4 default 5)",
                                 gt=0.0)
    FW_T_SPDWEIGHT: float = param(0.0, "-", "TECS speed weight: 0 pitch holds altitude, 2 "
                                  "pitch holds airspeed (PX4 default 1)", ge=0.0, le=2.0)
    FW_T_THR_DAMPING: float = param(0.5, "-", "TECS total-energy-rate error -> thrust, as a "
                                    "share of the power balance", ge=0.0)
    FW_T_THR_INTEG: float = param(0.1, "1/s", "TECS total-energy-rate error integral -> "
                                  "thrust", ge=0.0)
    FW_T_PTCH_DAMP: float = param(1.0, "-", "TECS energy-balance-rate error -> pitch "
                                  "(PX4 default 0.1)", ge=0.0)
    FW_T_I_GAIN_PIT: float = param(0.1, "1/s", "TECS energy-balance-rate error integral -> "
                                   "pitch (PX4 default 0.1)", ge=0.0)
    FW_THR_TRIM: float = param(1.18, "N", "fixed-wing trim thrust: level flight at 15 m/s",
                               ge=0.0)
    FW_THR_MIN: float = param(0.0, "N", "lowest fixed-wing thrust (PX4 default 0)", ge=0.0)
    FW_THR_MAX: float = param(31.4, "N", "highest fixed-wing thrust (PX4: 1 = full thrust)",
                              gt=0.0)

    def vertical_gains(self):
        return VerticalGains(self.MPC_Z_P, self.MPC_Z_VEL_P_ACC, self.MPC_Z_VEL_I_ACC,
                             self.MPC_Z_VEL_D_ACC, self.MPC_Z_VEL_MAX_UP, self.MPC_Z_VEL_MAX_DN,
                             self.MPC_THR_MIN, self.MPC_THR_MAX)

    def multicopter_pitch_gains(self):
        return PitchGains(self.MC_PITCH_P, self.MC_PITCHRATE_MAX * DEG, self.MC_PITCHRATE_P,
                          self.MC_PITCHRATE_I, self.MC_PITCHRATE_D, 0.0, self.MC_PR_INT_LIM)

    def fixed_wing_pitch_gains(self):
        return PitchGains(1.0 / self.FW_P_TC, self.FW_P_RMAX_POS * DEG, self.FW_PR_P,
                          self.FW_PR_I, 0.0, self.FW_PR_FF, self.FW_PR_IMAX,
                          rate_min=-self.FW_P_RMAX_NEG * DEG)

    def energy_gains(self):
        return EnergyHoldGains(
            height_tc=self.FW_T_ALT_TC, height_rate_ff=self.FW_T_HRATE_FF,
            speed_tc=self.FW_T_TAS_TC, climb_max=self.FW_T_CLMB_MAX,
            sink_max=self.FW_T_SINK_MAX, speed_weight=self.FW_T_SPDWEIGHT,
            throttle_damping=self.FW_T_THR_DAMPING, throttle_integ=self.FW_T_THR_INTEG,
            pitch_damping=self.FW_T_PTCH_DAMP, pitch_integ=self.FW_T_I_GAIN_PIT,
            thrust_trim=self.FW_THR_TRIM, thrust_min=self.FW_THR_MIN,
            thrust_max=self.FW_THR_MAX, pitch_offset=self.FW_PSP_OFF * DEG,
            pitch_min=self.FW_P_LIM_MIN * DEG, pitch_max=self.FW_P_LIM_MAX * DEG)


class Px4FrontTransition(Controller):
    """The PX4-style front transition of the module docstring.

    Parameters
    ----------
    config : Px4Config.
    aircraft : AircraftParams the autopilot is tuned for (mass, gravity).
    control_period : float, s.
    airspeed_target : ``path`` or ``final`` (see ``airspeed_setpoint``).
    final_speed : float, m/s; VN of the path.
    """

    def __init__(self, config, aircraft, control_period, airspeed_target="path",
                 final_speed=15.0):
        self.config = config
        self.control_period = float(control_period)
        self.transition_start = config.transition_start
        self.airspeed_target = airspeed_target
        self.final_speed = float(final_speed)
        weight = aircraft.mass * aircraft.gravity
        dt = self.control_period
        self.vertical = VerticalControl(config.vertical_gains(), weight, aircraft.gravity, dt)
        self.mc_pitch = PitchControl(config.multicopter_pitch_gains(), dt)
        self.fw_pitch = PitchControl(config.fixed_wing_pitch_gains(), dt)
        self.energy = EnergyHold(config.energy_gains(), aircraft.mass, aircraft.gravity, dt)
        self.tilt_rate = HOVER_PITCH / config.VT_F_TRANS_DUR      # [rad/s]
        self.reset()

    def reset(self):
        """Hover, before the transition command; every loop reset."""
        self.phase = "hover"
        self.phase_start = 0.0
        self.event = ""
        self.hold_altitude = 0.0
        self.last_thrust = None
        self.blend_from = 0.0
        for loop in (self.vertical, self.mc_pitch, self.fw_pitch, self.energy):
            loop.reset()

    # -- phase logic ------------------------------------------------------------------
    def transition_pitch_setpoint(self, elapsed):
        """Theta_sp [rad] at ``elapsed`` [s] into the transition."""
        return max(HOVER_PITCH - self.tilt_rate * elapsed, self.config.FW_PSP_OFF * DEG)

    def transition_complete(self, pitch, speed):
        """PX4's completion test: tilt past 60 deg (Theta <= 30 deg) and airspeed
        >= VT_ARSP_TRANS."""
        return pitch <= PX4_FW_PITCH and speed >= self.config.VT_ARSP_TRANS

    def transition_timed_out(self, elapsed):
        """The quad-chute test: the transition has lasted longer than VT_TRANS_TIMEOUT
        (``elapsed`` [s]; a timeout of 0 never fires)."""
        timeout = self.config.VT_TRANS_TIMEOUT
        return timeout > 0.0 and elapsed > timeout

    def _enter(self, phase, t, event):
        self.phase, self.phase_start, self.event = phase, t, event

    def _update_phase(self, t, pitch, speed, altitude):
        if self.phase == "hover" and t >= self.transition_start:
            self._enter("transition", t, "transition command")
        if self.phase == "transition":
            if self.transition_complete(pitch, speed):
                self._enter("fixed_wing", t, "pitch and airspeed reached")
                self.blend_from = self.last_thrust if self.last_thrust is not None else 0.0
            elif self.transition_timed_out(t - self.phase_start):
                self._enter("abort", t, "VT_TRANS_TIMEOUT")
                self.hold_altitude = altitude

    # -- one step ---------------------------------------------------------------------
    def step(self, t, measured_state, ref):
        _, z, _, z_dot, pitch, rate = measured_state
        altitude, climb, speed = -z, -z_dot, airspeed(measured_state)
        self._update_phase(t, pitch, speed, altitude)
        elapsed = t - self.phase_start
        if self.phase == "fixed_wing":
            speed_sp, speed_rate_ff = airspeed_setpoint(self.airspeed_target, ref,
                                                        self.final_speed)
            tecs, unlimited, pitch_sp, climb_sp, _ = self.energy.step(
                -ref.Z, -ref.Z_dot, speed_sp, speed_rate_ff, altitude, climb, speed)
            if elapsed < PX4_THROTTLE_BLEND_DURATION:
                share = elapsed / PX4_THROTTLE_BLEND_DURATION
                thrust = share * tecs + (1.0 - share) * self.blend_from
            else:
                thrust = tecs
            moment, rate_sp = self.fw_pitch.step(pitch_sp, pitch, rate)
            trim = self.config.FW_THR_TRIM
            parts = (("trim", trim, 0.0), ("energy", unlimited - trim, 0.0),
                     ("limit", tecs - unlimited, 0.0), ("blend", thrust - tecs, 0.0),
                     ("pitch", 0.0, moment))
        else:
            if self.phase == "abort":
                altitude_sp, climb_ff, accel_ff = self.hold_altitude, 0.0, 0.0
                pitch_sp = HOVER_PITCH
            else:
                altitude_sp, climb_ff, accel_ff = -ref.Z, -ref.Z_dot, -ref.Z_ddot
                pitch_sp = (HOVER_PITCH if self.phase == "hover"
                            else self.transition_pitch_setpoint(elapsed))
            thrust, unlimited, climb_sp = self.vertical.step(altitude_sp, climb_ff, accel_ff,
                                                             altitude, climb)
            moment, rate_sp = self.mc_pitch.step(pitch_sp, pitch, rate)
            hover = self.vertical.hover_thrust
            parts = (("hover", hover, 0.0), ("vertical", unlimited - hover, 0.0),
                     ("limit", thrust - unlimited, 0.0), ("pitch", 0.0, moment))
        self.last_thrust = thrust
        return Command(thrust, moment, parts, self.phase,
                       BaselineDetails(pitch_sp, rate_sp, climb_sp, speed, elapsed, self.event))
