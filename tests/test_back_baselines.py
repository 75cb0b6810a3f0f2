"""The autopilot baselines on a back-transition path (docs/baselines.md, "The
back-transition"): PX4's pitch-setpoint ramp and completion, ArduPilot's pitch-up at
Q_TAILSIT_RAT_VT and its VTOL pitch limit, B1 flown offline to hover, and lock-step
through the graph. Expected values are computed here from the formulas the docs print."""

import json
import math
import os
import subprocess

import numpy as np
import pytest

from metric_checks import metric_differences
from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.analysis.outcome import OUTCOMES
from swqa_core.control.ardupilot import ArduPilotConfig, ArduPilotTailsitterTransition
from swqa_core.control.factory import make_controller, variant_values
from swqa_core.control.px4 import Px4Config, Px4FrontTransition
from swqa_core.model.params import AircraftParams
from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate
from swqa_graph.processes import executable

DEG = math.pi / 180.0
DT = 0.005
AIRCRAFT = AircraftParams()
WEIGHT = AIRCRAFT.mass * AIRCRAFT.gravity
FULL = 31.4


@pytest.fixture(scope="module")
def ref():
    return load_scenario("B1").reference_path().sample(0.0)


def level(pitch=3.0 * DEG, speed=15.0, climb=0.0, rate=0.0):
    """A measured state (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt) in level flight."""
    return (0.0, 0.0, speed, -climb, pitch, rate)


def px4(start=0.0):
    return Px4FrontTransition(Px4Config(), AIRCRAFT, DT, FULL, 35.0,
                              back_transition_start=start)


def ardupilot(start=0.0):
    return ArduPilotTailsitterTransition(ArduPilotConfig(), AIRCRAFT, DT, FULL, 35.0,
                                         back_transition_start=start)


def steps(law, ref, seconds, state=None, start=0.0):
    """Commands of ``law`` over ``seconds`` from ``start``, the same ``state`` every step."""
    state = state or level()
    return [law.step(start + n * DT, state, ref) for n in range(int(round(seconds / DT)) + 1)]


# -- PX4 -----------------------------------------------------------------------------
def test_px4_pitch_setpoint_ramps_at_pi_over_2_per_vt_b_trans_dur(ref):
    """No fixed-wing setpoint before the command: the ramp starts at 0 pitch and rises at
    pi/2 / 10 s (VT_B_TRANS_DUR's default): 45 deg after 5 s, the half."""
    law = px4()
    assert law.phase == "fixed_wing" and law.back_transition_duration == 10.0
    cmds = steps(law, ref, 5.0)
    assert all(c.phase == "back_transition" for c in cmds)
    assert cmds[0].details.pitch_setpoint == 0.0
    assert cmds[-1].details.pitch_setpoint == pytest.approx(45.0 * DEG, abs=1e-12)
    assert cmds[200].details.pitch_setpoint == pytest.approx(1.0 * 9.0 * DEG, abs=1e-12)


def test_px4_ramp_starts_at_the_last_fixed_wing_pitch_setpoint(ref):
    law = px4(start=0.5)
    fw = steps(law, ref, 0.495)
    assert {c.phase for c in fw} == {"fixed_wing"}
    first = law.step(0.5, level(), ref)
    assert first.phase == "back_transition"
    assert first.details.pitch_setpoint == fw[-1].details.pitch_setpoint


def test_px4_back_transition_completes_at_minus_0_26_rad_in_the_hover_frame(ref):
    law = px4()
    law.step(0.0, level(), ref)
    law.step(DT, level(pitch=(90.0 - 15.0) * DEG), ref)       # -0.2618 rad < -0.26: not yet
    assert law.phase == "back_transition"
    cmd = law.step(2 * DT, level(pitch=math.pi / 2 - 0.2599), ref)
    assert cmd.phase == "hover" and "PITCH_THRESHOLD_AUTO_TRANSITION_TO_MC" in law.event
    assert cmd.details.pitch_setpoint == math.pi / 2


def test_px4_back_transition_times_out_after_vt_b_trans_dur_and_holds_altitude(ref):
    law = px4()
    cmds = steps(law, ref, 10.0)
    assert cmds[-1].phase == "back_transition"                 # elapsed = 10 s: not longer
    cmd = law.step(10.0 + DT, (0.0, -12.0, 15.0, 0.0, 3.0 * DEG, 0.0), ref)
    assert cmd.phase == "hover" and law.event == "VT_B_TRANS_DUR elapsed"
    assert law.hold_altitude == 12.0
    assert law.step(10.0 + 2 * DT, (0.0, -12.0, 0.0, 0.0, math.pi / 2, 0.0), ref).phase == "hover"


def test_px4_back_transition_thrust_is_the_multicopter_collective(ref):
    """Climb rate 0 measured and commanded, no integrator yet: the hover thrust."""
    cmd = px4().step(0.0, level(), ref)
    assert cmd.thrust == pytest.approx(WEIGHT, rel=1e-12)


# -- ArduPilot -----------------------------------------------------------------------
def test_ardupilot_pitches_up_at_q_tailsit_rat_vt_50_deg_s(ref):
    """Initial nav_pitch: the trimmed pitch (3 deg); + 50 deg/s: 28 deg after 0.5 s. The
    throttle: the hover throttle (> TRIM_THROTTLE), no boost."""
    law = ardupilot()
    assert law.back_rate == pytest.approx(50.0 * DEG) and law.back_angle == 45.0
    cmds = steps(law, ref, 0.5)
    assert all(c.phase == "back_transition" for c in cmds)
    assert cmds[-1].details.pitch_setpoint == pytest.approx(28.0 * DEG, abs=1e-12)
    assert all(c.thrust == WEIGHT for c in cmds)


def test_ardupilot_back_transition_timeout_and_angle(ref):
    """Timeout (45 - 3) / 50 x 1.5 = 1.26 s; |pitch| > 45 deg switches before it."""
    law = ardupilot()
    law.step(0.0, level(), ref)
    assert law.back_transition_timeout() == pytest.approx(1.26)
    cmds = steps(law, ref, 1.245, start=DT)               # to t = 1.25 s
    assert cmds[-1].phase == "back_transition"
    assert law.step(1.265, level(), ref).phase == "hover" and law.event == "transition timeout"
    law = ardupilot()
    law.step(0.0, level(), ref)
    law.step(DT, level(pitch=45.0 * DEG), ref)
    assert law.phase == "back_transition"
    law.step(2 * DT, level(pitch=46.0 * DEG), ref)
    assert law.phase == "hover" and law.event == "Q_TAILSIT_ANGLE reached"


def test_ardupilot_vtol_pitch_rises_no_faster_than_rat_vt_after_the_switch(ref):
    """Switch at 46 deg: the VTOL command is 46 + 50 t deg until it passes the vertical
    (0.88 s), then 90 deg."""
    law = ardupilot()
    law.step(0.0, level(), ref)
    switch = law.step(DT, level(pitch=46.0 * DEG), ref)
    assert switch.details.pitch_setpoint == pytest.approx(46.0 * DEG, abs=1e-12)
    cmds = steps(law, ref, 1.0, level(pitch=46.0 * DEG), start=2 * DT)
    assert cmds[39].details.pitch_setpoint == pytest.approx(56.0 * DEG, abs=1e-9)
    assert cmds[-1].details.pitch_setpoint == math.pi / 2
    assert all(b.details.pitch_setpoint >= a.details.pitch_setpoint for a, b in zip(cmds, cmds[1:]))


def test_the_take_off_is_flown_as_before():
    for label in ("px4", "ardupilot"):
        law = make_controller(load_scenario("S1", variant_values(label)))
        assert law.back_transition_start is None and law.phase == "hover"


# -- B1 offline, and through the graph -----------------------------------------------
@pytest.mark.parametrize("label", ["px4", "ardupilot"])
def test_b1_ends_in_hover_returning_to_the_altitude_of_the_switch(label):
    """Stock: back_transition from t = 0, hover before the end, over the last 2 s the
    altitude returning to that of the switch at no more than the sink-rate limit
    (MPC_Z_VEL_MAX_DN, Q_WP_SPEED_DN: 1.5 m/s); the outcome computed (hover is judged against the path,
    whose hover climbs at V_h = 1 m/s: the altitude-holding baselines do not follow it)."""
    sc = load_scenario("B1", variant_values(label))
    res = simulate(sc, law=make_controller(sc))
    phases = [c.phase for c in res.outputs]
    assert phases[0] == "back_transition" and phases[-1] == "hover"
    switch = phases.index("hover")
    assert "back_transition" not in phases[switch:]
    altitude, climb = -res.record.state[:, 1], -res.record.state[:, 3]
    last = res.record.t >= sc.simulation.duration - 2.0
    error = np.abs(altitude[last] - altitude[switch])
    assert np.all(np.diff(error) <= 1e-9)          # back to the altitude of the switch
    assert np.max(np.abs(climb[last])) <= 1.5 + 0.05   # at most the sink-rate limit (1.5 m/s)
    metrics = scenario_metrics(res.record, sc)
    assert metrics["outcome"] in OUTCOMES and metrics["outcome"] != "fell"


@pytest.mark.parametrize("label", ["px4", "ardupilot"])
def test_m1_takes_off_cruises_and_is_commanded_back_at_the_mission_switch(label):
    """The whole flight: hover -> transition -> fixed_wing (the take-off), the
    back-transition commanded at the first step at or after t_S = t_N + cruise_time, then
    hover held to the end (no second front transition); the outcome computed."""
    sc = load_scenario("M1", variant_values(label))
    law = make_controller(sc)
    switch = sc.path.t_N + sc.path.cruise_time
    assert law.back_transition_start == switch and law.phase == "hover" and law.takes_off
    res = simulate(sc, law=law)
    phases = [c.phase for c in res.outputs]
    runs = [p for k, p in enumerate(phases) if k == 0 or p != phases[k - 1]]
    assert runs == ["transition", "fixed_wing", "back_transition", "hover"]
    k = phases.index("back_transition")
    assert res.record.t[k - 1] < switch <= res.record.t[k]
    assert res.outputs[k].details.event == "back-transition command"
    metrics = scenario_metrics(res.record, sc)
    assert metrics["outcome"] in OUTCOMES and metrics["outcome"] != "fell"


def test_b1_px4_through_the_graph_equals_offline(tmp_path):
    out = tmp_path / "summary.json"
    env = dict(os.environ)
    env.pop("ROS_DOMAIN_ID", None)
    proc = subprocess.run([str(executable("swqa_bringup", "swqa-run")), "B1", "--set",
                           "controller.law=px4", "--bag", "b", "--bags-dir", str(tmp_path),
                           "--json", str(out)],
                          capture_output=True, text=True, timeout=300, env=env)
    # a sound run exits with its outcome's code: 6 incomplete (runner.py)
    assert proc.returncode == 6 and "run OK" in proc.stdout, proc.stdout[-3000:] + proc.stderr[-3000:]
    summary = json.loads(out.read_text())
    sc = load_scenario("B1", {"controller.law": "px4"})
    offline = scenario_metrics(simulate(sc, law=make_controller(sc)).record, sc)
    assert offline["outcome"] == "incomplete"
    assert summary["metrics"].keys() == offline.keys()
    assert metric_differences(summary["metrics"], offline, 1e-9) == []
    assert summary["counts"]["/swqa/plant/state"] == sc.simulation.control_steps + 1
