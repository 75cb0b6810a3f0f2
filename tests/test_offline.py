"""Offline closed loop of the paper's scenarios."""

import numpy as np
import pytest

from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate


@pytest.fixture(scope="module")
def runs():
    out = {}
    for name in ("S1", "S2", "S3"):
        sc = load_scenario(name)
        res = simulate(sc)
        out[name] = (sc, res, scenario_metrics(res.record, sc))
    return out


def test_s1_flies_the_take_off(runs):
    _, res, m = runs["S1"]
    assert m["outcome"] == "success" and m["criteria"] == () and m["tracking_ok"]
    assert abs(m["alpha_min_after_0_5s_deg"]) <= 10 and abs(m["alpha_max_after_0_5s_deg"]) <= 10
    assert 0 < m["alpha_min_after_0_5s_deg"]   # a positive angle of attack, as asked
    assert abs(m["final_speed"] - 15.0) <= 0.1
    assert abs(m["final_gamma_deg"]) <= 0.5
    assert m["max_thrust_over_weight"] < 1.4   # "under 40 % above the weight"


def test_metrics_by_hand(runs):
    sc, res, m = runs["S1"]
    y, dy = res.record.output()
    t = res.record.t
    iae = sum(0.5 * (np.linalg.norm(y[i]) + np.linalg.norm(y[i + 1])) * (t[i + 1] - t[i])
              for i in range(len(t) - 1)) / 5.0
    assert m["iae_y"] == pytest.approx(iae, rel=1e-12)
    assert m["final_speed"] == pytest.approx(np.hypot(*res.record.state[-1, 2:4]))


@pytest.mark.parametrize("name", ["S1", "S2", "S3"])
def test_the_paper_scenarios_succeed(runs, name):
    """Level flight is reached, and held, inside the paper's 5 s (docs/outcomes.md)."""
    m = runs[name][2]
    assert m["outcome"] == "success", m["criteria"]
    assert 4.0 < m["time_to_level"] < 5.0 - runs[name][0].outcome.level_dwell


def test_iae_integrates_over_the_path_only(runs):
    """Flown on past t_N with the reference held level, IAE (V.7) stays bit for bit."""
    sc, _, m = runs["S2"]
    longer = sc.with_values({"simulation.duration": 10.0})
    again = scenario_metrics(simulate(longer).record, longer)
    for key in ("iae_y", "iae_dy", "iae_y_l1", "iae_dy_l1"):
        assert again[key] == m[key]
    assert again["outcome"] == "success" and again["level_margin"] > m["level_margin"]


def test_disturbance_raises_the_error(runs):
    assert runs["S2"][2]["iae_y"] > 5 * runs["S1"][2]["iae_y"]
    assert runs["S3"][2]["iae_y"] > 5 * runs["S1"][2]["iae_y"]


def test_deterministic(runs):
    sc, res, _ = runs["S2"]
    again = simulate(sc)
    assert np.array_equal(again.record.state, res.record.state)
    assert np.array_equal(again.record.thrust, res.record.thrust)


def test_actuator_limits_clip_and_report():
    sc = load_scenario("S2", {"actuators.thrust_min": 0.0, "actuators.thrust_max": 22.0})
    res = simulate(sc)
    applied = res.record.thrust[:-1]
    assert applied.min() >= 0.0 and applied.max() <= 22.0
    assert res.clipped.any()


def test_frame_switch_rotate_option_changes_only_the_filter():
    keep = simulate(load_scenario("S2"))
    rot = simulate(load_scenario("S2", {"filter.frame_switch": "rotate"}))
    k1 = int(np.searchsorted(keep.record.t, 2.8269))
    assert np.array_equal(keep.record.state[:k1 + 1], rot.record.state[:k1 + 1])
    assert not np.array_equal(keep.record.state[-1], rot.record.state[-1])
