"""The outcome of a flight (swqa_core.analysis.outcome, docs/outcomes.md) on hand-made
trajectories: one per class, and each criterion just inside and just outside its limit.
Each trajectory is built here from its own formula, not from the code under test."""

import math

import numpy as np
import pytest

from swqa_core.analysis.outcome import (OutcomeConfig, TrackingCriterion, classify,
                                        outcome_metrics, tracking_metrics)

DT = 0.005
T = np.arange(0.0, 10.0 + DT / 2, DT)          # 10 s at 200 Hz, 2001 samples
VN = 15.0
ALPHA0 = 12.0                                   # [deg] aero.alpha0
CFG = OutcomeConfig()


def level_flight(t=T, climb_to=10.0):
    """A take-off that levels off: (state, alpha, airspeed). From hover (Theta = 90 deg,
    1 m/s up) to level flight at 15 m/s and alpha = 3 deg by t = 5 s, along the paper's
    cosine blend; the altitude climbs to ``climb_to`` m and stays. No wind."""
    s = np.clip(t / 5.0, 0.0, 1.0)
    blend = (1 - np.cos(np.pi * s)) / 2
    speed = 1.0 + 14.0 * blend
    gamma = np.pi / 2 * (1 - blend)
    alpha = np.radians(3.0) * blend
    x_dot, z_dot = speed * np.cos(gamma), -speed * np.sin(gamma)
    h = climb_to * blend
    theta = gamma + alpha
    state = np.stack([np.cumsum(x_dot) * DT, -h, x_dot, z_dot, theta,
                      np.gradient(theta, t)], axis=-1)
    return state, alpha, speed


def judge(state, alpha, airspeed, config=CFG, t=T):
    m = outcome_metrics(t, state, alpha, airspeed, ALPHA0, VN, config)
    return m, classify(m)


def test_a_take_off_that_levels_off_succeeds():
    m, (outcome, broken) = judge(*level_flight())
    assert outcome == "success" and broken == ()
    # level flight from 5 s on: Gamma <= 5 deg from 1 - cos(pi s) >= 2 (1 - 5/90), i.e.
    # s = acos(-0.888889)/pi = 0.846, t = 4.230 s, plus the 0.5 s trailing mean's lag.
    assert 4.23 < m["time_to_level"] < 4.75
    assert m["level_margin"] == pytest.approx(10.0 - CFG.level_dwell - m["time_to_level"])
    assert m["altitude_loss_margin"] == pytest.approx(CFG.altitude_loss_max)
    assert math.isnan(m["ground_margin"]) and math.isnan(m["diverged_at"])


def test_a_px4_climb_rate_decay_loses_no_altitude_and_is_not_a_fall():
    """PX4's front transition lets the climb-rate setpoint decay to 0 (tau = 2 s) and
    follows no climbing path: the altitude ends 2 m up, far below any path, never below
    the start."""
    state, alpha, speed = level_flight(climb_to=0.0)
    climb = 1.0 * np.exp(-T / 2.0)                 # [m/s] the decaying climb rate
    h = 2.0 * (1 - np.exp(-T / 2.0))               # its integral
    state[:, 1], state[:, 3] = -h, -climb
    m, (outcome, broken) = judge(state, alpha, speed)
    assert "altitude_loss" not in broken and outcome != "fell"
    assert m["altitude_loss_margin"] == pytest.approx(CFG.altitude_loss_max)
    path = -level_flight()[0][:, 1]                # the 10 m climb it does not follow
    tracked = tracking_metrics(T, state, path, TrackingCriterion())
    assert not tracked["tracking_ok"] and tracked["tracking_altitude_margin"] < -7.0


def test_a_turbulent_sink_of_1_m_s_for_0_2_s_above_the_start_is_not_a_fall():
    state, alpha, speed = level_flight()
    dip = (T >= 6.0) & (T < 6.2)
    sink = np.where(dip, 1.0, 0.0)                 # [m/s] down for 0.2 s
    state[:, 3] += sink
    state[:, 1] += np.cumsum(sink) * DT            # 0.2 m lower from 6.2 s on
    m, (outcome, broken) = judge(state, alpha, speed)
    assert outcome == "success", broken
    tracked = tracking_metrics(T, state, -level_flight()[0][:, 1], TrackingCriterion())
    assert tracked["tracking_sink_rate_margin"] == pytest.approx(-0.5)   # 1 m/s vs 0.5
    assert tracked["tracking_sink_rate_at"] == pytest.approx(6.0)


@pytest.mark.parametrize("loss, outcome", [(0.99, "success"), (1.01, "fell")])
def test_altitude_loss_boundary(loss, outcome):
    state, alpha, speed = level_flight(climb_to=0.0)
    drop = np.where(T > 7.0, loss, loss * np.clip((T - 6.0), 0, 1))     # sinks 6-7 s
    state[:, 1] += drop
    m, (got, broken) = judge(state, alpha, speed)
    assert got == outcome
    assert m["altitude_loss_margin"] == pytest.approx(1.0 - loss)
    if outcome == "fell":
        assert broken[0] == "altitude_loss"
        assert m["altitude_loss_at"] == pytest.approx(6.0 + 1.0 / loss, abs=DT)


@pytest.mark.parametrize("height, outcome", [(2.01, "success"), (1.99, "fell")])
def test_ground_boundary(height, outcome):
    """With a start height above ground, sinking 1.0 m... is a fall only once the ground
    is reached (here with altitude_loss_max raised so that only the ground decides)."""
    config = OutcomeConfig(start_height=height, altitude_loss_max=5.0)
    state, alpha, speed = level_flight(climb_to=0.0)
    state[:, 1] += np.where(T > 6.0, 2.0, 0.0)
    m, (got, broken) = judge(state, alpha, speed, config)
    assert got == outcome and m["ground_margin"] == pytest.approx(height - 2.0)
    assert ("ground" in broken) == (outcome == "fell")


@pytest.mark.parametrize("peak, outcome", [(359.0, "success"), (361.0, "lost_control")])
def test_pitch_rate_boundary(peak, outcome):
    state, alpha, speed = level_flight()
    state[:, 5] += np.radians(peak) * np.exp(-((T - 7.0) / 0.01) ** 2)   # a rate spike
    m, (got, broken) = judge(state, alpha, speed)
    assert got == outcome
    assert m["pitch_rate_margin"] == pytest.approx(360.0 - peak, abs=1e-6)
    assert ("pitch_rate" in broken) == (outcome == "lost_control")


@pytest.mark.parametrize("theta, outcome", [(134.0, "success"), (136.0, "lost_control"),
                                            (-44.0, "success"), (-46.0, "lost_control")])
def test_pitch_attitude_boundary(theta, outcome):
    state, alpha, speed = level_flight()
    state[:, 4] = np.where(T < 0.5, np.radians(theta), state[:, 4])
    m, (got, broken) = judge(state, alpha, speed)
    assert got == outcome
    assert m["pitch_attitude_margin"] == pytest.approx(1.0 if outcome == "success" else -1.0)
    if outcome != "success":
        assert m["pitch_attitude_at"] == 0.0


@pytest.mark.parametrize("lasting, outcome", [(0.49, "success"), (0.51, "lost_control")])
def test_stall_boundary_above_the_hover_range(lasting, outcome):
    """alpha 20 deg at 15 m/s for ``lasting`` s: a stall in level flight."""
    state, alpha, speed = level_flight()
    stalled = (T >= 7.0) & (T < 7.0 + lasting - 1e-9)
    alpha = np.where(stalled, np.radians(20.0), alpha)
    m, (got, broken) = judge(state, alpha, speed)
    assert got == outcome
    assert m["stall_margin"] == pytest.approx(0.5 - round(lasting / DT) * DT)
    if outcome == "lost_control":
        assert broken == ("stall",)
        assert m["stall_at"] == pytest.approx(7.0 + 0.505)       # the period that passes it


def test_a_long_stall_in_the_hover_range_is_no_loss_of_control():
    """alpha at 60 deg for 2 s at 3 m/s (the rotors carry the aircraft) does not count."""
    state, alpha, speed = level_flight()
    slow = T < 2.0
    alpha = np.where(slow, np.radians(60.0), alpha)
    speed = np.where(slow, 3.0, speed)
    m, (got, _) = judge(state, alpha, speed)
    assert got == "success" and m["stall_margin"] == pytest.approx(CFG.stall_time_max)


def _short_flight(end):
    t = T[T <= end + 1e-9]
    state, alpha, speed = level_flight(t)
    return judge(state, alpha, speed, t=t)


def test_level_boundary_a_flight_that_ends_just_after_the_dwell():
    """Level flight held from time_to_level on: a flight ending one sample after
    time_to_level + dwell succeeds, one ending a sample before that is incomplete."""
    m10, _ = _short_flight(10.0)
    reached = m10["time_to_level"]
    inside, (got_in, _) = _short_flight(reached + CFG.level_dwell + DT)
    outside, (got_out, broken) = _short_flight(reached + CFG.level_dwell - DT)
    assert got_in == "success" and inside["level_margin"] == pytest.approx(DT)
    assert got_out == "incomplete" and broken == ("level",)
    assert outside["level_margin"] == pytest.approx(-DT) and \
        math.isnan(outside["time_to_level"])


def test_an_aircraft_that_never_speeds_up_is_incomplete():
    state, alpha, speed = level_flight()
    speed = np.minimum(speed, 11.0)                 # more than 3 m/s short of V_N
    m, (got, broken) = judge(state, alpha, speed)
    assert got == "incomplete" and broken == ("level",)
    assert math.isnan(m["time_to_level"]) and m["level_margin"] == -CFG.level_dwell
    assert m["level_at"] == pytest.approx(10.0 - CFG.level_dwell)


def test_a_negative_alpha_in_level_flight_is_not_level():
    """The paper's condition 0 < alpha: level flight with alpha -1 deg never counts."""
    state, alpha, speed = level_flight()
    alpha = np.where(T > 3.0, np.radians(-1.0), alpha)
    _, (got, _) = judge(state, alpha, speed)
    assert got == "incomplete"


def test_the_worst_class_wins_and_every_broken_criterion_is_listed():
    state, alpha, speed = level_flight(climb_to=0.0)
    state[:, 1] += np.where(T > 6.0, 3.0, 0.0)               # falls 3 m
    state[:, 5] += np.radians(500.0) * (np.abs(T - 6.5) < DT / 2)   # and tumbles
    speed = np.minimum(speed, 11.0)                           # and never levels off
    m, (got, broken) = judge(state, alpha, speed)
    assert got == "fell" and broken == ("altitude_loss", "pitch_rate", "level")


def test_a_diverged_flight_lost_control():
    state, alpha, speed = level_flight()
    state[1500:, :] = np.nan
    m, (got, broken) = judge(state, alpha, speed)
    assert got == "lost_control" and broken == ("diverged",)
    assert m["diverged_at"] == pytest.approx(T[1500])


def test_flights_at_once_equal_each_flight_alone():
    """F flights stacked (the flight first) give each flight's own margins."""
    a = level_flight()
    b = level_flight(climb_to=0.0)
    b[0][:, 1] += np.where(T > 6.0, 2.0, 0.0)
    stacked = [np.stack([x, y]) for x, y in zip(a, b)]
    both = outcome_metrics(T, *stacked, ALPHA0, VN, CFG)
    for k, one in enumerate((a, b)):
        alone = outcome_metrics(T, *one, ALPHA0, VN, CFG)
        for key, value in alone.items():
            assert np.array_equal(both[key][k], value, equal_nan=True), key
    assert [classify(both, k)[0] for k in range(2)] == ["success", "fell"]


def test_outcomes_doc_is_current(example_campaigns, tmp_path):
    from pathlib import Path
    from swqa_core.analysis.docblocks import stale_blocks
    from swqa_core.reports.outcomes import blocks, run_variants
    doc = Path(__file__).resolve().parents[1] / "docs" / "outcomes.md"
    stale = stale_blocks(doc, blocks(example_campaigns, run_variants(tmp_path)))
    assert not stale, (f"docs/outcomes.md blocks {stale} are stale: run python -m "
                       f"swqa_core.reports.outcomes --update-doc docs/outcomes.md")
