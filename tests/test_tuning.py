"""Robust design (docs/tuning.md): the tuning file's checks, the score, McNemar's test, a
small tuning in this process, on worker processes and stopped and run again, refused
candidates scored, the tuned scenario file flown by the tools, and the shipped example's
record against docs/tuning.md."""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from swqa_core.errors import ParameterError
from swqa_core.scenario import load_scenario
from swqa_core.tuning.evaluate import score
from swqa_core.tuning.paired import mcnemar_exact, paired_metric, paired_outcomes
from swqa_core.tuning.spec import SearchKey, load_tuning, tuning_from_mapping
from swqa_core.tuning.store import TuningDirectory, read_csv

ROOT = Path(__file__).resolve().parents[1]
# A small tuning: S2 for 1 s (every flight is judged incomplete: too short to reach level
# flight, so the secondary alone ranks the candidates), 6 training flights, 2 generations
# of 4; path.N below design.j = 10 refuses the design, and so does (IV.4) for some N above.
TINY = {"name": "tiny", "base": "S2", "overrides": {"simulation.duration": 1.0},
        "vary": {"aircraft.mass": {"uniform": [-0.1, 0.1], "relative": True}},
        "training": {"flights": 6, "seed": 3, "chunk": 4},
        "validation": {"flights": 8, "seed": 4},
        "search": {"design.R[0]": {"bounds": [0.01, 0.5], "log": True},
                   "filter.rho_x": {"bounds": [2.0, 8.0]},
                   "path.N": {"bounds": [8, 12]}},
        "objective": {"secondary": {"metric": "iae_y", "goal": "min"}},
        "optimiser": {"seed": 2, "popsize": 4},
        "budget": {"evaluations": 8}, "sensitivity": {"step": 0.2}}


def _spec(**changes):
    return tuning_from_mapping({**TINY, **changes})


def _record(directory):
    """The record's tables, for exact comparison (NaN as None)."""
    out = {}
    for name in ("candidates.csv", "training.csv", "validation.csv"):
        text = Path(directory, name).read_text()
        out[name] = text
    return out


# -- the file's checks --------------------------------------------------------------------
@pytest.mark.parametrize("changes, message", [
    ({"search": {"aircraft.mass": {"bounds": [1, 2]}}}, "not a design key"),
    ({"search": {"design.Q0": {"bounds": [0.1, 10]}}}, r"design.Q0 is a vector: search its"),
    ({"search": {"design.Q0[6]": {"bounds": [0.1, 10]}}}, "has no element 6"),
    ({"search": {"design.abar": {"bounds": [0, 1]}}}, "not a number"),
    ({"search": {"filter.rho_x": {"bounds": [5.0, 9.0]}}}, "base's value 4.25 lies outside"),
    ({"search": {"filter.rho_x": {"bounds": [-1.0, 9.0]}}}, "filter.rho_x = -1.0.*> 0"),
    ({"search": {"filter.rho_x": {"bounds": [0.0, 9.0], "log": True}}}, "log bounds"),
    ({"search": {"filter.rho_x": {"bounds": [9.0, 2.0]}}}, "lo must be below hi"),
    ({"search": {"path.N": {"bounds": [8.5, 12]}}}, "must be a finite integer"),
    ({"search": {"filter.rho_x": {"bound": [2.0, 9.0]}}}, "unknown field bound"),
    ({"search": {"design.Q0[0]": {"bounds": [0.1, 10]}, "aircraft.mass": {"bounds": [1, 2]}}},
     "not a design key"),
    ({"vary": {"filter.rho_x": {"uniform": [-0.1, 0.1], "relative": True}}}, "varied too"),
    ({"validation": {"flights": 8, "seed": 3}}, "validation.seed = training.seed"),
    ({"objective": {"secondary": {"metric": "iae"}}}, "not a metric"),
    ({"objective": {"secondary": {"metric": "iae_y", "goal": "least"}}}, "goal"),
    ({"optimiser": {"method": "nelder-mead"}}, "unknown; valid: cma"),
    ({"optimiser": {"sigma0": 2.0}}, "sigma0 = 2: must be in"),
    ({"budget": {}}, "give evaluations, wall_time or both"),
    ({"budget": {"evaluations": 3}}, "less than one generation"),
    ({"training": {"flights": 0, "seed": 3}}, "flights = 0"),
    ({"sensitivty": {"step": 0.2}}, "unknown field sensitivty"),
])
def test_a_bad_tuning_file_fails_at_once_naming_it(changes, message):
    with pytest.raises(ParameterError, match=message):
        _spec(**changes)


def test_the_shipped_tuning_file_loads():
    spec = load_tuning("S2_real")
    assert spec.dimensions == 12 and spec.population == 11
    assert spec.validation.total >= 1000 and spec.training.seed != spec.validation.seed
    # the search starts at the paper's design: its values map back from their coordinates
    flat = spec.base_scenario().flat()
    values = spec.values(spec.start(flat), flat)
    assert values["design.Q0"] == list(flat["design.Q0"])
    assert values["filter.rho_x"] == pytest.approx(4.25, rel=1e-6)


def test_search_keys_map_the_unit_interval():
    linear = SearchKey("path.t_N", 3.0, 8.0)
    assert (linear.value(0.0), linear.value(0.5), linear.value(1.0)) == (3.0, 5.5, 8.0)
    assert linear.value(1.7) == 8.0 and linear.unit(5.5) == 0.5
    log = SearchKey("filter.rho_x", 1.0, 100.0, log=True)
    assert log.value(0.5) == pytest.approx(10.0) and log.unit(10.0) == pytest.approx(0.5)
    assert log.value(0.123456789) == float(f"{100 ** 0.123456789:.6g}")    # 6 digits
    integer = SearchKey("path.N", 8, 12, integer=True)
    assert [integer.value(u) for u in (0.0, 0.1, 0.13, 0.5, 1.0)] == [8, 8, 9, 10, 12]


# -- the score and the paired statistics --------------------------------------------------
def test_score_ranks_successes_first_then_the_secondary_then_refusals():
    three = score(["success"] * 3 + ["fell"], [0.9, 0.9, 0.9, 5.0], "min", 0.1)
    two = score(["success"] * 2 + ["fell"] * 2, [0.1] * 4, "min", 0.1)
    three_better = score(["success"] * 3 + ["fell"], [0.1] * 4, "min", 0.1)
    assert (three.successes, three.flights, three.rate) == (3, 4, 0.75)
    assert three.secondary == pytest.approx(1.925)          # the mean over flown flights
    assert two.value < three.value < three_better.value      # one success outweighs all
    assert 0.5 <= two.value < 0.75 and three_better.value < 1.0
    high = score(["success"] * 4, [2.0] * 4, "max", 0.1)
    low = score(["success"] * 4, [1.0] * 4, "max", 0.1)
    assert high.value > low.value                            # goal max
    refused = ["refused"] * 4
    near = score(refused, [math.nan] * 4, "min", -0.01)
    far = score(refused, [math.nan] * 4, "min", -0.5)
    other = score(refused, [math.nan] * 4, "min", math.nan)
    assert near.value == pytest.approx(-1.0 - 0.01 / 1.01) and far.value == pytest.approx(-4 / 3)
    assert other.value == -2.0 < far.value < near.value < 0.0
    assert near.refused and near.flown == 0 and near.successes == 0
    # a refused flight of a design that flew counts against P(success)
    some = score(["success", "refused"], [0.1, math.nan], "min", 0.1)
    assert (some.flown, some.rate) == (1, 0.5)


def test_mcnemar_exact_by_hand():
    assert mcnemar_exact(0, 0) == 1.0 and mcnemar_exact(3, 3) == 1.0
    assert mcnemar_exact(0, 5) == pytest.approx(2 / 32)               # 2 * 0.5^5
    assert mcnemar_exact(9, 1) == pytest.approx(2 * (1 + 10) / 1024)
    assert mcnemar_exact(1, 9) == mcnemar_exact(9, 1)
    p = paired_outcomes(["success", "fell", "success", "refused", "lost_control"],
                        ["success", "success", "fell", "success", "success"])
    assert (p["n"], p["refused"], p["saved"], p["lost"], p["both"], p["neither"]) == \
        (4, 1, 2, 1, 1, 0)
    assert p["first"]["success"]["count"] == 2 and p["second"]["success"]["count"] == 3
    m = paired_metric([1.0, 2.0, 3.0, math.nan], [2.0, 4.0, 3.0, 1.0])
    assert (m["n"], m["first"], m["second"], m["difference"]) == (3, 2.0, 3.0, 1.0)
    assert m["interval"][0] == pytest.approx(1.0 - 1.959964 * 1.0 / math.sqrt(3), rel=1e-6)


# -- a small tuning ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """TINY as a file and tuned once, in this process: (file, directory, result)."""
    from swqa_core.tuning.search import tune
    directory = tmp_path_factory.mktemp("tiny")
    path = directory / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY))
    result = tune(load_tuning(path), directory / "whole", progress=None)
    return path, directory / "whole", result


def test_the_tuning_flies_every_candidate_on_the_same_flights(tiny):
    _, directory, result = tiny
    store = TuningDirectory(directory)
    labels = sorted(p.stem for p in store.candidates.glob("*.parquet"))
    assert len(result["candidates"]) == 8 and "paper" in labels
    tables = [store.read_candidate(label)[1] for label in labels]
    for rows in tables:
        assert rows["flight"] == list(range(6))
        assert rows["seed"] == tables[0]["seed"] and rows["aircraft.mass"] == \
            tables[0]["aircraft.mass"]
    flown = [r for r in tables if r["outcome"][0] != "refused"]
    assert len({tuple(r["iae_y"]) for r in flown}) > 1          # the designs differ
    best = result["best"]
    assert best.score.value == max(c.score.value for c in result["candidates"])


def test_a_refused_candidate_is_scored_not_raised(tiny):
    _, directory, result = tiny
    refused = [c for c in result["candidates"] if c.score.refused]
    assert refused, "the small tuning should meet designs the checks refuse"
    for c in refused:
        assert set(c.rows["outcome"]) == {"refused"}
        assert all(r.startswith("design refused: ") for r in c.rows["reasons"])
        m = c.score.margin
        if math.isfinite(m) and m <= 0:                       # (IV.4) fails: graded
            assert c.score.value == pytest.approx(-1.0 + m / (1.0 + abs(m)))
        else:
            assert c.score.value == -2.0
    assert any(c.values["path.N"] < 10 for c in refused)      # design.j beyond N
    table = read_csv(directory / "candidates.csv", text=("candidate", "refused"))
    assert sum(bool(r) for r in table["refused"]) >= len(refused)


def test_the_search_starts_at_the_base_and_is_seeded(tiny):
    path, _, result = tiny
    from swqa_core.tuning.optimiser import CmaSearch
    spec = load_tuning(path)
    flat = spec.base_scenario().flat()
    x0 = spec.start(flat)
    a, b = CmaSearch(x0, 0.2, 4, 2).ask(), CmaSearch(x0, 0.2, 4, 2).ask()
    np.random.seed(0)                            # the global state plays no part
    c = CmaSearch(x0, 0.2, 4, 2).ask()
    assert np.array_equal(a, b) and np.array_equal(a, c)
    assert np.array_equal(a, np.array([list(x.x) for x in result["candidates"][:4]]))
    assert not np.array_equal(a, CmaSearch(x0, 0.2, 4, 3).ask())


def test_worker_processes_give_the_in_process_result(tiny, tmp_path):
    from swqa_core.tuning.search import tune
    path, directory, _ = tiny
    result = tune(load_tuning(path), tmp_path / "pool", workers=2, progress=None)
    assert result["executor"] == "2 worker processes"
    assert _record(tmp_path / "pool") == _record(directory)
    assert (tmp_path / "pool" / "tiny_tuned.yaml").read_text() == \
        (directory / "tiny_tuned.yaml").read_text()


def test_a_stopped_tuning_resumes_from_its_candidates(tiny, tmp_path):
    path, directory, _ = tiny
    target = tmp_path / "killed"
    command = [sys.executable, "-m", "swqa_core.tuning.cli", str(path), "--out", str(target),
               "--quiet"]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    candidates = target / "candidates"
    deadline = time.monotonic() + 180.0
    while len(list(candidates.glob("0*.parquet"))) < 2:
        assert proc.poll() is None, "the tuning ended before it could be stopped"
        assert time.monotonic() < deadline, "no candidate on disk in time"
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    kept = {p.name: p.stat().st_mtime_ns for p in candidates.glob("*.parquet")}
    assert 2 <= len(kept) < 14 and not (target / "result.yaml").exists()
    again = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr[-3000:]
    assert all((candidates / n).stat().st_mtime_ns == t for n, t in kept.items())
    assert _record(target) == _record(directory)             # as if never stopped
    # a larger budget continues the search from the stored candidates
    more = subprocess.run(command[:-1] + ["--evaluations", "12", "--no-validation"],
                          capture_output=True, text=True, timeout=300)
    assert more.returncode == 0, more.stderr[-3000:]
    assert len(list(candidates.glob("0*.parquet"))) == 12
    assert "generation 2" in more.stderr and "generation 1" not in more.stderr


def test_another_tuning_in_the_same_directory_is_refused(tiny, tmp_path):
    from swqa_core.tuning.search import tune
    spec = _spec(budget={"evaluations": 4}, sensitivity=None)
    tune(spec, tmp_path / "d", validate=False, progress=None)
    with pytest.raises(ParameterError, match="holds another tuning"):
        tune(_spec(budget={"evaluations": 4}, optimiser={"seed": 5, "popsize": 4}),
             tmp_path / "d", validate=False, progress=None)


def test_the_tuned_scenario_file_flies_offline_and_in_a_campaign(tiny, tmp_path):
    _, directory, result = tiny
    file = directory / "tiny_tuned.yaml"
    text = yaml.safe_load(file.read_text())
    assert text["base"] == "S2" and set(text) <= {"base", "description", "design", "filter",
                                                   "path"}
    scenario = load_scenario(file)
    best = result["best"].values
    assert scenario.design.R == tuple(best["design.R"])
    assert scenario.filter.rho_x == best["filter.rho_x"] and scenario.path.N == best["path.N"]
    assert scenario.simulation.duration == load_scenario("S2").simulation.duration
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    run = subprocess.run([sys.executable, "-m", "swqa_core.cli.simulate", str(file)],
                         capture_output=True, text=True, timeout=300, env=env)
    assert run.returncode == 0 and "success" in run.stdout, run.stdout + run.stderr
    campaign = tmp_path / "c.yaml"
    campaign.write_text(yaml.safe_dump({"base": str(file), "flights": 2, "seed": 1,
                                        "vary": {"aircraft.mass": {"uniform": [-0.05, 0.05],
                                                                   "relative": True}}}))
    run = subprocess.run([sys.executable, "-m", "swqa_core.campaign.cli", str(campaign),
                          "--out", str(tmp_path / "out"), "--no-report"],
                         capture_output=True, text=True, timeout=300, env=env)
    assert run.returncode == 0 and "success       2/2" in run.stdout, run.stdout + run.stderr


def test_the_report_of_the_small_tuning(tiny, tmp_path):
    from swqa_core.tuning.report import Record, blocks, write_report
    _, directory, result = tiny
    path = write_report(directory, tmp_path / "report")
    text = path.read_text()
    for part in ("On held-out flights", "McNemar's exact test: p = 1", "Convergence",
                 "lambda_k* tuned", "Which keys matter", "report_convergence.png"):
        assert part in text
    parts = blocks(Record(directory))
    assert len(parts["tuning_convergence"]) == 2 + 2                  # two generations
    assert (tmp_path / "report" / "report_convergence.png").stat().st_size > 0


def test_swqa_tune_rejects_bad_input_in_one_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({**TINY, "search": {"filter.rho_x": {"bounds": [5, 9]}}}))
    for args, message in (([str(bad)], "filter.rho_x: the base's value 4.25 lies outside"),
                          (["no_such_tuning"], "no tuning 'no_such_tuning'")):
        run = subprocess.run([sys.executable, "-m", "swqa_core.tuning.cli", *args],
                             capture_output=True, text=True, timeout=120)
        assert run.returncode == 2 and message in run.stderr, run.stderr
        assert "Traceback" not in run.stderr and len(run.stderr.strip().splitlines()) == 1


# -- the shipped example ----------------------------------------------------------------
def test_the_shipped_example_is_current():
    """docs/tuning.md against its record (docs/tuning/S2_real): the record is of today's
    config/tuning/S2_real.yaml, the blocks are what the record gives, the shipped tuned
    scenario is the record's best, and a sample of the held-out and training flights
    (every flight the designs disagree on, up to 24, and 8 others) flies again as
    recorded. The search itself is not run again (tens of minutes: make tuning)."""
    from swqa_core.analysis.docblocks import stale_blocks
    from swqa_core.tuning.examples import record_dir, refly, tuned_scenario_path
    from swqa_core.tuning.report import Record, blocks
    record = Record(record_dir())
    spec = load_tuning("S2_real")
    assert record.mapping == spec.to_mapping(), "config/tuning/S2_real.yaml changed: " \
        "make tuning"
    assert stale_blocks(ROOT / "docs" / "tuning.md", blocks(record)) == []
    tuned = load_scenario(tuned_scenario_path()).flat()
    best = record.result["best"]["values"]
    for key in spec.search:
        value = best[key.name][key.index] if key.index is not None else best[key.name]
        assert key.of(tuned) == value, key.key
    expected = record.tuned().flat()               # as the tuned design's flights flew
    aside = ("name", "description", *spec.overrides)      # the file is the design alone

    def flown(k):        # the baselines' own sections (their defaults move) do not
        return k not in aside and not k.startswith(   # shape an lq flight
            ("controller.px4.", "controller.ardupilot."))
    assert tuned["controller.law"] == expected["controller.law"] == "lq"
    assert {k: v for k, v in tuned.items() if flown(k)} == \
        {k: v for k, v in expected.items() if flown(k)}
    assert refly(record) == []


def test_the_tuned_scenario_flies_through_the_graph_as_offline(tmp_path):
    """swqa-run S2_real_tuned: the outcome, every criterion's margin and crossing time
    through the ROS graph equal the offline flight's to 1e-9."""
    from metric_checks import metric_differences
    from swqa_core.analysis.metrics import scenario_metrics
    from swqa_core.sim.simulate import simulate
    from swqa_graph.processes import executable
    out = tmp_path / "summary.json"
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    proc = subprocess.run([str(executable("swqa_bringup", "swqa-run")), "S2_real_tuned",
                           "--bag", "tuned", "--bags-dir", str(tmp_path), "--json", str(out)],
                          capture_output=True, text=True, timeout=300, env=env)
    summary = json.loads(out.read_text()) if out.exists() else None
    assert proc.returncode in (0, 6, 7, 8) and summary and not summary["failures"], \
        proc.stdout[-2000:] + proc.stderr[-2000:]
    scenario = load_scenario("S2_real_tuned")
    offline = scenario_metrics(simulate(scenario).record, scenario)
    judged = {k: v for k, v in offline.items() if k.endswith(("_margin", "_at")) or k in (
        "outcome", "criteria", "time_to_level", "iae_y", "tracking_ok")}
    assert len(judged) >= 16
    assert metric_differences(summary["metrics"], judged, 1e-9) == []


def test_the_tuned_scenario_is_compared_with_the_other_laws(tmp_path):
    """swqa-compare takes the tuned scenario as it is (the lq law, 10 s)."""
    from swqa_graph.processes import executable
    proc = subprocess.run([str(executable("swqa_bringup", "swqa-compare")), "--laws", "lq",
                           "--scenarios", "S2_real", "S2_real_tuned", "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "| S2_real_tuned" in proc.stdout
