"""swqa-compare: the table's metrics are those of the offline flights they come from, the
graph flies the same numbers, and docs/baselines.md is current."""

import json
import os
import re
import subprocess
from pathlib import Path

from metric_checks import metric_differences
from stored_flights import fly_again, row_differences, sample
from swqa_core.analysis.comparison import blocks, compare, comparison_figure, sensitivity
from swqa_core.analysis.outcome import JUDGING_HORIZON
from swqa_core.analysis.docblocks import stale_blocks
from swqa_core.analysis.transition import transition_metrics
from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate
from swqa_graph.processes import executable

ROOT = Path(__file__).resolve().parents[1]


def _compare(tmp_path, *args):
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    return subprocess.run([str(executable("swqa_bringup", "swqa-compare")), "--out",
                           str(tmp_path), *args], capture_output=True, text=True,
                          timeout=600, env=env)


def test_table_metrics_are_the_offline_flights(tmp_path):
    proc = _compare(tmp_path, "--laws", "lq", "px4", "--scenarios", "S1", "S2_gust")
    assert proc.returncode == 0, proc.stderr
    table = json.loads((tmp_path / "comparison.json").read_text())
    assert sorted(table) == ["S1/lq", "S1/px4", "S2_gust/lq", "S2_gust/px4"]
    for key, metrics in table.items():
        name, law = key.split("/")
        sc = load_scenario(name, overrides={"controller.law": law,
                                            "simulation.duration": JUDGING_HORIZON})
        expected = transition_metrics(simulate(sc).record, sc)
        assert metric_differences(metrics, expected, 1e-12) == [], key
        assert re.search(rf"\| {name} +\| {law} +\| {expected['outcome']} +\|", proc.stdout)
    for name in ("S1", "S2_gust"):
        png = tmp_path / f"compare_{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| S1       | px4" in proc.stdout


def test_the_figure_draws_each_laws_flight():
    """Each panel of a comparison figure holds each law's own series, labelled with its
    outcome, and the dot of level flight where the flight reached it."""
    import numpy as np
    results = compare(("lq", "trim"), ("S1",))
    fig = comparison_figure(results, "S1")
    position, airspeed, alpha, thrust = fig.axes
    for law in ("lq", "trim"):
        _, res, m = results[(law, "S1")]
        r = res.record
        label = f"{law}: {m['outcome']}"
        lines = {panel: next(li for li in panel.get_lines() if li.get_label() == label)
                 for panel in fig.axes}
        assert np.array_equal(lines[position].get_ydata(), -r.state[:, 1])
        assert np.array_equal(lines[airspeed].get_ydata(), np.hypot(r.state[:, 2], r.state[:, 3]))
        assert np.array_equal(lines[alpha].get_ydata(), np.degrees(r.alpha))
        assert np.array_equal(lines[thrust].get_ydata(), r.thrust)
    dots = [li for li in position.get_lines() if li.get_marker() == "o"]
    assert len(dots) == 1                          # lq reached level flight, trim did not
    assert results[("trim", "S1")][2]["outcome"] == "fell"


def test_graph_flies_the_offline_numbers(tmp_path):
    proc = _compare(tmp_path, "--laws", "ardupilot", "--scenarios", "S1", "--graph")
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    diffs = json.loads((tmp_path / "graph_vs_offline.json").read_text())
    assert list(diffs) == ["S1/ardupilot"] and diffs["S1/ardupilot"] <= 1e-9


def test_baselines_doc_is_current():
    stale = stale_blocks(ROOT / "docs" / "baselines.md", blocks(compare(), sensitivity()))
    assert not stale, f"docs/baselines.md blocks {stale} are stale: run make docs"


# -- over campaigns: docs/baselines/campaigns, flown by swqa-compare --campaign ----------
CAMPAIGNS = ROOT / "docs" / "baselines" / "campaigns"


def test_campaign_blocks_are_the_stored_tables():
    from swqa_core.reports.campaign_comparison import comparison_blocks
    stale = stale_blocks(ROOT / "docs" / "baselines.md", comparison_blocks(CAMPAIGNS))
    assert not stale, (f"docs/baselines.md blocks {stale} are not what the tables of "
                       f"{CAMPAIGNS} give: run make baselines-campaigns")


def _stored_rows(scenario, law):
    from swqa_core.reports.campaign_comparison import campaign_directory
    from swqa_core.campaign.results import CampaignDirectory
    directory = campaign_directory(CAMPAIGNS, scenario, law)
    return directory, CampaignDirectory(directory).table().to_pylist()


def test_stored_campaign_flights_are_their_offline_runs():
    """A sample of the stored flights flown again alone, offline: of every law on every
    scenario the first flight and the first one of the other kind (failed or not; on
    S2_real each law has both), each metric to 1e-9 (relative to max(1, |value|)), the
    outcome and the criteria exactly."""
    from swqa_core.reports.campaign_comparison import LAWS, SCENARIOS
    designs, checked = {}, []
    for scenario in SCENARIOS:
        for law in LAWS:
            directory, rows = _stored_rows(scenario, law)
            for row in sample(rows):
                k = row["flight"]
                sc, metrics = fly_again(directory, k, designs)
                assert row["seed"] == sc.simulation.seed
                assert row_differences(row, metrics) == [], (scenario, law, k)
                checked.append((scenario, law, k, row["outcome"]))
    assert sum(s == "S2_real" for s, *_ in checked) == 2 * len(LAWS)   # a failure of each
    print(f"{len(checked)} stored flights flown again: {checked}")


def test_every_law_flies_the_same_flights():
    """The campaigns of one scenario differ only by the law's overrides: the same vary,
    seed and flights, so the same draws and flight seeds (the stored tables are checked
    pairwise by load_results)."""
    from swqa_core.reports.campaign_comparison import (CAMPAIGNS as CASES, LAWS,
                                                        SCENARIOS, campaign_directory,
                                                        campaign_spec, load_results)
    from swqa_core.campaign.results import CampaignDirectory
    from swqa_core.campaign.sampling import plan_flights
    from swqa_core.control.factory import variant_values
    values = {}
    for scenario in SCENARIOS:
        specs = {law: campaign_spec(scenario, law) for law in LAWS}
        for law, spec in specs.items():
            assert spec.vary == specs["lq"].vary and spec.seed == specs["lq"].seed
            assert spec.overrides == {"simulation.duration": CASES[scenario][1],
                                      **variant_values(law)}
            stored, _, _ = CampaignDirectory(campaign_directory(CAMPAIGNS, scenario,
                                                                law)).open()
            assert stored.to_mapping() == spec.to_mapping(), (scenario, law)
            plan = plan_flights(spec, spec.base_scenario().flat())
            drawn = {k: list(v) for k, v in plan.values(range(20)).items()}
            values.setdefault(CASES[scenario][0], drawn)
            assert drawn == values[CASES[scenario][0]], (scenario, law)
    assert CASES["S2_real_15s"] == ("S2_real", 15.0) and CASES["S2_real"][1] == JUDGING_HORIZON
    results = load_results(CAMPAIGNS)
    assert {len(r["flight"]) for r in results.values()} == {200}
    import numpy as np
    assert np.array_equal(results[("S2_real", "px4")]["seed"],
                          results[("S2_real_15s", "px4")]["seed"])


def test_mcnemar_exact_and_the_paired_counts():
    import numpy as np
    from swqa_core.reports.campaign_comparison import mcnemar, paired
    assert mcnemar(0, 0) == 1.0
    assert abs(mcnemar(0, 5) - 2 / 32) < 1e-15            # 2 P(X = 0), X ~ B(5, 1/2)
    assert abs(mcnemar(9, 1) - 2 * 11 / 1024) < 1e-15      # 2 P(X <= 1), X ~ B(10, 1/2)
    lq = {"outcome": np.array(["success", "success", "fell", "incomplete", "refused"],
                              dtype=object)}
    other = {"outcome": np.array(["success", "fell", "success", "incomplete", "success"],
                                 dtype=object)}
    d = paired(lq, other)
    assert (d["n"], d["reference"], d["other"], d["saved"], d["lost"]) == (4, 2, 2, 1, 1)
    assert d["difference"] == 0.0 and d["p"] == 1.0


def test_compare_campaign_command_flies_paired_campaigns(tmp_path):
    """swqa-compare --campaign on two flights: the result directories (campaign.yaml and
    the chunk table only), the blocks printed, flown again: nothing to fly."""
    proc = _compare(tmp_path, "--campaign", "--laws", "lq", "px4", "--scenarios",
                    "S2_real", "--flights", "2", "--processes", "1", "--campaign-dir",
                    str(tmp_path / "c"))
    assert proc.returncode == 0, proc.stderr
    for law in ("lq", "px4"):
        files = sorted(p.relative_to(tmp_path / "c" / "S2_real" / law).as_posix()
                       for p in (tmp_path / "c" / "S2_real" / law).rglob("*") if p.is_file())
        assert files == ["campaign.yaml", "chunks/0000000000-0000000002.parquet"]
    assert "## campaign_paired" in proc.stdout and "| S2_real  | px4 " in proc.stdout
    assert json.loads((tmp_path / "c" / "flying.json").read_text())["flights"] == 2
    again = _compare(tmp_path, "--campaign", "--laws", "lq", "px4", "--scenarios",
                     "S2_real", "--flights", "2", "--processes", "1", "--campaign-dir",
                     str(tmp_path / "c"))
    assert again.returncode == 0 and "on disk" in again.stdout
