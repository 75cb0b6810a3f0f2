"""swqa-compare: the table's metrics are those of the offline flights they come from, the
graph flies the same numbers, and docs/baselines.md is current."""

import json
import os
import re
import subprocess
from pathlib import Path

from metric_checks import metric_differences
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
