"""The back-transition (docs/back-transition.md): its path's ends and rates, the trim at
its ends against the take-off's, the refusal of infeasible paths, the design and its
(IV.4) table, the hover criterion, the scenarios offline and through the graph, and the
generated blocks of docs/back-transition.md."""

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from metric_checks import metric_differences
from stored_flights import fly_again, row_differences, sample
from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.design.beard_jones import designed_poles
from swqa_core.design.controller_design import checked_intervals
from swqa_core.errors import DesignError
from swqa_core.paper_values import EIG_V5
from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate
from swqa_graph.processes import executable

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "back-transition.md"


@pytest.fixture(scope="module")
def b1():
    return load_scenario("B1")


@pytest.fixture(scope="module")
def b1_path(b1):
    return b1.reference_path()


# -- the path ---------------------------------------------------------------------------
def test_the_path_starts_level_and_ends_in_hover_with_zero_rates(b1, b1_path):
    c = b1.path
    assert (c.kind, c.t_N, c.VN, c.V_h, c.gamma_end) == ("back_transition", 10.0, 15.0, 1.0,
                                                         90.0)
    v, dv, g, dg, _ = b1_path.shape(0.0)
    assert (v, dv, g, dg) == (15.0, 0.0, 0.0, 0.0)
    v, dv, g, dg, _ = b1_path.shape(c.t_N, hold=False)     # the formulas at t_N
    assert v == pytest.approx(1.0, abs=1e-14) and g == pytest.approx(math.pi / 2, abs=1e-15)
    assert abs(dv) < 1e-14 and abs(dg) < 1e-15
    assert b1_path.shape(c.t_N) == (1.0, 0.0, math.pi / 2, 0.0, 0.0)   # and held after
    # Halfway, by hand: the means of the ends and the cosine's largest rates.
    v, dv, g, dg, ddg = b1_path.shape(5.0)
    assert v == pytest.approx(8.0, rel=1e-15) and g == pytest.approx(math.pi / 4, rel=1e-15)
    assert dv == pytest.approx(-14.0 * math.pi / 20.0, rel=1e-15)
    assert dg == pytest.approx(math.pi * (math.pi / 2) / 20.0, rel=1e-15)
    assert abs(ddg) < 1e-15
    # The rates are the derivatives of the path (central differences).
    h = 1e-5
    for t in (0.7, 3.3, 8.9):
        up, down = b1_path.shape(t + h), b1_path.shape(t - h)
        assert (up[0] - down[0]) / (2 * h) == pytest.approx(b1_path.shape(t)[1], rel=1e-8)
        assert (up[2] - down[2]) / (2 * h) == pytest.approx(b1_path.shape(t)[3], rel=1e-8)
        assert (up[3] - down[3]) / (2 * h) == pytest.approx(b1_path.shape(t)[4], rel=1e-6)


def test_the_hover_after_the_path_climbs_at_v_h(b1_path):
    x0, z0 = b1_path.position(10.0)
    x1, z1 = b1_path.position(12.0)
    assert x1 - x0 == pytest.approx(0.0, abs=1e-12) and z0 - z1 == pytest.approx(2.0, rel=1e-12)
    s = b1_path.sample(12.0)
    assert s.speed == 1.0 and s.gamma == math.pi / 2 and s.Z_dot == pytest.approx(-1.0)


def test_the_partition_is_the_take_offs_mirrored(b1, b1_path):
    c = b1.path
    k = np.arange(c.N + 1)
    expected = c.t_N - c.t_N * ((c.N - k) / c.N) ** c.partition_exponent
    assert np.allclose(b1_path.partition, expected, rtol=0, atol=1e-12)
    assert b1_path.partition[0] == 0.0 and b1_path.partition[-1] == c.t_N
    assert list(checked_intervals(c)) == list(range(10))
    assert list(checked_intervals(load_scenario("S1").path)) == list(range(1, 11))


@pytest.mark.parametrize("trim", ["small_angle", "exact"])
def test_the_trim_at_the_ends_is_level_flight_and_hover(trim):
    """B1 at t = 0 is S1 at t_N (level flight), B1 at t_N is S1 at 0 (hover)."""
    back = load_scenario("B1", {"path.trim": trim}).reference_path()
    take = load_scenario("S1", {"path.trim": trim}).reference_path()
    for ours, theirs in ((back.sample(0.0), take.sample(5.0)),
                         (back.sample(10.0), take.sample(0.0))):
        for name in ("speed", "gamma", "alpha", "thrust", "theta", "lift", "drag",
                     "aero_moment"):
            assert getattr(ours, name) == pytest.approx(getattr(theirs, name), rel=1e-12,
                                                        abs=1e-12), name
    level = back.sample(0.0)
    assert 0.0 < level.alpha <= math.radians(10.0) and level.thrust > 0.0
    hover = back.sample(10.0)
    assert hover.thrust == pytest.approx(1.6 * 9.81, rel=1e-3)
    assert math.degrees(hover.theta) == pytest.approx(90.0, abs=0.2)


@pytest.mark.parametrize("overrides,quantity,when", [
    ({"path.t_N": 5.0}, "trim thrust F-bar = -0.003 N < 0", "t = 0.405 s"),
    ({"path.gamma_end": 0.0, "path.t_N": 30.0}, "trim alpha-bar = 90.04 deg beyond +-90 deg",
     "t = 20.955 s"),
    ({"path.gamma_end": 20.0, "path.t_N": 20.0, "path.trim": "exact"}, "trim alpha-bar = ",
     "beyond +-90 deg at t = 16.310 s")])
def test_an_infeasible_path_is_refused_naming_time_and_quantity(overrides, quantity, when):
    with pytest.raises(DesignError) as err:
        load_scenario("B1", overrides).reference_path()
    text = str(err.value)
    assert "\n" not in text and text.startswith("infeasible path: ")
    assert quantity in text and when in text


def test_a_refused_path_exits_with_2_before_flying():
    proc = subprocess.run([str(executable("swqa_core", "swqa-simulate")), "B1", "--set",
                           "path.t_N=5"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "trim thrust F-bar = -0.003 N < 0 at t = 0.405 s" in proc.stdout + proc.stderr


def test_the_take_off_is_unchanged_by_the_new_keys():
    s1 = load_scenario("S1")
    assert s1.path.kind == "takeoff" and s1.path.V_h == s1.path.V0
    assert s1.sources["path.V_h"] == "= path.V0"


# -- the design ---------------------------------------------------------------------------
def test_the_design_places_the_designed_poles(b1_path):
    b2 = load_scenario("B2")
    design = b2.controller_design(b2.reference_path())
    # F on the printed (V.2): the paper's (V.5), as the take-off's.
    eig = design.design.closed_loop_eigenvalues
    want = np.asarray(EIG_V5)[np.lexsort((np.imag(EIG_V5), np.real(EIG_V5)))]
    assert np.allclose(eig, want, atol=6e-3)
    take_off = load_scenario("S2").controller_design()
    assert np.array_equal(design.gain, take_off.gain)
    # The check's own LQ: eig(A_q0 - B F) as computed, A_q0 level flight = S2's A_q10.
    a0, f = design.check.abar, design.check.gain
    assert np.allclose(np.sort_complex(np.linalg.eigvals(a0 - design.check.b @ f)),
                       np.sort_complex(design.check.closed_loop_eigenvalues), atol=1e-9)
    assert np.allclose(a0, take_off.check.abar, atol=1e-12)
    # The filter: eig(A_kappa) at the designed poles.
    poles = designed_poles(4.25, 5.51, 6.0)
    assert np.allclose(np.sort(np.real(design.bj_filter.eigenvalues)),
                       np.sort(np.real(poles)), rtol=1e-5)


def test_the_iv4_check_of_b1_holds_on_every_flown_interval(b1, b1_path):
    design = b1.controller_design(b1_path)      # enforce: would raise if one failed
    margins = design.margins
    assert np.all(margins[:10] > 0.0)
    assert margins[9] == pytest.approx(0.0027, abs=1e-4)       # the binding one
    assert margins[10] < 0.0                                    # hover: reported only
    assert margins[0] == pytest.approx(1.0, abs=1e-12)          # A-bar itself
    # The exponent is the largest (to 1e-3) that keeps them positive.
    coarser = load_scenario("B1", {"path.partition_exponent": 0.208})
    with pytest.raises(DesignError, match=r"k=9 \(lambda_k\*="):
        coarser.controller_design()


# -- the outcome ---------------------------------------------------------------------------
def test_hover_is_judged_in_place_of_level(b1):
    m = scenario_metrics(simulate(b1).record, b1)
    assert m["outcome"] == "success" and m["criteria"] == ()
    assert math.isnan(m["level_margin"]) and math.isnan(m["time_to_level"])
    assert 8.0 < m["time_to_hover"] < 9.0 and m["hover_margin"] > 4.0
    s1 = load_scenario("S1")
    take_off = scenario_metrics(simulate(s1).record, s1)
    assert "hover_margin" not in take_off and take_off["level_margin"] > 0.0
    # Too tight a band, and hover is never reached: incomplete, by hover.
    tight = load_scenario("B1", {"outcome.hover_altitude_band": 0.01})
    m = scenario_metrics(simulate(tight).record, tight)
    assert m["outcome"] == "incomplete" and m["criteria"] == ("hover",)


def test_b2_real_is_s2_real_on_the_back_transition():
    b2_real, s2_real = load_scenario("B2_real").flat(), load_scenario("S2_real").flat()
    b1 = load_scenario("B1").flat()
    differ = {k for k in b2_real if b2_real[k] != s2_real[k]}
    assert differ == {"name", "description", "design.j", "simulation.duration",
                      "disturbance.t_N", *(k for k in b1 if k.startswith("path.")
                                           and b1[k] != s2_real[k])}
    assert all(b2_real[k] == b1[k] for k in differ if k.startswith(("path.", "design.")))


# -- a whole flight -------------------------------------------------------------------------
def test_the_mission_switches_from_take_off_to_back_transition_bumplessly():
    m1 = load_scenario("M1")
    path = m1.reference_path()
    switch = path.switch
    assert switch == 10.0 and path.end == 20.0
    before, after = path.sample(switch), path.sample(switch + 1e-9)
    for name in ("X", "Z", "X_dot", "Z_dot", "speed", "gamma", "alpha", "thrust", "theta",
                 "lift", "drag"):
        assert getattr(after, name) == pytest.approx(getattr(before, name), rel=1e-8,
                                                     abs=1e-7), name
    assert abs(after.moment - before.moment) < 5e-3       # I_y d2Gamma-bar/dt2 only
    assert abs(after.frame_angle - before.frame_angle) < math.radians(1.0)
    assert (before.interval, after.interval) == (9, 10)
    # Each phase is its own path: the take-off of S1, the back-transition of B1.
    s1, b1 = load_scenario("S1").reference_path(), load_scenario("B1").reference_path()
    assert path.sample(3.0).alpha == s1.sample(3.0).alpha
    assert path.sample(13.0).alpha == b1.sample(3.0).alpha
    assert path.sample(13.0).Z - path.sample(switch).Z == pytest.approx(
        b1.sample(3.0).Z, abs=1e-12)


def test_the_mission_checks_iv4_on_both_phases():
    assert load_scenario("M1").controller_design() is not None
    coarser = load_scenario("M1", {"path.back_partition_exponent": 0.208})
    with pytest.raises(DesignError, match=r"back_transition phase: stability condition "
                                          r"\(IV.4\) fails for k=9"):
        coarser.controller_design()


def test_the_mission_reaches_hover_after_its_back_transition():
    m1 = load_scenario("M1")
    m = scenario_metrics(simulate(m1).record, m1)
    assert m["outcome"] == "success"
    b1 = load_scenario("B1")
    alone = scenario_metrics(simulate(b1).record, b1)
    assert m["time_to_hover"] == pytest.approx(10.0 + alone["time_to_hover"], abs=0.1)


# -- through the graph -------------------------------------------------------------------
@pytest.mark.parametrize("name", ["B1", "B2", "M1"])
def test_graph_and_offline_fly_the_back_transition_alike(tmp_path, name):
    out = tmp_path / "summary.json"
    env = dict(os.environ)
    env.pop("ROS_DOMAIN_ID", None)
    proc = subprocess.run([str(executable("swqa_bringup", "swqa-run")), name, "--bag", "b",
                           "--bags-dir", str(tmp_path), "--json", str(out)],
                          capture_output=True, text=True, timeout=300, env=env)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    summary = json.loads(out.read_text())
    sc = load_scenario(name)
    offline = scenario_metrics(simulate(sc).record, sc)
    assert summary["metrics"].keys() == offline.keys()
    assert metric_differences(summary["metrics"], offline, 1e-9) == []
    assert summary["metrics"]["outcome"] == "success" and "outcome: success" in proc.stdout
    assert "time to hover" in proc.stdout and not summary["failures"]
    assert summary["counts"]["/swqa/plant/state"] == sc.simulation.control_steps + 1


# -- the generated blocks of docs/back-transition.md ---------------------------------------
def _stale(blocks):
    from swqa_core.analysis.docblocks import stale_blocks
    return stale_blocks(DOC, blocks)


def test_doc_path_partition_and_iv4_tables_are_current():
    from swqa_core.reports import back_transition as report
    blocks = {"bt_ends": report.ends_rows(), "bt_partition": report.partition_rows(),
              "bt_table1": report.table1_rows(),
              "bt_level_table": report.table1_rows(report.LEVEL)}
    assert _stale(blocks) == [], ("stale: run python -m swqa_core.reports.back_transition "
                                  "--update-doc docs/back-transition.md")


def test_doc_flights_are_current():
    from swqa_core.reports import back_transition as report
    blocks = {"bt_flights": report.flight_rows(), "bt_baselines": report.baseline_rows()}
    assert _stale(blocks) == [], ("stale: run python -m swqa_core.reports.back_transition "
                                  "--update-doc docs/back-transition.md")


STORED = ROOT / "docs" / "back-transition" / "campaigns"


def test_campaign_blocks_are_the_stored_tables():
    """The campaigns stored in docs/back-transition/campaigns are those this code flies
    (campaign.yaml, every flight there), and their blocks are what the tables give."""
    from swqa_core.campaign.results import holds_finished
    from swqa_core.reports import back_transition as report
    for law, spec in report.campaign_specs().items():
        assert holds_finished(STORED / law, spec), law
    assert _stale(report.campaign_blocks(STORED)) == [], (
        "stale: run make docs (python -m swqa_core.reports.back_transition "
        "--campaign-dir docs/back-transition/campaigns --update-doc ...)")


def test_stored_campaign_flights_are_their_offline_runs():
    """Of each law's stored campaign, flight 0 and the first flight of the other kind
    (failed or not), flown again alone offline: each metric to 1e-9, the outcome and the
    criteria exactly."""
    from swqa_core.campaign.results import CampaignDirectory
    from swqa_core.reports import back_transition as report
    designs, kinds = {}, []
    for law in report.campaign_specs():
        rows = CampaignDirectory(STORED / law).table().to_pylist()
        assert len(rows) == 200
        for row in sample(rows):
            sc, metrics = fly_again(STORED / law, row["flight"], designs)
            assert row["seed"] == sc.simulation.seed
            assert sc.controller.law == law
            assert row_differences(row, metrics) == [], (law, row["flight"])
            kinds.append(row["outcome"] == "success")
    assert True in kinds and False in kinds       # successes and failures were flown again


def test_doc_family_is_current():
    from swqa_core.reports import back_transition as report
    assert _stale({"bt_family": report.family_rows()}) == [], (
        "stale: run python -m swqa_core.reports.back_transition --update-doc "
        "docs/back-transition.md")


@pytest.mark.parametrize("folder,names", [("back-transition", ("B1", "B2", "B2_real")),
                                          ("mission", ("M1",))])
def test_doc_figures_are_of_todays_flights(folder, names):
    """docs/figures/<folder> (make figures: the flights through the graph, then
    swqa-report): the metrics swqa-report wrote beside the figures, from the bags the
    figures are drawn from, are today's offline flights' to 1e-9 (else run make figures),
    and the doc shows its figures."""
    stored = json.loads((ROOT / "docs" / "figures" / folder / "metrics.json").read_text())
    assert list(stored) == list(names)
    for name in names:
        sc = load_scenario(name)
        offline = scenario_metrics(simulate(sc).record, sc)
        assert metric_differences(stored[name], offline, 1e-9) == [], (
            f"docs/figures/{folder} is not of today's {name}: run make figures")
    for figure in ("fig2.png", "fig3.png"):
        assert (ROOT / "docs" / "figures" / folder / figure).is_file()
        assert f"figures/{folder}/{figure}" in DOC.read_text()
