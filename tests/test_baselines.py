"""The controller interface (control.base) and its laws: LQ, open-loop trim, and the
PX4 and ArduPilot tail-sitter transitions with their stock and path presets
(docs/baselines.md). Expected values are computed here from the formulas the docs print,
not from the functions under test."""

import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest

from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.analysis.transition import transition_metrics
from swqa_core.control.ardupilot import ArduPilotConfig, ArduPilotTailsitterTransition
from swqa_core.control.base import BASELINE_EDGES, PHASES, Command, Controller, PhasedLaw
from swqa_core.control.factory import LAWS, VARIANTS, make_controller, variant_values
from swqa_core.control.fixed_wing import (G, ApTecs, Px4Tecs, VelocitySmoothing,
                                          airspeed_setpoint)
from swqa_core.control.loops import (AlphaFilter, PitchControl, PitchGains, RateGains,
                                     ShapedAttitude, VerticalControl, angle_boost,
                                     sqrt_controller)
from swqa_core.control.lq_bj import ControlLaw
from swqa_core.control.px4 import Px4Config, Px4FrontTransition
from swqa_core.control.trim import TrimLaw
from swqa_core.errors import ParameterError
from swqa_core.model.params import AircraftParams
from swqa_core.scenario import load_scenario, to_yaml
from swqa_core.scenario.loader import scenario_keys
from swqa_core.sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[1]
DEG = math.pi / 180.0
DT = 0.005
AIRCRAFT = AircraftParams()
WEIGHT = AIRCRAFT.mass * AIRCRAFT.gravity
FULL = 31.4                                   # [N] controller.thrust_full
BASELINE_LABELS = ("px4", "px4:path", "ardupilot", "ardupilot:path")


@pytest.fixture(scope="module")
def path():
    return load_scenario("S1").reference_path()


def hover_state(altitude=0.0, climb=1.0, pitch=90.0 * DEG, speed_x=0.0, rate=0.0):
    """A measured state: (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt)."""
    return (0.0, -altitude, speed_x, -climb, pitch, rate)


def px4(**changes):
    return Px4FrontTransition(dataclasses.replace(Px4Config(), **changes), AIRCRAFT, DT, FULL,
                              15.1)


def ardupilot(**changes):
    return ArduPilotTailsitterTransition(dataclasses.replace(ArduPilotConfig(), **changes),
                                         AIRCRAFT, DT, FULL, 15.1)


def scenario(name, label, **values):
    return load_scenario(name, overrides={**variant_values(label), **values})


def fly(sc):
    """simulate() with the law the scenario selects."""
    return simulate(sc, law=make_controller(sc))


# -- PX4 front transition ------------------------------------------------------------
def test_px4_climb_rate_setpoint_decays_with_tau_2s(path):
    """FlightTaskTransition: the climb-rate setpoint starts at the climb rate and decays
    through u <- (1 - a) u, a = dt / (2 s + dt), every step from the first one on: after
    2 s of transition it is e^-1 of its start (to 0.13 % at 200 Hz)."""
    law = px4(transition_start=0.0)
    setpoints = [law.step(n * DT, hover_state(climb=1.0), path.sample(n * DT)).details
                 for n in range(401)]
    assert setpoints[0].phase_time == 0.0
    decay = 2.0 / (2.0 + DT)
    assert setpoints[0].climb_setpoint == pytest.approx(decay, rel=1e-12)
    at_2s = setpoints[400]                              # 400 steps = 2 s after the start
    assert at_2s.phase_time == pytest.approx(2.0)
    assert at_2s.climb_setpoint == pytest.approx(decay ** 401, rel=1e-12)
    assert at_2s.climb_setpoint == pytest.approx(math.exp(-1.0), rel=2e-3)


def test_px4_transition_has_no_position_setpoint_and_no_acceleration_feedforward(path):
    """The thrust answers the climb rate only: the same state at another altitude, or
    under a path that accelerates, gets the same thrust (no position setpoint, no
    acceleration feed-forward), and the planned collective is not tilt-compensated."""
    thrusts = []
    for altitude, t_ref in ((0.0, 0.0), (25.0, 0.0), (0.0, 2.5)):
        law = px4(transition_start=0.0)
        ref = path.sample(t_ref)
        thrusts.append([law.step(n * DT, hover_state(altitude=altitude, climb=0.5), ref).thrust
                        for n in range(50)])
    assert thrusts[0] == thrusts[1] == thrusts[2]
    # the first step: F = F_hover (1 + K_w (w_sp - w) / g), w_sp = 0.5 decay, w = 0.5
    w_sp = 0.5 * 2.0 / (2.0 + DT)
    assert thrusts[0][0] == pytest.approx(WEIGHT * (1.0 + 4.0 * (w_sp - 0.5) / AIRCRAFT.gravity))


def test_px4_completion_needs_pitch_past_minus_60_deg_and_transition_airspeed():
    law = px4(VT_ARSP_TRANS=10.0)
    threshold = math.pi / 2.0 - 1.05        # -1.05 rad in the hover frame = 29.84 deg here
    assert law.transition_complete(threshold, 10.0)
    assert law.transition_complete(20.0 * DEG, 12.0)
    assert not law.transition_complete(threshold + 1e-6, 12.0)     # not tilted enough
    assert not law.transition_complete(20.0 * DEG, 9.999)          # too slow


def test_px4_tilt_ramp_stops_at_the_first_setpoint_past_fw_psp_off(path):
    """tailsitter.cpp: the setpoint rotates at pi/2 / VT_F_TRANS_DUR while the previous
    setpoint's tilt is below pi/2 - FW_PSP_OFF, then holds."""
    law = px4(transition_start=0.0, VT_F_TRANS_DUR=4.0, FW_PSP_OFF=3.0)
    sp = [law.step(n * DT, hover_state(climb=0.0), path.sample(n * DT)).details.pitch_setpoint
          for n in range(1000)]
    rate = 90.0 / 4.0                                       # [deg/s]
    assert sp[200] == pytest.approx((90.0 - rate * 1.0) * DEG)  # 1 s: 67.5 deg
    first_past = next(n for n in range(1000) if rate * n * DT >= 87.0)
    assert sp[-1] == pytest.approx((90.0 - rate * first_past * DT) * DEG)
    assert sp[first_past + 1:] == [sp[-1]] * (999 - first_past)


def test_px4_quad_chute_on_transition_timeout(path):
    law = px4(transition_start=0.0, VT_TRANS_TIMEOUT=1.0)
    phases = []
    for n in range(241):                      # 1.2 s in hover attitude: never completes
        cmd = law.step(n * DT, hover_state(altitude=2.0, climb=0.0), path.sample(n * DT))
        phases.append(cmd.phase)
    assert phases[int(1.0 / DT)] == "transition"              # 1.0 s: not yet longer
    assert phases[int(1.0 / DT) + 1] == "abort" and phases[-1] == "abort"
    assert cmd.details.event == "VT_TRANS_TIMEOUT"
    assert cmd.details.pitch_setpoint == pytest.approx(90.0 * DEG)     # back to hover
    assert cmd.details.climb_setpoint == pytest.approx(0.0)             # holds 2 m


def test_px4_quad_chute_on_transition_altitude_loss(path):
    law = px4(transition_start=0.0, VT_QC_T_ALT_LOSS=20.0)
    ref = path.sample(0.0)
    assert law.step(0.0, hover_state(altitude=30.0), ref).phase == "transition"
    assert law.step(DT, hover_state(altitude=10.0), ref).phase == "transition"    # 20 m: not more
    cmd = law.step(2 * DT, hover_state(altitude=9.9), ref)
    assert (cmd.phase, cmd.details.event) == ("abort", "VT_QC_T_ALT_LOSS")


def test_px4_timeout_zero_disables_the_quad_chute(path):
    law = px4(transition_start=0.0, VT_TRANS_TIMEOUT=0.0)
    for n in range(400):
        cmd = law.step(n * DT, hover_state(climb=0.0), path.sample(n * DT))
    assert cmd.phase == "transition"


def test_px4_enters_fixed_wing_and_blends_the_thrust_over_1s(path):
    law = px4(transition_start=0.0, VT_ARSP_TRANS=10.0)
    slow = law.step(0.0, hover_state(pitch=25.0 * DEG, speed_x=9.0, climb=0.0), path.sample(0.0))
    assert slow.phase == "transition"
    fast = hover_state(altitude=1.0, pitch=25.0 * DEG, speed_x=12.0, climb=0.0)
    first = law.step(DT, fast, path.sample(DT))
    assert first.phase == "fixed_wing" and first.details.event == "pitch and airspeed reached"
    assert first.thrust == pytest.approx(slow.thrust)          # blend starts at the MC thrust
    half = [law.step(DT + n * DT, fast, path.sample(0.0)) for n in range(1, 201)]
    tecs = half[99].thrust - half[99].part("blend")[0]
    assert half[99].thrust == pytest.approx(0.5 * tecs + 0.5 * slow.thrust)   # 0.5 s in
    assert half[-1].part("blend") == (0.0, 0.0)                 # over after 1 s


def test_px4_tecs_reference_model_climbs_at_fw_t_clmb_r_sp():
    """TECS's altitude reference to a setpoint 100 m above: its climb rate grows at
    FW_T_VERT_ACC (jerk 1000 m/s^3: v(t) = a t - a^2 / (2 j)) and stops at
    min(FW_T_CLMB_R_SP, FW_T_CLMB_MAX) = 3 m/s; TECS's climb-rate setpoint is
    (h_ref - h) / FW_T_ALT_TC + FW_T_HRATE_FF dh_ref."""
    config = Px4Config()
    tecs = Px4Tecs(config.tecs_params(FULL), DT)
    rates = []
    for _ in range(601):                                    # init + 3 s
        _, _, _, climb_sp = tecs.step(0.0, 0.0, 15.0, 100.0, 15.0)
        rates.append(tecs.reference[1])
    a, j = 7.0, 1000.0
    assert rates[40] == pytest.approx(a * 40 * DT - a * a / (2.0 * j), abs=1e-9)   # 0.2 s
    assert max(rates) == pytest.approx(3.0, abs=1e-9)
    assert rates[-1] == pytest.approx(3.0, abs=1e-9)
    h_ref = tecs.reference[0]
    assert climb_sp == pytest.approx(min(h_ref / 5.0 + 0.3 * 3.0, 5.0))


def test_velocity_smoothing_reaches_its_setpoint_within_its_limits():
    traj = VelocitySmoothing(max_jerk=20.0, max_accel=2.0, max_vel=10.0)
    traj.reset(0.0, 0.0, 0.0)
    accels = []
    for _ in range(1000):
        traj.update_durations(3.0)
        traj.update_traj(DT)
        accels.append(traj.a)
    assert traj.v == pytest.approx(3.0, abs=1e-9) and abs(traj.a) < 1e-9
    assert max(accels) <= 2.0 + 1e-12
    # jerk-limited start: v = j t^2 / 2 while the acceleration is below its limit
    traj.reset(0.0, 0.0, 0.0)
    traj.update_durations(3.0)
    traj.update_traj(0.05)
    assert traj.v == pytest.approx(20.0 * 0.05 ** 2 / 2.0, rel=1e-12)


# -- ArduPilot forward transition ------------------------------------------------------
def test_ardupilot_derives_rat_fw_when_it_was_never_set():
    """Tailsitter::setup: RAT_FW = Q_TAILSIT_ANGLE / (Q_TRANSITION_MS / 2000)."""
    assert ArduPilotConfig().transition_rate() == pytest.approx(45.0 / (5000.0 / 2000.0))
    assert ArduPilotConfig().transition_rate() == pytest.approx(18.0)
    set_rate = dataclasses.replace(ArduPilotConfig(), Q_TAILSIT_RAT_FW=50.0)
    assert set_rate.transition_rate() == 50.0
    changed = dataclasses.replace(ArduPilotConfig(), Q_TAILSIT_ANGLE=60.0, Q_TRANSITION_MS=2000.0)
    assert changed.transition_rate() == pytest.approx(60.0)


def test_ardupilot_pitches_over_at_the_derived_rate(path):
    law = ardupilot(transition_start=0.0, Q_A_RATE_FF_ENAB=False)
    commands = [law.step(n * DT, hover_state(), path.sample(n * DT)).details.pitch_setpoint
                for n in range(200)]
    assert commands[0] == pytest.approx(90.0 * DEG)
    assert (commands[150] - commands[50]) / (100 * DT) == pytest.approx(-18.0 * DEG)
    assert law.transition_pitch_command(10.0) == pytest.approx(5.0 * DEG)      # 85 deg at most


def test_ardupilot_transition_throttle_is_hover_over_cos_tilt_with_boost(path):
    """max(hover, throttle in), divided by cos(tilt) (Q_A_ANGLE_BOOST = 1); the hover
    throttle learnt is the weight."""
    for tilt_deg in (0.0, 30.0, 40.0, 60.0):
        law = ardupilot(transition_start=0.0, Q_TAILSIT_ANGLE=75.0)
        cmd = law.step(0.0, hover_state(pitch=(90.0 - tilt_deg) * DEG), path.sample(0.0))
        assert cmd.phase == "transition"
        assert cmd.thrust == pytest.approx(WEIGHT / math.cos(tilt_deg * DEG), rel=1e-12)
    law = ardupilot(transition_start=0.0, Q_A_ANGLE_BOOST=False)
    cmd = law.step(0.0, hover_state(pitch=50.0 * DEG), path.sample(0.0))
    assert cmd.thrust == pytest.approx(WEIGHT)


def test_ardupilot_transition_throttle_holds_the_larger_of_hover_and_current(path):
    law = ardupilot(transition_start=0.1, Q_A_ANGLE_BOOST=False)
    hover = [law.step(n * DT, hover_state(climb=0.0, altitude=0.0 if n == 0 else -1.0),
                      path.sample(n * DT)) for n in range(20)]
    assert hover[-1].phase == "hover" and hover[-1].thrust > WEIGHT     # climbing back to 0 m
    held = [law.step(n * DT, hover_state(pitch=(90 - n) * DEG), path.sample(n * DT))
            for n in range(20, 40)]
    assert held[0].phase == "transition"
    assert all(c.thrust == pytest.approx(hover[-1].thrust) for c in held)


def test_ardupilot_timeout_formula_and_switch(path):
    """(Q_TAILSIT_ANGLE + initial pitch) / RAT_FW x 1.5 s, the initial pitch in the VTOL
    frame (nose up positive); the timeout counts as complete."""
    law = ardupilot(transition_start=0.0)
    phases = [law.step(n * DT, hover_state(), path.sample(n * DT)).phase for n in range(1000)]
    timeout = 1.5 * (45.0 + 0.0) / 18.0
    assert law.transition_timeout() == pytest.approx(timeout)               # 3.75 s
    assert phases.index("fixed_wing") == next(n for n in range(1000) if n * DT > timeout)
    assert "abort" not in phases and law.event == "transition timeout"
    tilted = ardupilot(transition_start=0.0)
    tilted.attitude.target = 80.0 * DEG                     # the target 10 deg forward
    tilted.step(0.0, hover_state(), path.sample(0.0))
    assert tilted.transition_timeout() == pytest.approx(1.5 * (45.0 - 10.0) / 18.0)


def test_ardupilot_switch_on_the_tilt_angle(path):
    law = ardupilot(Q_TAILSIT_ANGLE=45.0)
    assert law.transition_complete(44.0 * DEG, 0.1) == "Q_TAILSIT_ANGLE reached"   # 46 tilt
    assert law.transition_complete(46.0 * DEG, 0.1) == ""                          # 44 tilt
    law = ardupilot(transition_start=0.0)
    assert law.step(0.0, hover_state(pitch=60.0 * DEG), path.sample(0.0)).phase == "transition"
    cmd = law.step(DT, hover_state(pitch=40.0 * DEG), path.sample(DT))
    assert cmd.phase == "fixed_wing" and cmd.details.event == "Q_TAILSIT_ANGLE reached"


def test_ardupilot_fixed_wing_pitch_limiter():
    law = ardupilot()
    law.fw_limit_pitch = 40.0 * DEG                 # RAT_FW 18 deg/s
    assert law.fixed_wing_pitch_limit(10.0 * DEG, 0.5) == pytest.approx(31.0 * DEG)
    assert law.fixed_wing_pitch_limit(35.0 * DEG, 0.5) == pytest.approx(35.0 * DEG)
    assert law.fw_limit_pitch is None                          # released for good
    assert law.fixed_wing_pitch_limit(10.0 * DEG, 0.6) == pytest.approx(10.0 * DEG)


def test_ardupilot_tecs_height_demand_climbs_at_tecs_clmb_max_through_a_3s_lag():
    """AP_TECS's height demand to a step 100 m up: rate-limited to TECS_CLMB_MAX = 5 m/s,
    then the first-order lag of TECS_HDEM_TCONST = 3 s, whose climb-rate demand is
    (h_ltd - h_lpf) / 3 s."""
    tecs = ApTecs(ArduPilotConfig().tecs_params(FULL), DT)
    tecs.step(0.0, 0.0, 15.0, 0.0, 0.0, 0.0, 15.0, vtol=False)     # initialise at 0 m
    tecs.pitch_unc = tecs.thr_clip = tecs.seb_dot_clip = 0          # nothing saturated
    ltd, lpf = [], []
    for _ in range(4):
        tecs._update_height_demand(100.0)
        ltd.append(tecs.hgt_dem_rate_ltd)
        lpf.append(tecs.hgt_dem_lpf)
    assert ltd == pytest.approx([5.0 * DT * k for k in (1, 2, 3, 4)])
    c = DT / (DT + 3.0)
    assert lpf[0] == pytest.approx(c * ltd[0])
    assert lpf[1] == pytest.approx(c * ltd[1] + (1.0 - c) * lpf[0])
    assert tecs.hgt_rate_dem == pytest.approx((ltd[3] - lpf[2]) / 3.0)


# -- shared loops ------------------------------------------------------------------------
def test_sqrt_controller_hand_cases():
    p, a = 4.5, 9.6
    linear = a / p ** 2                                     # 0.474: P inside, sqrt beyond
    assert sqrt_controller(0.1, p, a, 0.0) == pytest.approx(0.45)
    assert sqrt_controller(1.0, p, a, 0.0) == pytest.approx(math.sqrt(2.0 * a * (1.0 - linear / 2)))
    assert sqrt_controller(-1.0, p, a, 0.0) == pytest.approx(-math.sqrt(2.0 * a * (1.0 - linear / 2)))
    assert sqrt_controller(0.001, 1000.0, 0.0, DT) == pytest.approx(0.001 / DT)  # |e| / dt
    assert sqrt_controller(2.0, 0.0, 8.0, 0.0) == pytest.approx(math.sqrt(32.0))


def test_shaped_attitude_target_rate_moves_at_most_accel_dt():
    gains = ArduPilotConfig().shaping_gains()
    attitude = ShapedAttitude(gains, DT)
    rates = []
    for _ in range(1000):
        attitude.step(60.0 * DEG, 90.0 * DEG, 0.0)
        rates.append(attitude.target_rate)
    steps = np.abs(np.diff([0.0] + rates))
    assert np.max(steps) <= 1100.0 * DEG * DT * (1 + 1e-12)
    assert attitude.target == pytest.approx(60.0 * DEG, abs=1e-8)    # e^(-t / tc) at the end


def test_angle_boost_hand_cases():
    assert angle_boost(0.5, 60.0 * DEG) == pytest.approx(1.0)
    assert angle_boost(0.5, 0.0) == pytest.approx(0.5)
    c = math.cos(88.0 * DEG)                     # past 84 deg: 1/0.1, faded by 10 cos
    assert angle_boost(0.5, 88.0 * DEG) == pytest.approx(0.5 * 10.0 * c / 0.1)


def test_alpha_filter_formula():
    f = AlphaFilter(2.0)
    f.reset(1.0)
    assert f.update(0.0, 0.01) == pytest.approx(2.0 / 2.01)


def test_pitch_and_vertical_loop_signs():
    pitch = PitchControl(PitchGains(6.5, math.inf, RateGains(1.2, 1.2)), DT)
    moment, rate_sp = pitch.step(60.0 * DEG, 50.0 * DEG, 0.0)
    assert moment > 0.0 and rate_sp == pytest.approx(6.5 * 10.0 * DEG)
    vertical = VerticalControl(Px4Config().vertical_gains(), WEIGHT, AIRCRAFT.gravity, DT)
    assert vertical.step(5.0, 0.0, 0.0, 5.0, 0.0)[0] == pytest.approx(WEIGHT)   # on target
    assert vertical.step(5.0, 0.0, 0.0, 4.0, 0.0)[0] > WEIGHT                   # too low
    vertical.reset()
    assert vertical.step(5.0, 0.0, 0.0, 6.0, 0.0)[0] < WEIGHT                   # too high
    vertical.reset()
    assert vertical.step(None, 0.0, None, 50.0, 0.0)[0] == pytest.approx(WEIGHT)  # no position


def test_airspeed_setpoint_policies(path):
    ref = path.sample(2.0)
    assert airspeed_setpoint("path", ref, 15.0) == (ref.speed, ref.speed_rate)
    assert airspeed_setpoint("final", ref, 15.0) == (15.0, 0.0)


# -- the phase machine -----------------------------------------------------------------
def test_phase_machine_edges_and_the_back_transition_hook(path):
    assert set(BASELINE_EDGES) <= set(PHASES)
    assert "back_transition" in BASELINE_EDGES["fixed_wing"]
    assert "hover" in BASELINE_EDGES["back_transition"]
    law = px4()
    with pytest.raises(RuntimeError, match="no phase change hover -> fixed_wing"):
        law.enter("fixed_wing", 0.0, "test")
    for kind in (Px4FrontTransition, ArduPilotTailsitterTransition):
        assert issubclass(kind, PhasedLaw)

    assert not px4().back_transition_commanded(1e6)             # a take-off: never
    level = hover_state(climb=0.0, pitch=3 * DEG, speed_x=15.0)
    for kind in (Px4FrontTransition, ArduPilotTailsitterTransition):
        config = Px4Config() if kind is Px4FrontTransition else ArduPilotConfig()
        law = kind(config, AIRCRAFT, DT, FULL, 15.1, back_transition_start=0.01)
        assert law.phase == "fixed_wing"
        law.step(0.0, level, path.sample(0.0))
        assert law.phase == "fixed_wing"
        law.step(0.01, level, path.sample(0.01))
        assert law.phase == "back_transition" and law.event == "back-transition command"

    class Bare(PhasedLaw):
        def reset_loops(self):
            pass

        def update_phase(self, t, measured_state, ref):
            pass

    bare = Bare()
    bare.reset()
    bare.phase = "back_transition"
    with pytest.raises(NotImplementedError, match="back-transition"):
        bare.step(0.0, level, path.sample(0.0))


# -- presets, keys and the factory -----------------------------------------------------
def test_a_preset_gives_the_defaults_and_a_set_key_wins():
    stock = load_scenario("S2")
    assert stock.controller.px4.preset == "stock" and stock.controller.px4.VT_F_TRANS_DUR == 5.0
    assert stock.sources["controller.px4.VT_F_TRANS_DUR"] == "default"
    tuned = load_scenario("S2", overrides={"controller.px4.preset": "path"})
    assert tuned.controller.px4.VT_F_TRANS_DUR == 3.5
    assert tuned.sources["controller.px4.VT_F_TRANS_DUR"] == "preset path"
    assert tuned.controller.px4.VT_ARSP_TRANS == 10.0       # no departure: the default
    mine = load_scenario("S2", overrides={"controller.px4.preset": "path",
                                          "controller.px4.VT_F_TRANS_DUR": 4.0})
    assert mine.controller.px4.VT_F_TRANS_DUR == 4.0
    # with_values: a new preset re-derives the keys nobody set, keeps the one set
    back = mine.with_values({"controller.px4.preset": "stock"})
    assert back.controller.px4.VT_F_TRANS_DUR == 4.0 and back.controller.px4.FW_PSP_OFF == 0.0
    assert stock.with_values({"controller.px4.preset": "path"}) == tuned
    # a resolved scenario sets every key: it flies the same preset values
    again = load_scenario(yaml_mapping(tuned))
    assert again == tuned
    with pytest.raises(ParameterError, match="controller.ardupilot.preset"):
        load_scenario("S2", overrides={"controller.ardupilot.preset": "tuned"})


def yaml_mapping(sc):
    import yaml
    return yaml.safe_load(to_yaml(sc))


def test_preset_scenario_files_fly_the_presets():
    for law in ("px4", "ardupilot"):
        sc = load_scenario(f"S2_{law}_path")
        assert sc.controller.law == law
        assert getattr(sc.controller, law).preset == "path"
        direct = load_scenario("S2", overrides=variant_values(f"{law}:path"))
        assert dataclasses.replace(sc, name="", description="") == \
            dataclasses.replace(direct, name="", description="")


def test_every_departure_of_a_preset_is_listed_in_the_docs():
    text = (ROOT / "docs" / "baselines.md").read_text()
    for name, key in scenario_keys().items():
        if key.presets:
            law, short = name.split(".")[1], name.split(".")[-1]
            assert re.search(rf"\| {law} +\| `{re.escape(short)}` +\|", text), \
                f"{name}: a departure of a preset that docs/baselines.md does not list"


@pytest.mark.parametrize("values,keys", [
    ({"controller.px4.FW_AIRSPD_MIN": 16.0}, ("FW_AIRSPD_MIN", "FW_AIRSPD_TRIM")),
    ({"controller.px4.MPC_THR_MIN": 40.0}, ("MPC_THR_MIN", "MPC_THR_MAX")),
    ({"controller.ardupilot.PTCH_LIM_MIN_DEG": 30.0}, ("PTCH_LIM_MIN_DEG", "PTCH_LIM_MAX_DEG")),
    ({"controller.ardupilot.THR_MAX": 40.0}, ("THR_MAX", "thrust_full")),
])
def test_inconsistent_baseline_keys_are_refused_naming_both(values, keys):
    with pytest.raises(ParameterError, match=rf"{keys[0]} \(.*\) must be .*{keys[1]}"):
        load_scenario("S2", overrides=values)


def test_variant_labels():
    assert variant_values("px4:path") == {"controller.law": "px4",
                                          "controller.px4.preset": "path"}
    assert variant_values("lq") == {"controller.law": "lq"}
    with pytest.raises(ParameterError, match="valid: lq, trim"):
        variant_values("px4:tuned")


def test_factory_builds_the_selected_law():
    kinds = {"lq": ControlLaw, "trim": TrimLaw, "px4": Px4FrontTransition,
             "ardupilot": ArduPilotTailsitterTransition}
    assert set(kinds) == set(LAWS)
    for law, kind in kinds.items():
        built = make_controller(load_scenario("S1", overrides={"controller.law": law}))
        assert isinstance(built, kind) and isinstance(built, Controller)
        assert built.control_period == pytest.approx(0.005)
    assert load_scenario("S1").controller.law == "lq"                     # the default
    with pytest.raises(ParameterError, match="controller.law"):
        load_scenario("S1", overrides={"controller.law": "inav"})


def test_baseline_parameters_are_scenario_keys():
    sc = load_scenario("S1", overrides={"controller.law": "px4",
                                        "controller.px4.VT_F_TRANS_DUR": 4.0,
                                        "controller.ardupilot.Q_TAILSIT_ANGLE": 60.0})
    assert make_controller(sc).tilt_rate == pytest.approx(math.pi / 2 / 4.0)
    assert sc.controller.ardupilot.Q_TAILSIT_ANGLE == 60.0
    with pytest.raises(ParameterError, match="controller.px4.VT_TRANS_TIMEOUT"):
        load_scenario("S1", overrides={"controller.px4.VT_TRANS_TIMEOUT": -1.0})
    final = make_controller(scenario("S1", "ardupilot")).final_altitude
    path = load_scenario("S1").reference_path()
    assert final == pytest.approx(-path.sample(5.0).Z)


def test_lq_from_the_factory_flies_the_default_law_bit_for_bit():
    sc = load_scenario("S2")
    assert np.array_equal(fly(sc).record.state, simulate(sc).record.state)


def test_trim_law_answers_the_reference_trim(path):
    ref = path.sample(1.0)
    cmd = TrimLaw(DT).step(1.0, hover_state(), ref)
    assert (cmd.thrust, cmd.moment, cmd.phase) == (ref.thrust, ref.moment, "open_loop")


# -- offline flights and the interface contract ------------------------------------------
@pytest.fixture(scope="module")
def flights():
    out = {}
    for label in BASELINE_LABELS:
        for name in ("S1", "S2"):
            sc = scenario(name, label)
            out[label, name] = (sc, fly(sc))
    return out


@pytest.mark.parametrize("label", ["px4:path", "ardupilot:path"])
@pytest.mark.parametrize("name", ["S1", "S2"])
def test_path_presets_fly_the_path_without_falling(flights, label, name):
    sc, res = flights[label, name]
    metrics = scenario_metrics(res.record, sc)
    assert metrics["tracking_ok"], {k: v for k, v in metrics.items() if k.startswith("tracking")}
    assert metrics["outcome"] != "fell", metrics["criteria"]
    phases = [c.phase for c in res.outputs]
    first = {p: phases.index(p) for p in set(phases)}
    assert sorted(first, key=first.get) == ["hover", "transition", "fixed_wing"]
    assert transition_metrics(res.record, sc)["final_speed"] > 14.0


@pytest.mark.parametrize("label", ["px4", "ardupilot"])
@pytest.mark.parametrize("name", ["S1", "S2"])
def test_stock_laws_climb_out_without_the_path(flights, label, name):
    """Stock: transition from the start, no altitude lost, fixed-wing flight before the
    end, and (following no path) well below the path's climb when they switch."""
    sc, res = flights[label, name]
    phases = [c.phase for c in res.outputs]
    assert phases[0] == "transition" and phases[-1] == "fixed_wing"
    metrics = transition_metrics(res.record, sc)
    assert metrics["altitude_lost"] == 0.0 and not metrics["tracking_ok"]
    switch = phases.index("fixed_wing")
    assert -res.record.state[switch, 1] < -res.record.ref["Z"][switch] - 1.0


@pytest.mark.parametrize("label", list(LAWS) + list(VARIANTS))
def test_parts_sum_to_the_totals(label):
    for cmd in fly(scenario("S2", label)).outputs:
        assert isinstance(cmd, Command) and cmd.phase in PHASES
        assert sum(p[1] for p in cmd.parts) == pytest.approx(cmd.thrust, rel=1e-12, abs=1e-12)
        assert sum(p[2] for p in cmd.parts) == pytest.approx(cmd.moment, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("label", list(LAWS) + list(VARIANTS))
def test_reset_restores_the_initial_state(label):
    sc = scenario("S2_real", label)
    controller = make_controller(sc)
    first = simulate(sc, law=controller)
    controller.reset()
    second = simulate(sc, law=controller)
    assert np.array_equal(first.record.state, second.record.state)
    assert np.array_equal(first.record.thrust, second.record.thrust)
    assert [c.phase for c in first.outputs] == [c.phase for c in second.outputs]


# -- through the graph ---------------------------------------------------------------------
@pytest.mark.parametrize("label", list(LAWS) + list(VARIANTS))
@pytest.mark.parametrize("name", ["S2", "S2_real"])
def test_every_law_flies_the_offline_numbers_through_the_graph(graph, probe, label, name):
    """Lock-step through the node processes equals the offline flight to 1e-9, for every
    law and preset, and the recorded status carries its phases."""
    from swqa_msgs.msg import ControlCommand, ControllerStatus, PlantState

    from graph_helpers import start_graph, subscribe, summary
    from swqa_graph import topics
    sc = scenario(name, label)
    states = subscribe(probe, PlantState, topics.PLANT_STATE)
    commands = subscribe(probe, ControlCommand, topics.COMMAND)
    statuses = subscribe(probe, ControllerStatus, topics.STATUS)
    plant = start_graph(graph, sc, probe=probe)
    n = sc.simulation.control_steps
    assert probe.spin_until(lambda: plant.poll() is not None, 120), plant.output()[-2000:]
    assert plant.poll() == 0, plant.output()[-2000:]
    probe.spin_until(lambda: min(len(states), len(commands), len(statuses)) >= n + 1, 10)
    graph.stop_all()
    offline = simulate(sc)
    assert summary(plant)["rejected"] == 0
    s = np.array([[m.x, m.z, m.x_dot, m.z_dot, m.pitch, m.pitch_rate] for m in states])
    c = np.array([[m.thrust, m.pitch_moment] for m in sorted(commands, key=lambda m: m.sequence)])
    assert s.shape == offline.record.state.shape
    assert np.max(np.abs(s - offline.record.state)) <= 1e-9
    assert np.max(np.abs(c - np.array([[o.thrust, o.moment] for o in offline.outputs]))) <= 1e-9
    phases = [m.phase for m in sorted(statuses, key=lambda m: m.sequence)]
    assert phases == [o.phase for o in offline.outputs]
    assert all(m.law == sc.controller.law for m in statuses)
