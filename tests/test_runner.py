"""swqa-run flies a scenario through the graph; its summary equals the offline metrics."""

import json
import subprocess

import pytest

from swqa_core.analysis.metrics import flight_metrics
from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate
from swqa_graph.processes import executable


def run(tmp_path, *args):
    out = tmp_path / "summary.json"
    proc = subprocess.run([str(executable("swqa_bringup", "swqa-run")), *args,
                           "--bags-dir", str(tmp_path), "--json", str(out)],
                          capture_output=True, text=True, timeout=300)
    return proc, (json.loads(out.read_text()) if out.exists() else None)


@pytest.mark.parametrize("scenario", ["S1", "S2"])
def test_runner_summary_equals_offline(tmp_path, scenario):
    proc, summary = run(tmp_path, scenario, "--bag", "flight")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    sc = load_scenario(scenario)
    model = sc.model()
    offline = flight_metrics(simulate(sc, model=model).record, model, sc.path.t_N, sc.no_fall)
    assert summary["metrics"].keys() == offline.keys()
    for key, value in offline.items():
        assert summary["metrics"][key] == pytest.approx(value, rel=1e-12, abs=1e-12), key
    steps = sc.simulation.control_steps
    assert all(count == steps + 1 for count in summary["counts"].values()), summary["counts"]
    assert summary["recorder"]["lost"] == 0 and not summary["failures"]
    assert "IAE of y" in proc.stdout and "OK" in proc.stdout
    assert ("0.03144" in proc.stdout) == (scenario == "S1")   # the paper's Table II beside ours
    assert (tmp_path / "flight" / "metadata.yaml").exists()


def test_runner_fails_on_a_fall(tmp_path):
    """A disturbance far beyond the design pulls the aircraft down: exit 1 with the reason."""
    proc, summary = run(tmp_path, "S3", "--bag", "fall", "--set",
                        "disturbance.amplitude=[0.0, 12.0]")
    assert proc.returncode == 1
    assert "fell" in proc.stderr and summary["metrics"]["no_fall"] is False


def test_runner_rejects_bad_arguments(tmp_path):
    proc, _ = run(tmp_path, "S1", "--set", "path.t_N=-1")
    assert proc.returncode == 2 and "path.t_N" in proc.stderr


def test_realtime_run_reports_late_commands(tmp_path):
    proc, summary = run(tmp_path, "S2", "--bag", "rt", "--realtime")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    plant = summary["plant"]
    assert plant["periods"] == 1000 and "late" in plant
    assert 4.5 <= plant["wall_time"] <= 7.5
    assert 0.004 <= plant["period_p50"] <= 0.006
    assert "late / rejected commands" in proc.stdout


def test_runner_flies_a_swapped_controller(tmp_path):
    """--controller runs another executable in the controller's place: the open-loop trim
    controller, started through a wrapper script of the user's, flies what the offline
    simulator flies with F = 0 and no filter, and falls."""
    import os
    import numpy as np
    wrapper = tmp_path / "my_controller"
    wrapper.write_text("#!/bin/sh\nexec " + str(executable("swqa_controller", "trim_controller"))
                       + ' "$@"\n')
    os.chmod(wrapper, 0o755)
    proc, summary = run(tmp_path, "S1", "--bag", "open_loop", "--controller", str(wrapper))
    assert proc.returncode == 1 and "fell" in proc.stderr, proc.stdout[-2000:]

    sc = load_scenario("S1")
    model = sc.model()
    path = sc.reference_path(model)
    design = sc.controller_design(path)

    class OpenLoop:                   # the design with F = 0 (the filter is off in S1)
        def control_law(self, period):
            law = design.control_law(period)
            law.gain = np.zeros((2, 6))
            return law

    offline = flight_metrics(simulate(sc, OpenLoop(), path, model).record, model,
                             sc.path.t_N, sc.no_fall)
    for key, value in offline.items():
        assert summary["metrics"][key] == pytest.approx(value, rel=1e-12, abs=1e-12), key
    assert summary["plant"]["rejected"] == 0
    assert summary["counts"] == {t: 1001 for t in ("/swqa/reference", "/swqa/plant/state",
                                                   "/swqa/controller/command", "/clock")}


def test_runner_rejects_an_unknown_controller(tmp_path):
    proc, _ = run(tmp_path, "S1", "--controller", "swqa_controller:no_such_node")
    assert proc.returncode == 2 and "no_such_node" in proc.stderr
