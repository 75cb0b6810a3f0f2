"""PX4's tail-sitter front transition, as PX4 v1.15 flies it: a stand-in of PX4's logic
on the SWQA's longitudinal plane, not PX4's code.

Sources (docs/baselines.md has the table): PX4-Autopilot v1.14.0 (read at the import
commit 24441a6 of huatingzhihoudahao/KBT_VTOL_PX4_v1.14), whose logic v1.15 keeps where
it is mirrored here, and for what v1.15 changed, PX4 PR #23033 (the tail-sitter thrust
blend) and the v1.15 parameter files (FW_T_THR_DAMPING, FW_T_THR_INTEG).

hover (before ``transition_start``)
    Multicopter: the vertical loop (MPC_*) holds the altitude where the flight began,
    attitude P (MC_PITCH_P) around the rate loop.
transition (TRANSITION_FRONT_P1)
    Attitude: tailsitter.cpp:215-223 rotates the setpoint from the hover setpoint at
    pi/2 / VT_F_TRANS_DUR while its tilt is below pi/2 - FW_PSP_OFF. Vertical:
    FlightTaskTransition.cpp:73-122 sets no position setpoint and no vertical
    acceleration, and a climb-rate setpoint that starts at the climb rate of the previous
    setpoint (the measured one when it had none) and decays to 0 through an AlphaFilter
    of tau = 2 s (FlightTaskTransition.hpp:64), every step u <- (1 - a) u, a = dt /
    (tau + dt): after 2 s it is e^-1 of its start to 0.13 % at 200 Hz (PX4 steps it at
    its local-position rate with dt clamped to 0.01-0.1 s; here dt is the control
    period, so the time constant stays 2 s). The horizontal
    acceleration it asks, tan(FW_PSP_OFF) g, tilts the collective's planned axis by
    FW_PSP_OFF (PositionControl.cpp:207-212). The thrust is the multicopter collective
    (tailsitter.cpp:236), with no compensation of the real tilt.
    Complete (Tailsitter::isFrontTransitionCompletedBase, tailsitter.cpp:324-349) when
    the pitch in the hover frame is at most PITCH_THRESHOLD_AUTO_TRANSITION_TO_FW =
    -1.05 rad (tailsitter.h:52; Theta <= 29.84 deg here) and the airspeed is at least
    VT_ARSP_TRANS. Quad-chute (vtol_type.cpp:295-349) when the transition lasts longer
    than VT_TRANS_TIMEOUT, or the altitude falls VT_QC_T_ALT_LOSS below the transition's
    start, in the transition or in the 5 s after it.
fixed_wing (FW_MODE)
    TECS (control/fixed_wing.py ``Px4Tecs``), started from the present state at the
    switch (FixedwingPositionControl.cpp:2576-2579), flies to the path's final altitude
    (a waypoint at the take-off's end) through its reference model at FW_T_CLMB_R_SP, at
    FW_AIRSPD_TRIM, the airspeed setpoint ramped up at 2 m/s^2 from the airspeed at the
    switch (FixedwingPositionControl.cpp:2535-2562). Pitch setpoint = TECS + FW_PSP_OFF
    (FixedwingPositionControl.cpp:2094-2102), rate = error / FW_P_TC, the fixed-wing rate
    loop. Thrust: TECS, blended from the last multicopter thrust over 1 s
    (THROTTLE_BLENDING_DUR_S, vtol_type.cpp:51, 136-145; for tail-sitters from PR #23033, v1.15).
abort (quad-chute)
    Back to hover: Theta_sp = 90 deg, the altitude where it happened held, MC loops.

On a back-transition path (``takes_off`` False) the law starts in
fixed_wing, the aircraft trimmed in level flight, and from the command on flies
back_transition (TRANSITION_BACK), then hover:

back_transition (TRANSITION_BACK; read at commit 24441a6)
    Attitude: the setpoint starts at the last fixed-wing pitch setpoint, or at 0 pitch
    when there is none from the last 1 s (tailsitter.cpp:171-193; a flight that starts
    with the command has none), and rotates nose up at pi/2 / VT_B_TRANS_DUR while the
    tilt from the vertical of the previous setpoint exceeds 0.01 rad
    (tailsitter.cpp:225-233); VT_B_TRANS_DUR's default is 10 s
    (vtol_att_control_params.c:92), so 9 deg/s. Thrust and moment: the multicopter's
    (tailsitter.cpp:236 and ``fill_actuator_outputs``, tailsitter.cpp:290-312: in every
    mode but FW_MODE the motors take the MC thrust and torque; no blend), the vertical loop fed by the same
    FlightTaskTransition as the front transition: no position setpoint, the climb rate
    of the measured state (the fixed-wing flight left no MC setpoint) decaying to 0 with
    tau = 2 s (FlightTaskTransition.cpp:73-122). Complete (tailsitter.cpp:88-101) when
    the pitch in the hover frame is at least PITCH_THRESHOLD_AUTO_TRANSITION_TO_MC =
    -0.26 rad (tailsitter.h:55; Theta >= 75.1 deg) or the back-transition has lasted
    longer than VT_B_TRANS_DUR.
hover (MC_MODE, after the back-transition)
    The multicopter holds the altitude where the back-transition ended, climb-rate
    feed-forward 0, Theta_sp = 90 deg (the position-hold setpoint).
Not read by the tail-sitter, so not here: VT_B_DEC_MSS (2 m/s^2,
vtol_att_control_params.c:123; vtol_type.cpp:163-174, the back-transition pitch of the
other VTOL types) and VT_B_TRANS_RAMP (3 s, standard_params.c:92; standard.cpp:247-248).
Not modelled on the back-transition: the quad-chute, the horizontal loops.

``controller.px4.setpoints: path`` (preset ``path``) replaces the setpoints by the
reference path's: altitude -Z-bar(t) with its climb rate and vertical acceleration fed
forward in the multicopter phases, the path's altitude and climb rate as TECS's reference
(in place of the reference model) and the airspeed of ``controller.airspeed_target`` with
its rate fed forward. Thrust in N (normalized throttle x ``controller.thrust_full``),
moments in N m; the rate loops are sized from I_y (docs/baselines.md). Not modelled: the
horizontal loops, the other quad-chute triggers (off by default), the air-density
corrections (1 at sea level), waiting for TECS's first output, gain scaling.
"""

import math
from dataclasses import dataclass

from ..schema import param
from .base import Command, PhasedLaw, airspeed
from .fixed_wing import AIRSPEED_TARGETS, Px4Tecs, Px4TecsParams, airspeed_setpoint
from .loops import (DEG, HOVER_PITCH, AlphaFilter, BaselineDetails, PitchControl, PitchGains,
                    RateGains, VerticalControl, VerticalGains, clamp, ordered_keys)

__all__ = ["Px4Config", "Px4FrontTransition", "PX4_FW_PITCH", "PX4_THROTTLE_BLEND_DURATION",
           "PX4_B_TRANS_DUR", "PX4_MC_PITCH",
           "PX4_TRANSITION_CLIMB_TC", "PRESETS", "SETPOINTS"]

PRESETS = ("stock", "path")
SETPOINTS = ("autopilot", "path")

# PITCH_THRESHOLD_AUTO_TRANSITION_TO_FW = -1.05 rad (-60 deg) in the hover frame (tailsitter.h:52)
PX4_FW_PITCH = HOVER_PITCH - 1.05          # [rad] Theta at which the pitch condition holds
PX4_THROTTLE_BLEND_DURATION = 1.0          # [s] THROTTLE_BLENDING_DUR_S (vtol_type.cpp:51)
PX4_TRANSITION_CLIMB_TC = 2.0              # [s] _vel_z_filter_time_const (FlightTaskTransition.hpp:64)
PX4_QC_ALT_LOSS_WINDOW = 5.0               # [s] after the switch (vtol_type.cpp:301)
PX4_AIRSPEED_RAMP = 2.0                    # [m/s^2] after the switch (FixedwingPositionControl.cpp:2553)
PX4_B_TRANS_DUR = 10.0                     # [s] VT_B_TRANS_DUR default (vtol_att_control_params.c:92)
# PITCH_THRESHOLD_AUTO_TRANSITION_TO_MC = -0.26 rad (-15 deg) in the hover frame (tailsitter.h:55)
PX4_MC_PITCH = HOVER_PITCH - 0.26          # [rad] Theta at which the back-transition completes
PX4_B_TRANS_TILT_STOP = 0.01               # [rad] the setpoint rotates while its tilt exceeds this (tailsitter.cpp:230)


def _p(default, unit, doc, path=None, **limits):
    """A key of the section: PX4's default, and the ``path`` preset's value if it departs."""
    return param(default, unit, doc, presets=None if path is None else {"path": path}, **limits)


@dataclass(frozen=True)
class Px4Config:
    """``controller.px4``: PX4 parameter names and defaults (v1.15); N and N m where PX4
    normalizes (docs/baselines.md). The ``preset`` gives every key a scenario leaves out.

    The defaults are PX4's (v1.14.0 files, the line of each in docs/baselines.md):
    vtol_att_control_params.c (VT_*), mc_pos_control_params.c (MPC_*),
    mc_att_control_params.c (MC_PITCH_P, MC_PITCHRATE_MAX), fw_att_control_params.c
    (FW_P_TC, FW_P_RMAX_*, FW_PSP_OFF), fw_rate_control_params.c (FW_AIRSPD_*),
    fw_path_navigation_params.c (FW_T_*, FW_THR_*, FW_P_LIM_*); FW_T_THR_DAMPING and
    FW_T_THR_INTEG are v1.15's. Thrust keys: PX4's normalized default x
    ``controller.thrust_full``, FW_THR_TRIM the SWQA's level-flight thrust; the rate
    loops (MC_PITCHRATE_*, MC_PR_INT_LIM, FW_PR_*) are sized from I_y.
    """

    preset: str = param("stock", "", "parameter set: stock (PX4 v1.15's defaults and its own "
                        "setpoints) or path (tuned to follow the reference path; "
                        "docs/baselines.md lists each departure)", choices=PRESETS)
    setpoints: str = _p("autopilot", "", "setpoints: autopilot (PX4's: decaying climb rate in "
                        "the transition, then TECS to the path's final altitude) or path (the "
                        "reference path's; ours)", "path", choices=SETPOINTS)
    transition_start: float = _p(0.0, "s", "time the front transition is commanded; hover "
                                 "before (ours, not an autopilot parameter)", 0.5, ge=0.0)
    VT_F_TRANS_DUR: float = _p(5.0, "s", "front transition: the pitch setpoint tilts 90 deg "
                               "over this time (PX4 default 5)", 3.5, gt=0.0)
    VT_ARSP_TRANS: float = _p(10.0, "m/s", "airspeed needed to complete the front transition "
                              "(PX4 default 10)", gt=0.0)
    VT_TRANS_TIMEOUT: float = _p(15.0, "s", "quad-chute when the front transition lasts "
                                 "longer; 0: off (PX4 default 15)", ge=0.0)
    VT_QC_T_ALT_LOSS: float = _p(20.0, "m", "quad-chute when the altitude falls this far below "
                                 "the transition's start, in it or 5 s after; 0: off (PX4 "
                                 "default 20)", ge=0.0)
    FW_PSP_OFF: float = _p(0.0, "deg", "fixed-wing pitch at level flight; the end of the "
                           "transition tilt (PX4 default 0)", 3.0)
    MPC_Z_P: float = _p(1.0, "1/s", "altitude error -> climb rate (PX4 default 1)", ge=0.0)
    MPC_Z_VEL_P_ACC: float = _p(4.0, "1/s", "climb-rate error -> vertical acceleration (PX4 "
                                "default 4)", ge=0.0)
    MPC_Z_VEL_I_ACC: float = _p(2.0, "1/s^2", "integral of the climb-rate error -> vertical "
                                "acceleration (PX4 default 2)", ge=0.0)
    MPC_Z_VEL_D_ACC: float = _p(0.0, "-", "vertical acceleration -> acceleration (PX4 "
                                "default 0)", ge=0.0)
    MPC_Z_VEL_MAX_UP: float = _p(3.0, "m/s", "highest climb-rate setpoint (PX4 default 3, at "
                                 "most 8)", 8.0, gt=0.0)
    MPC_Z_VEL_MAX_DN: float = _p(1.5, "m/s", "highest sink-rate setpoint (PX4 default 1.5)",
                                 gt=0.0)
    MPC_THR_MIN: float = _p(3.77, "N", "lowest multicopter thrust (PX4: 0.12 of full thrust)",
                            ge=0.0)
    MPC_THR_MAX: float = _p(31.4, "N", "highest multicopter thrust (PX4: 1 = full thrust)",
                            gt=0.0)
    MC_PITCH_P: float = _p(6.5, "1/s", "pitch error -> pitch-rate setpoint (PX4 default 6.5)",
                           ge=0.0)
    MC_PITCHRATE_MAX: float = _p(220.0, "deg/s", "largest multicopter pitch-rate setpoint "
                                 "(PX4 default 220)", gt=0.0)
    MC_PITCHRATE_P: float = _p(1.2, "N m s/rad", "pitch-rate error -> moment (I_y x 25 rad/s)",
                               ge=0.0)
    MC_PITCHRATE_I: float = _p(1.2, "N m/rad", "integral of the pitch-rate error -> moment",
                               ge=0.0)
    MC_PITCHRATE_D: float = _p(0.002, "N m s^2/rad", "pitch acceleration -> moment", ge=0.0)
    MC_PR_INT_LIM: float = _p(0.5, "N m", "limit of the rate integrator", gt=0.0)
    FW_P_TC: float = _p(0.4, "s", "fixed-wing attitude time constant: rate setpoint = error / "
                        "FW_P_TC (PX4 default 0.4)", gt=0.0)
    FW_P_RMAX_POS: float = _p(60.0, "deg/s", "largest nose-up fixed-wing pitch rate (PX4 "
                              "default 60)", gt=0.0)
    FW_P_RMAX_NEG: float = _p(60.0, "deg/s", "largest nose-down fixed-wing pitch rate (PX4 "
                              "default 60)", gt=0.0)
    FW_PR_P: float = _p(0.72, "N m s/rad", "fixed-wing pitch-rate error -> moment (I_y x 15 "
                        "rad/s)", ge=0.0)
    FW_PR_I: float = _p(2.0, "N m/rad", "integral of the fixed-wing rate error -> moment",
                        ge=0.0)
    FW_PR_FF: float = _p(0.0, "N m s/rad", "fixed-wing rate setpoint -> moment", ge=0.0)
    FW_PR_IMAX: float = _p(0.5, "N m", "limit of the fixed-wing rate integrator", gt=0.0)
    FW_P_LIM_MAX: float = _p(30.0, "deg", "highest fixed-wing pitch setpoint (PX4 default 30)")
    FW_P_LIM_MIN: float = _p(-30.0, "deg", "lowest fixed-wing pitch setpoint (PX4 default -30)")
    FW_AIRSPD_TRIM: float = _p(15.0, "m/s", "cruise airspeed, TECS's airspeed setpoint (PX4 "
                               "default 15; the SWQA's cruise, the path's VN)", gt=0.0)
    FW_AIRSPD_MIN: float = _p(10.0, "m/s", "lowest airspeed setpoint, TECS underspeed (PX4 "
                              "default 10)", gt=0.0)
    FW_AIRSPD_MAX: float = _p(20.0, "m/s", "highest airspeed setpoint (PX4 default 20)", gt=0.0)
    FW_T_ALT_TC: float = _p(5.0, "s", "TECS altitude time constant (PX4 default 5)", gt=0.0)
    FW_T_HRATE_FF: float = _p(0.3, "-", "TECS reference climb-rate feed-forward (PX4 default "
                              "0.3)", 1.0, ge=0.0, le=1.0)
    FW_T_TAS_TC: float = _p(5.0, "s", "TECS airspeed time constant (PX4 default 5)", gt=0.0)
    FW_T_CLMB_MAX: float = _p(5.0, "m/s", "TECS climb rate at full throttle, the limit of its "
                              "climb-rate setpoint (PX4 default 5)", 15.0, gt=0.0)
    FW_T_SINK_MAX: float = _p(5.0, "m/s", "TECS highest sink-rate setpoint (PX4 default 5)",
                              gt=0.0)
    FW_T_SINK_MIN: float = _p(2.0, "m/s", "TECS sink rate at the lowest throttle (PX4 default "
                              "2)", gt=0.0)
    FW_T_CLMB_R_SP: float = _p(3.0, "m/s", "TECS reference model's climb rate to an altitude "
                               "setpoint (PX4 default 3)", gt=0.0)
    FW_T_SINK_R_SP: float = _p(2.0, "m/s", "TECS reference model's sink rate (PX4 default 2)",
                               gt=0.0)
    FW_T_VERT_ACC: float = _p(7.0, "m/s^2", "TECS vertical acceleration limit (PX4 default 7)",
                              gt=0.0)
    FW_T_SPDWEIGHT: float = _p(1.0, "-", "TECS speed weight: 0 pitch holds altitude, 2 pitch "
                               "holds airspeed (PX4 default 1)", 0.0, ge=0.0, le=2.0)
    FW_T_THR_DAMPING: float = _p(0.05, "-", "TECS throttle damping (PX4 default 0.05)",
                                 ge=0.0)
    FW_T_THR_INTEG: float = _p(0.02, "1/s", "TECS throttle integrator gain (PX4 default 0.02)",
                               ge=0.0)
    FW_T_PTCH_DAMP: float = _p(0.1, "-", "TECS pitch damping (PX4 default 0.1)", 1.0, ge=0.0)
    FW_T_I_GAIN_PIT: float = _p(0.1, "1/s", "TECS pitch integrator gain (PX4 default 0.1)",
                                ge=0.0)
    FW_T_STE_R_TC: float = _p(0.4, "s", "TECS total-energy-rate filter (PX4 default 0.4)",
                              ge=0.0)
    FW_T_SEB_R_FF: float = _p(1.0, "-", "TECS energy-balance-rate feed-forward (PX4 default 1)",
                              ge=0.0)
    FW_T_SPD_STD: float = _p(0.2, "m/s", "TECS airspeed filter: measurement deviation (PX4 "
                             "default 0.2)", gt=0.0)
    FW_T_SPD_DEV_STD: float = _p(0.2, "m/s^2", "TECS airspeed filter: rate deviation (PX4 "
                                 "default 0.2)", gt=0.0)
    FW_T_SPD_PRC_STD: float = _p(0.2, "m/s^2", "TECS airspeed filter: process noise (PX4 "
                                 "default 0.2)", gt=0.0)
    FW_THR_TRIM: float = _p(1.18, "N", "fixed-wing trim thrust: level flight at FW_AIRSPD_TRIM "
                            "(PX4: 0.6 of full thrust for its airframes)", ge=0.0)
    FW_THR_MIN: float = _p(0.0, "N", "lowest fixed-wing thrust (PX4 default 0)", ge=0.0)
    FW_THR_MAX: float = _p(31.4, "N", "highest fixed-wing thrust (PX4: 1 = full thrust)", 16.9,
                           gt=0.0)
    FW_THR_SLEW_MAX: float = _p(0.0, "1/s", "TECS throttle slew rate, full range per second; "
                                "0: none (PX4 default 0)", ge=0.0)

    def __post_init__(self):
        ordered_keys(self, "px4", ("MPC_THR_MIN", "MPC_THR_MAX"), ("FW_THR_MIN", "FW_THR_MAX"),
                     ("FW_P_LIM_MIN", "FW_P_LIM_MAX"), ("FW_AIRSPD_MIN", "FW_AIRSPD_MAX"))
        ordered_keys(self, "px4", ("FW_AIRSPD_MIN", "FW_AIRSPD_TRIM"),
                     ("FW_AIRSPD_TRIM", "FW_AIRSPD_MAX"), strict=False)

    def vertical_gains(self):
        return VerticalGains(self.MPC_Z_P, self.MPC_Z_VEL_P_ACC, self.MPC_Z_VEL_I_ACC,
                             self.MPC_Z_VEL_D_ACC, self.MPC_Z_VEL_MAX_UP, self.MPC_Z_VEL_MAX_DN,
                             self.MPC_THR_MIN, self.MPC_THR_MAX)

    def multicopter_pitch_gains(self):
        return PitchGains(self.MC_PITCH_P, self.MC_PITCHRATE_MAX * DEG,
                          RateGains(self.MC_PITCHRATE_P, self.MC_PITCHRATE_I, self.MC_PITCHRATE_D,
                                    0.0, self.MC_PR_INT_LIM))

    def fixed_wing_pitch_gains(self):
        return PitchGains(1.0 / self.FW_P_TC, self.FW_P_RMAX_POS * DEG,
                          RateGains(self.FW_PR_P, self.FW_PR_I, 0.0, self.FW_PR_FF,
                                    self.FW_PR_IMAX), rate_min=-self.FW_P_RMAX_NEG * DEG)

    def tecs_params(self, thrust_full):
        """Px4TecsParams, the thrust keys [N] normalized by ``thrust_full`` [N]."""
        offset = self.FW_PSP_OFF * DEG
        return Px4TecsParams(
            climb_max=self.FW_T_CLMB_MAX, sink_min=self.FW_T_SINK_MIN,
            sink_max=self.FW_T_SINK_MAX, climb_target=self.FW_T_CLMB_R_SP,
            sink_target=self.FW_T_SINK_R_SP, vert_accel=self.FW_T_VERT_ACC,
            altitude_tc=self.FW_T_ALT_TC, height_rate_ff=self.FW_T_HRATE_FF,
            speed_tc=self.FW_T_TAS_TC, speed_weight=self.FW_T_SPDWEIGHT,
            throttle_damping=self.FW_T_THR_DAMPING, throttle_integ=self.FW_T_THR_INTEG,
            pitch_damping=self.FW_T_PTCH_DAMP, pitch_integ=self.FW_T_I_GAIN_PIT,
            ste_rate_tc=self.FW_T_STE_R_TC, seb_rate_ff=self.FW_T_SEB_R_FF,
            speed_std=self.FW_T_SPD_STD, speed_rate_std=self.FW_T_SPD_DEV_STD,
            speed_process_std=self.FW_T_SPD_PRC_STD, airspeed_trim=self.FW_AIRSPD_TRIM,
            airspeed_min=self.FW_AIRSPD_MIN, airspeed_max=self.FW_AIRSPD_MAX,
            throttle_trim=self.FW_THR_TRIM / thrust_full,
            throttle_min=self.FW_THR_MIN / thrust_full,
            throttle_max=self.FW_THR_MAX / thrust_full, throttle_slew=self.FW_THR_SLEW_MAX,
            pitch_min=self.FW_P_LIM_MIN * DEG - offset, pitch_max=self.FW_P_LIM_MAX * DEG - offset)


class Px4FrontTransition(PhasedLaw):
    """PX4's front transition of the module docstring.

    Parameters
    ----------
    config : Px4Config.
    aircraft : AircraftParams the autopilot is tuned for (its weight: the converged hover
        thrust of PX4's estimator, MPC_USE_HTE).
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
    back_transition_duration : float, s; VT_B_TRANS_DUR (PX4 default 10).
    """

    def __init__(self, config, aircraft, control_period, thrust_full=31.4, final_altitude=0.0,
                 airspeed_target="path", final_speed=15.0, back_transition_start=None,
                 takes_off=None, back_transition_duration=PX4_B_TRANS_DUR):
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
        self.vertical = VerticalControl(config.vertical_gains(), aircraft.mass * aircraft.gravity,
                                        aircraft.gravity, dt)
        self.mc_pitch = PitchControl(config.multicopter_pitch_gains(), dt)
        self.fw_pitch = PitchControl(config.fixed_wing_pitch_gains(), dt)
        self.tecs = Px4Tecs(config.tecs_params(self.thrust_full), dt)
        self.climb_filter = AlphaFilter(PX4_TRANSITION_CLIMB_TC)
        self.tilt_rate = HOVER_PITCH / max(config.VT_F_TRANS_DUR, 0.1)    # [rad/s]
        self.back_transition_duration = float(back_transition_duration)
        # [rad/s] pi/2 / max(VT_B_TRANS_DUR, 0.1 s) (tailsitter.cpp:228)
        self.back_tilt_rate = HOVER_PITCH / max(self.back_transition_duration, 0.1)
        self.set_commands(back_transition_start, takes_off)
        self.reset()

    def reset_loops(self):
        for loop in (self.vertical, self.mc_pitch, self.fw_pitch):
            loop.reset()
        self.tecs.initialized = False
        self.last_thrust = None
        self.last_climb_ff = None      # [m/s] the previous multicopter climb-rate feed-forward
        self.hold_altitude = None      # [m] altitude the multicopter holds (hover, abort)
        self.transition_tilt = 0.0     # [rad] tilt of the transition's attitude setpoint
        self.transition_altitude = 0.0 # [m] altitude at the transition's start
        self.blend_from = 0.0          # [N] multicopter thrust at the switch
        self.airspeed_ramp = None      # [m/s] post-transition airspeed setpoint; None: done
        self.fw_pitch_sp = None        # [rad] the last fixed-wing pitch setpoint
        self.back_start_pitch = 0.0    # [rad] back-transition setpoint at its start
        self.back_pitch_sp = 0.0       # [rad] back-transition setpoint of the previous step

    # -- phase logic ------------------------------------------------------------------
    def transition_pitch_setpoint(self, elapsed):
        """Theta_sp [rad] ``elapsed`` [s] into the transition, for a tilt setpoint that was
        ``self.transition_tilt`` at the previous step (tailsitter.cpp:215-223)."""
        if self.transition_tilt < HOVER_PITCH - self.config.FW_PSP_OFF * DEG:
            self.transition_tilt = self.tilt_rate * elapsed
        return HOVER_PITCH - self.transition_tilt

    def back_transition_pitch_setpoint(self, elapsed):
        """Theta_sp [rad] ``elapsed`` [s] into the back-transition: the start setpoint
        rotated nose up at pi/2 / VT_B_TRANS_DUR while the previous setpoint's tilt from
        the vertical exceeds 0.01 rad (tailsitter.cpp:225-233)."""
        if abs(HOVER_PITCH - self.back_pitch_sp) > PX4_B_TRANS_TILT_STOP:
            self.back_pitch_sp = self.back_start_pitch + self.back_tilt_rate * elapsed
        return self.back_pitch_sp

    def back_transition_complete(self, pitch, elapsed):
        """'' while flying it, else why MC_MODE starts (tailsitter.cpp:88-101): pitch >=
        -0.26 rad in the hover frame, or longer than VT_B_TRANS_DUR."""
        if pitch - HOVER_PITCH >= -0.26:
            return "pitch reached PITCH_THRESHOLD_AUTO_TRANSITION_TO_MC"
        if elapsed > self.back_transition_duration:
            return "VT_B_TRANS_DUR elapsed"
        return ""

    def transition_complete(self, pitch, speed):
        """PX4's completion test: pitch <= -1.05 rad in the hover frame and airspeed >=
        VT_ARSP_TRANS."""
        return pitch - HOVER_PITCH <= -1.05 and speed >= self.config.VT_ARSP_TRANS

    def transition_timed_out(self, elapsed):
        """Quad-chute: the transition has lasted longer than VT_TRANS_TIMEOUT (0: never)."""
        timeout = self.config.VT_TRANS_TIMEOUT
        return timeout > 0.0 and elapsed > timeout

    def altitude_lost(self, altitude):
        """Quad-chute: VT_QC_T_ALT_LOSS below the transition's start (0: never)."""
        limit = self.config.VT_QC_T_ALT_LOSS
        return limit > 0.0 and self.transition_altitude - altitude > limit

    def update_phase(self, t, measured_state, ref):
        altitude, climb, pitch = -measured_state[1], -measured_state[3], measured_state[4]
        speed = airspeed(measured_state)
        if self.hold_altitude is None:
            self.hold_altitude = altitude
            if not self.takes_off:
                self.transition_altitude = altitude
        if self.transition_commanded(t):
            self.enter("transition", t, "transition command")
            self.climb_filter.reset(climb if self.last_climb_ff is None else self.last_climb_ff)
            self.transition_altitude, self.transition_tilt = altitude, 0.0
        if self.phase == "transition":
            if self.transition_complete(pitch, speed):
                self.enter("fixed_wing", t, "pitch and airspeed reached")
                self.blend_from = 0.0 if self.last_thrust is None else self.last_thrust
                self.airspeed_ramp = clamp(speed, self.config.FW_AIRSPD_MIN,
                                           self.config.FW_AIRSPD_MAX)
                self.tecs.initialized = False
            elif self.transition_timed_out(t - self.phase_start):
                self._quad_chute(t, altitude, "VT_TRANS_TIMEOUT")
            elif self.altitude_lost(altitude):
                self._quad_chute(t, altitude, "VT_QC_T_ALT_LOSS")
        elif self.phase == "fixed_wing":
            if t - self.phase_start < PX4_QC_ALT_LOSS_WINDOW and self.altitude_lost(altitude):
                self._quad_chute(t, altitude, "VT_QC_T_ALT_LOSS")
            elif self.back_transition_commanded(t):
                self.enter("back_transition", t, "back-transition command")
                # tailsitter.cpp:171-193: from the fixed-wing setpoint, else 0 pitch
                start = 0.0 if self.fw_pitch_sp is None else self.fw_pitch_sp
                self.back_start_pitch = self.back_pitch_sp = start
                self.climb_filter.reset(climb if self.last_climb_ff is None
                                        else self.last_climb_ff)
        if self.phase == "back_transition":
            reason = self.back_transition_complete(pitch, t - self.phase_start)
            if reason:
                self.enter("hover", t, reason)
                self.hold_altitude = altitude

    def _quad_chute(self, t, altitude, reason):
        self.enter("abort", t, reason)
        self.hold_altitude = altitude

    # -- the phases -------------------------------------------------------------------
    def _multicopter(self, measured_state, elapsed, pitch_sp, setpoints, planned_cos_tilt=1.0):
        _, z, _, z_dot, pitch, rate = measured_state
        altitude_sp, climb_ff, accel_ff = setpoints
        thrust, unlimited, climb_sp = self.vertical.step(altitude_sp, climb_ff, accel_ff, -z,
                                                         -z_dot, planned_cos_tilt)
        moment, rate_sp = self.mc_pitch.step(pitch_sp, pitch, rate)
        self.last_climb_ff = climb_ff
        hover = self.vertical.hover_thrust
        parts = (("hover", hover, 0.0), ("vertical", unlimited - hover, 0.0),
                 ("limit", thrust - unlimited, 0.0), ("pitch", 0.0, moment))
        return self._command(thrust, moment, parts, pitch_sp, rate_sp, climb_sp,
                             measured_state, elapsed)

    def _command(self, thrust, moment, parts, pitch_sp, rate_sp, climb_sp, measured_state,
                 elapsed):
        self.last_thrust = thrust
        return Command(thrust, moment, parts, self.phase,
                       BaselineDetails(pitch_sp, rate_sp, climb_sp, airspeed(measured_state),
                                       elapsed, self.event))

    @staticmethod
    def _path(ref):
        return -ref.Z, -ref.Z_dot, -ref.Z_ddot

    def fly_hover(self, t, measured_state, ref, elapsed):
        setpoints = self._path(ref) if self.path_setpoints else (self.hold_altitude, None, None)
        return self._multicopter(measured_state, elapsed, HOVER_PITCH, setpoints)

    def fly_transition(self, t, measured_state, ref, elapsed):
        return self._tilting(measured_state, ref, elapsed,
                             self.transition_pitch_setpoint(elapsed))

    def fly_back_transition(self, t, measured_state, ref, elapsed):
        return self._tilting(measured_state, ref, elapsed,
                             self.back_transition_pitch_setpoint(elapsed))

    def _tilting(self, measured_state, ref, elapsed, pitch_sp):
        """The multicopter at the transition's pitch setpoint, either way: the path's
        vertical setpoints, or the climb-rate setpoint decaying to 0."""
        if self.path_setpoints:
            setpoints = self._path(ref)
        else:
            setpoints = (None, self.climb_filter.update(0.0, self.control_period), None)
        return self._multicopter(measured_state, elapsed, pitch_sp, setpoints,
                                 math.cos(self.config.FW_PSP_OFF * DEG))

    def fly_abort(self, t, measured_state, ref, elapsed):
        return self._multicopter(measured_state, elapsed, HOVER_PITCH,
                                 (self.hold_altitude, 0.0, 0.0))

    def fly_fixed_wing(self, t, measured_state, ref, elapsed):
        c = self.config
        _, z, _, z_dot, pitch, rate = measured_state
        altitude, climb, speed = -z, -z_dot, airspeed(measured_state)
        if self.path_setpoints:
            speed_sp, speed_rate_ff = airspeed_setpoint(self.airspeed_target, ref,
                                                        self.final_speed)
            reference = (-ref.Z, -ref.Z_dot)
        else:
            speed_sp, speed_rate_ff, reference = c.FW_AIRSPD_TRIM, 0.0, None
        if self.airspeed_ramp is not None:
            self.airspeed_ramp += PX4_AIRSPEED_RAMP * self.control_period
            if self.airspeed_ramp < speed_sp and speed < speed_sp:
                speed_sp = max(self.airspeed_ramp, speed)
            else:
                self.airspeed_ramp = None
        throttle, unlimited, tecs_pitch, climb_sp = self.tecs.step(
            altitude, climb, speed, self.final_altitude, speed_sp, reference, speed_rate_ff)
        pitch_sp = tecs_pitch + c.FW_PSP_OFF * DEG
        self.fw_pitch_sp = pitch_sp
        moment, rate_sp = self.fw_pitch.step(pitch_sp, pitch, rate)
        full = self.thrust_full
        tecs = throttle * full
        if elapsed < PX4_THROTTLE_BLEND_DURATION:
            share = elapsed / PX4_THROTTLE_BLEND_DURATION
            thrust = share * tecs + (1.0 - share) * self.blend_from
        else:
            thrust = tecs
        trim = c.FW_THR_TRIM
        parts = (("trim", trim, 0.0), ("energy", unlimited * full - trim, 0.0),
                 ("limit", tecs - unlimited * full, 0.0), ("blend", thrust - tecs, 0.0),
                 ("pitch", 0.0, moment))
        return self._command(thrust, moment, parts, pitch_sp, rate_sp, climb_sp,
                             measured_state, elapsed)
