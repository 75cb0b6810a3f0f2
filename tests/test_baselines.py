"""The controller interface (control.base) and its laws: LQ, open-loop trim, and the
PX4-style and ArduPilot-style tail-sitter transitions (docs/baselines.md)."""

import dataclasses
import math

import numpy as np
import pytest

from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.control.ardupilot import ArduPilotConfig, ArduPilotTailsitterTransition
from swqa_core.control.base import PHASES, Command, Controller
from swqa_core.control.factory import LAWS, make_controller
from swqa_core.control.fixed_wing import EnergyHold, airspeed_setpoint
from swqa_core.control.lq_bj import ControlLaw
from swqa_core.control.loops import PitchControl, PitchGains, VerticalControl
from swqa_core.control.px4 import (PX4_FW_PITCH, PX4_THROTTLE_BLEND_DURATION, Px4Config,
                                   Px4FrontTransition)
from swqa_core.control.trim import TrimLaw
from swqa_core.errors import ParameterError
from swqa_core.model.params import AircraftParams
from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate

DEG = math.pi / 180.0
DT = 0.005
AIRCRAFT = AircraftParams()
WEIGHT = AIRCRAFT.mass * AIRCRAFT.gravity


@pytest.fixture(scope="module")
def path():
    return load_scenario("S1").reference_path()


def hover_state(altitude=0.0, climb=1.0, pitch=90.0 * DEG, speed_x=0.0, rate=0.0):
    """A measured state: (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt)."""
    return (0.0, -altitude, speed_x, -climb, pitch, rate)


def px4(**changes):
    return Px4FrontTransition(dataclasses.replace(Px4Config(), **changes), AIRCRAFT, DT)


def ardupilot(**changes):
    return ArduPilotTailsitterTransition(dataclasses.replace(ArduPilotConfig(), **changes),
                                         AIRCRAFT, DT)


def fly(scenario):
    """simulate() with the law the scenario selects."""
    return simulate(scenario, law=make_controller(scenario))


# -- PX4-style front transition ----------------------------------------------------------
def test_px4_pitch_ramp_setpoint():
    law = px4(VT_F_TRANS_DUR=4.0, FW_PSP_OFF=3.0)
    assert law.transition_pitch_setpoint(0.0) == pytest.approx(90.0 * DEG)
    assert law.transition_pitch_setpoint(1.0) == pytest.approx(67.5 * DEG)    # 90 deg / 4 s
    assert law.transition_pitch_setpoint(2.0) == pytest.approx(45.0 * DEG)
    assert law.transition_pitch_setpoint(3.9) == pytest.approx(3.0 * DEG)     # FW_PSP_OFF
    assert law.transition_pitch_setpoint(10.0) == pytest.approx(3.0 * DEG)


def test_px4_ramp_starts_at_the_transition_command(path):
    law = px4(transition_start=0.5, VT_F_TRANS_DUR=3.0)
    cmds = {t: law.step(t, hover_state(), path.sample(t)) for t in (0.0, 0.25, 0.5, 1.0, 1.5)}
    assert [cmds[t].phase for t in (0.0, 0.25)] == ["hover", "hover"]
    assert cmds[0.25].details.pitch_setpoint == pytest.approx(90.0 * DEG)
    assert cmds[0.5].phase == "transition"
    assert cmds[1.0].details.pitch_setpoint == pytest.approx(75.0 * DEG)   # 0.5 s x 30 deg/s
    assert cmds[1.5].details.pitch_setpoint == pytest.approx(60.0 * DEG)


def test_px4_switch_conditions_pitch_and_airspeed():
    law = px4(VT_ARSP_TRANS=10.0)
    assert PX4_FW_PITCH == pytest.approx(90.0 * DEG - 1.05)           # -60 deg, hover frame
    assert law.transition_complete(PX4_FW_PITCH, 10.0)                # both at the threshold
    assert law.transition_complete(20.0 * DEG, 12.0)
    assert not law.transition_complete(PX4_FW_PITCH + 0.01, 12.0)     # not tilted enough
    assert not law.transition_complete(20.0 * DEG, 9.99)              # too slow


def test_px4_enters_fixed_wing_and_blends_the_thrust(path):
    law = px4(transition_start=0.0, VT_ARSP_TRANS=10.0)
    slow = law.step(0.0, hover_state(pitch=25.0 * DEG, speed_x=9.0, climb=0.0), path.sample(0.0))
    assert slow.phase == "transition"
    fast = hover_state(altitude=-path.sample(0.005).Z, pitch=25.0 * DEG, speed_x=12.0,
                       climb=0.0)
    first = law.step(0.005, fast, path.sample(0.005))
    assert first.phase == "fixed_wing" and first.details.event == "pitch and airspeed reached"
    assert first.thrust == pytest.approx(slow.thrust)         # blend starts at the MC thrust
    assert first.part("blend")[0] == pytest.approx(slow.thrust - sum(
        p[1] for p in first.parts if p[0] != "blend"))
    t_end = 0.005 + PX4_THROTTLE_BLEND_DURATION + DT
    late = law.step(t_end, fast, path.sample(t_end))
    assert late.part("blend") == (0.0, 0.0)                    # blend over after 1 s


def test_px4_quad_chute_on_transition_timeout(path):
    law = px4(transition_start=0.0, VT_TRANS_TIMEOUT=1.0)
    phases = []
    for n in range(241):                      # 1.2 s in hover attitude: never completes
        t = n * DT
        cmd = law.step(t, hover_state(altitude=2.0, climb=0.0), path.sample(t))
        phases.append(cmd.phase)
    assert phases[int(1.0 / DT)] == "transition"              # 1.0 s: not yet longer
    assert phases[int(1.0 / DT) + 1] == "abort" and phases[-1] == "abort"
    assert cmd.details.event == "VT_TRANS_TIMEOUT"
    assert cmd.details.pitch_setpoint == pytest.approx(90.0 * DEG)     # back to hover
    assert cmd.details.climb_setpoint == pytest.approx(0.0)             # holds 2 m


def test_px4_timeout_zero_disables_the_quad_chute(path):
    law = px4(transition_start=0.0, VT_TRANS_TIMEOUT=0.0)
    for n in range(400):
        cmd = law.step(n * DT, hover_state(climb=0.0), path.sample(n * DT))
    assert cmd.phase == "transition"


# -- ArduPilot-style forward transition ---------------------------------------------------
def test_ardupilot_pitches_over_at_the_fixed_rate(path):
    law = ardupilot(transition_start=0.0, Q_TAILSIT_RAT_FW=50.0)
    sp = {}
    for n in range(0, 120):                    # 0.6 s, hover attitude: no switch yet
        t = n * DT
        sp[n] = law.step(t, hover_state(), path.sample(t)).details.pitch_setpoint
    assert sp[0] == pytest.approx(90.0 * DEG)
    assert (sp[100] - sp[20]) / (80 * DT) == pytest.approx(-50.0 * DEG)
    assert sp[100] == pytest.approx(65.0 * DEG)
    assert law.transition_pitch_setpoint(2.0) == (pytest.approx(5.0 * DEG), 0.0)  # 85 deg tilt


def test_ardupilot_switch_on_the_tilt_angle_and_on_timeout(path):
    law = ardupilot(Q_TAILSIT_ANGLE=45.0, Q_TAILSIT_RAT_FW=50.0)
    assert law.transition_timeout() == pytest.approx(1.5 * 45.0 / 50.0)
    assert law.transition_complete(44.0 * DEG, 0.1) == "Q_TAILSIT_ANGLE reached"   # 46 tilt
    assert law.transition_complete(46.0 * DEG, 0.1) == ""                          # 44 tilt
    assert law.transition_complete(46.0 * DEG, 1.36) == "transition timeout"
    law = ardupilot(transition_start=0.0)
    cmd = law.step(0.0, hover_state(pitch=60.0 * DEG), path.sample(0.0))
    assert cmd.phase == "transition"
    cmd = law.step(DT, hover_state(pitch=40.0 * DEG), path.sample(DT))
    assert cmd.phase == "fixed_wing" and cmd.details.event == "Q_TAILSIT_ANGLE reached"


def test_ardupilot_timeout_completes_instead_of_aborting(path):
    law = ardupilot(transition_start=0.0)
    phases = [law.step(n * DT, hover_state(), path.sample(n * DT)).phase for n in range(300)]
    switch = phases.index("fixed_wing")
    assert switch * DT == pytest.approx(law.transition_timeout(), abs=DT)
    assert "abort" not in phases


def test_ardupilot_transition_throttle_is_held(path):
    law = ardupilot(transition_start=0.1)
    hover_cmds = [law.step(n * DT, hover_state(), path.sample(n * DT)) for n in range(20)]
    held = [law.step(n * DT, hover_state(pitch=(90 - n) * DEG), path.sample(n * DT))
            for n in range(20, 40)]
    assert hover_cmds[-1].phase == "hover" and held[0].phase == "transition"
    expected = max(WEIGHT, hover_cmds[-1].thrust)
    assert all(c.thrust == pytest.approx(expected) for c in held)


def test_ardupilot_fixed_wing_pitch_limiter():
    law = ardupilot(Q_TAILSIT_RAT_FW=50.0)
    law.fw_limit_pitch = 40.0 * DEG
    assert law.fixed_wing_pitch_limit(10.0 * DEG, 0.2) == pytest.approx(30.0 * DEG)
    assert law.fixed_wing_pitch_limit(35.0 * DEG, 0.2) == pytest.approx(35.0 * DEG)
    assert law.fw_limit_pitch is None                          # released for good
    assert law.fixed_wing_pitch_limit(10.0 * DEG, 0.3) == pytest.approx(10.0 * DEG)


# -- shared loops and the fixed-wing hold --------------------------------------------------
def energy_hold(speed_weight=0.0):
    gains = dataclasses.replace(Px4Config().energy_gains(), speed_weight=speed_weight)
    return EnergyHold(gains, AIRCRAFT.mass, AIRCRAFT.gravity, DT)


def hold_output(altitude=10.0, speed=15.0, speed_weight=0.0):
    """(thrust, pitch setpoint) answering level flight at 15 m/s, setpoint 10 m."""
    thrust, _, pitch_sp, _, _ = energy_hold(speed_weight).step(10.0, 0.0, 15.0, 0.0,
                                                               altitude, 0.0, speed)
    return thrust, pitch_sp


@pytest.mark.parametrize("speed_weight", [0.0, 1.0])
def test_fixed_wing_hold_response_signs(speed_weight):
    thrust0, pitch0 = hold_output(speed_weight=speed_weight)
    assert thrust0 == pytest.approx(Px4Config().FW_THR_TRIM)       # on target: trim
    assert pitch0 == pytest.approx(Px4Config().FW_PSP_OFF * DEG)
    low_thrust, low_pitch = hold_output(altitude=9.0, speed_weight=speed_weight)
    assert low_thrust > thrust0 and low_pitch > pitch0              # too low: climb
    high_thrust, high_pitch = hold_output(altitude=11.0, speed_weight=speed_weight)
    assert high_thrust < thrust0 and high_pitch < pitch0
    slow_thrust, slow_pitch = hold_output(speed=13.0, speed_weight=speed_weight)
    assert slow_thrust > thrust0                                    # too slow: more thrust
    if speed_weight > 0.0:
        assert slow_pitch < pitch0                                  # and trade height for speed
    else:
        assert slow_pitch == pytest.approx(pitch0)                  # pitch holds height only


def test_airspeed_setpoint_policies(path):
    ref = path.sample(2.0)
    assert airspeed_setpoint("path", ref, 15.0) == (ref.speed, ref.speed_rate)
    assert airspeed_setpoint("final", ref, 15.0) == (15.0, 0.0)


def test_pitch_and_vertical_loop_signs():
    pitch = PitchControl(PitchGains(6.5, math.inf, 1.2, 1.2), DT)
    moment, rate_sp = pitch.step(60.0 * DEG, 50.0 * DEG, 0.0)
    assert moment > 0.0 and rate_sp == pytest.approx(6.5 * 10.0 * DEG)
    vertical = VerticalControl(Px4Config().vertical_gains(), WEIGHT, AIRCRAFT.gravity, DT)
    assert vertical.step(5.0, 0.0, 0.0, 5.0, 0.0)[0] == pytest.approx(WEIGHT)   # on target
    assert vertical.step(5.0, 0.0, 0.0, 4.0, 0.0)[0] > WEIGHT                   # too low
    vertical.reset()
    assert vertical.step(5.0, 0.0, 0.0, 6.0, 0.0)[0] < WEIGHT                   # too high


# -- the factory and the scenario section ------------------------------------------------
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
    with pytest.raises(ParameterError):
        load_scenario("S1", overrides={"controller.px4.VT_TRANS_TIMEOUT": -1.0})


def test_lq_from_the_factory_flies_the_default_law_bit_for_bit():
    sc = load_scenario("S2")
    default = simulate(sc)
    assert np.array_equal(fly(sc).record.state, default.record.state)


def test_lq_command_keeps_the_node_attributes():
    sc = load_scenario("S2")
    cmd = simulate(sc).outputs[600]
    assert cmd.phase == "track"
    assert cmd.trim == cmd.part("trim")
    assert cmd.feedback.shape == (2,) and cmd.rejection.shape == (2,)
    assert tuple(cmd.feedback) == cmd.part("feedback")
    assert cmd.x.shape == (6,) and cmd.filter_state.shape == (6,)
    assert isinstance(cmd.interval, int)


def test_trim_law_answers_the_reference_trim(path):
    ref = path.sample(1.0)
    cmd = TrimLaw(DT).step(1.0, hover_state(), ref)
    assert (cmd.thrust, cmd.moment, cmd.phase) == (ref.thrust, ref.moment, "open_loop")


# -- offline flights and the interface contract ------------------------------------------
@pytest.fixture(scope="module")
def flights():
    out = {}
    for law in ("px4", "ardupilot"):
        for name in ("S1", "S2"):
            sc = load_scenario(name, overrides={"controller.law": law})
            out[law, name] = (sc, fly(sc))
    return out


@pytest.mark.parametrize("law", ["px4", "ardupilot"])
@pytest.mark.parametrize("name", ["S1", "S2"])
def test_baseline_flies_without_falling(flights, law, name):
    sc, res = flights[law, name]
    metrics = scenario_metrics(res.record, sc)
    assert metrics["outcome"] == "success", metrics["criteria"]
    phases = [c.phase for c in res.outputs]
    assert phases[0] == "hover" and phases[-1] == "fixed_wing"
    first = {p: phases.index(p) for p in set(phases)}
    assert sorted(first, key=first.get) == ["hover", "transition", "fixed_wing"]
    assert metrics["final_speed"] > 12.0


@pytest.mark.parametrize("law", LAWS)
def test_parts_sum_to_the_totals(law):
    sc = load_scenario("S2", overrides={"controller.law": law})
    for cmd in fly(sc).outputs:
        assert isinstance(cmd, Command) and cmd.phase in PHASES
        assert sum(p[1] for p in cmd.parts) == pytest.approx(cmd.thrust, rel=1e-12, abs=1e-12)
        assert sum(p[2] for p in cmd.parts) == pytest.approx(cmd.moment, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("law", LAWS)
def test_reset_restores_the_initial_state(law):
    sc = load_scenario("S2", overrides={"controller.law": law})
    controller = make_controller(sc)
    first = simulate(sc, law=controller)
    controller.reset()
    second = simulate(sc, law=controller)
    assert np.array_equal(first.record.state, second.record.state)
    assert np.array_equal(first.record.thrust, second.record.thrust)
    assert [c.phase for c in first.outputs] == [c.phase for c in second.outputs]
