"""Campaigns (docs/campaigns.md): the spec's checks, the distributions, each
flight of the batch engine against its own single offline run, Dask against in-process,
resuming after a kill, and the report."""

import math
import os
import signal
import subprocess
import sys
import time
import uuid
from pathlib import Path

import numpy as np
import pytest
import yaml

from swqa_core.analysis.docblocks import stale_blocks
from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.campaign.engine import METRICS
from swqa_core.campaign.examples import EXAMPLES, blocks, run_examples
from swqa_core.campaign.report import wilson_interval, write_report
from swqa_core.campaign.results import CampaignDirectory, campaign_flight_scenario
from swqa_core.campaign.sampling import draw, plan_flights
from swqa_core.campaign.spec import Distribution, campaign_from_mapping, load_campaign
from swqa_core.errors import ParameterError
from swqa_core.sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[1]
# A short campaign for the process tests: S2 for 1 s, 40 flights.
SMALL = {"name": "small", "base": "S2", "overrides": {"simulation.duration": 1.0},
         "flights": 40, "seed": 5,
         "vary": {"aircraft.mass": {"uniform": [-0.1, 0.1], "relative": True},
                  "disturbance.amplitude": {"uniform": [-0.5, 0.5], "relative": True}}}


def _spec(vary, **fields):
    return campaign_from_mapping({"base": "S2", "flights": 4, "vary": vary, **fields})


def _rows(table):
    """{column: list} with NaN as None, for exact comparison."""
    return {k: [None if isinstance(v, float) and math.isnan(v) else v for v in column]
            for k, column in table.to_pydict().items()}


def _cli(*args, env=None, **kwargs):
    return subprocess.Popen([sys.executable, "-m", "swqa_core.campaign.cli", *args],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, **kwargs)


# -- spec validation -------------------------------------------------------------------
@pytest.mark.parametrize("vary, fields, message", [
    ({"aircraft.mas": {"uniform": [0, 1]}}, {}, "unknown scenario key aircraft.mas"),
    ({"aircraft.mass": {"uniform": [-1.5, 0.1], "relative": True}}, {}, "aircraft.mass .*> 0"),
    ({"aircraft.mass": {"uniform": [-1.0, 2.0]}}, {}, "aircraft.mass = -1.*must be > 0"),
    ({"aircraft.mass": {"normal": {"mean": 1.6, "std": 0.1}}}, {}, "truncate"),
    ({"aero.M": {"uniform": [10.0, 250.0]}}, {}, "aero.M = 250.*<= 200"),
    ({"design.j": {"uniform": [1, 3]}}, {}, "design.j is an integer"),
    ({"filter.enabled": {"normal": {"mean": 0, "std": 1}}}, {}, "filter.enabled is a boolean"),
    ({"wind.gust.amplitude": {"uniform": [0, 1]}}, {}, "wind.gust.amplitude is a vector"),
    ({"aero.model": {"choice": ["paper", "stal"]}}, {}, "aero.model = 'stal'"),
    ({"sensors.noise[6]": {"uniform": [0, 1]}}, {}, "no element 6"),
    ({"simulation.seed": {"choice": [1, 2]}}, {}, "set per flight"),
    ({"aircraft.mass": {"gaussian": [0, 1]}}, {}, "give one of uniform, normal"),
    ({"aircraft.mass": {"uniform": [2.0, 1.0]}}, {}, "lo must be below hi"),
    ({"aircraft.mass": {"uniform": [1.0, 2.0]}}, {"flights": 0}, "flights = 0"),
    ({"aircraft.mass": {"uniform": [1.0, 2.0]}}, {"flights": -3}, "flights = -3"),
    ({"aircraft.mass": {"uniform": [1.0, 2.0]}}, {"flight": 3}, "unknown field flight"),
    ({"wind.gust.start": {"grid": []}}, {}, "non-empty list"),
])
def test_a_bad_spec_fails_at_once_naming_it(vary, fields, message):
    with pytest.raises(ParameterError, match=message):
        _spec(vary, **fields)


def test_spec_files_load_and_round_trip(tmp_path):
    for name in EXAMPLES:
        spec = load_campaign(name)
        again = campaign_from_mapping(spec.to_mapping(), base=spec.base_scenario())
        assert again.vary == spec.vary and again.total == spec.total
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({**SMALL, "vary": {"aircraft.mass": {"uniform": [-9, 1]}}}))
    with pytest.raises(ParameterError, match=f"campaign {path}: vary.aircraft.mass"):
        load_campaign(path)


# -- distributions -------------------------------------------------------------------
def _rng(seed=0):
    return np.random.Generator(np.random.PCG64(seed))


def test_uniform_bounds_and_moments():
    x = draw(Distribution("k", "uniform", (2.0, 5.0)), 200000, _rng())
    assert x.min() >= 2.0 and x.max() < 5.0
    assert x.mean() == pytest.approx(3.5, abs=0.02)              # (lo + hi)/2, 6 sigma
    assert x.var() == pytest.approx(9.0 / 12.0, rel=0.02)       # (hi - lo)^2 / 12


def test_normal_moments_and_truncation():
    x = draw(Distribution("k", "normal", (1.0, 0.2, -math.inf, math.inf)), 200000, _rng(1))
    assert x.mean() == pytest.approx(1.0, abs=0.003) and x.std() == pytest.approx(0.2, rel=0.01)
    # truncated to [mean - std, mean + 2 std]: a = -1, b = 2 standardised
    t = draw(Distribution("k", "normal", (1.0, 0.2, 0.8, 1.4)), 200000, _rng(2))
    assert t.min() >= 0.8 and t.max() <= 1.4

    def phi(z):
        return math.exp(-z * z / 2) / math.sqrt(2 * math.pi)

    def cdf(z):
        return 0.5 * (1 + math.erf(z / math.sqrt(2)))

    mass = cdf(2.0) - cdf(-1.0)
    mean = 1.0 + 0.2 * (phi(-1.0) - phi(2.0)) / mass
    var = 0.04 * (1 + (-1.0 * phi(-1.0) - 2.0 * phi(2.0)) / mass
                  - ((phi(-1.0) - phi(2.0)) / mass) ** 2)
    assert t.mean() == pytest.approx(mean, abs=0.002)
    assert t.var() == pytest.approx(var, rel=0.02)


def test_choice_frequencies():
    x = draw(Distribution("k", "choice", ("a", "b", "c")), 30000, _rng(3))
    counts = [x.count(v) for v in "abc"]
    assert all(abs(c - 10000) < 5 * math.sqrt(30000 * 2 / 9) for c in counts)


def test_grid_is_complete_and_sampled_keys_are_drawn_per_cell():
    spec = _spec({"wind.gust.start": {"grid": [1.0, 2.0, 3.0]},
                  "wind.gust.amplitude": {"grid": [[-1.0, 0.5], [-2.0, 1.0]]},
                  "aircraft.mass": {"uniform": [-0.1, 0.1], "relative": True}}, flights=5)
    plan = plan_flights(spec)
    assert spec.cells == 6 and plan.total == 30
    cells = [(plan.values["wind.gust.start"][k], tuple(plan.values["wind.gust.amplitude"][k]))
             for k in range(30)]
    assert sorted(set(cells)) == sorted((s, a) for s in (1.0, 2.0, 3.0)
                                        for a in ((-1.0, 0.5), (-2.0, 1.0)))
    assert all(cells.count(c) == 5 for c in set(cells))           # flights per cell
    assert cells[:5] == [cells[0]] * 5                             # row-major, cell by cell
    masses = plan.values["aircraft.mass"]
    assert len(set(masses)) == 30 and all(1.44 <= m <= 1.76 for m in masses)
    assert len(set(plan.seeds.tolist())) == 30
    again = plan_flights(spec)                                     # the seed says it all
    assert again.values == plan.values and np.array_equal(again.seeds, plan.seeds)


def test_relative_values_and_vector_elements():
    spec = _spec({"sensors.noise[4]": {"uniform": [0.0, 0.01]},
                  "disturbance.amplitude": {"choice": [-0.5, 1.0], "relative": True}})
    plan = plan_flights(spec)
    for k in range(plan.total):
        o = plan.overrides(k)
        assert o["sensors.noise"][:4] == (0.0,) * 4 and 0.0 <= o["sensors.noise"][4] <= 0.01
        assert tuple(o["disturbance.amplitude"]) in ((0.75, 0.25), (3.0, 1.0))


# -- the examples: the engine against single runs, the docs ---------------------------
@pytest.fixture(scope="module")
def examples(tmp_path_factory):
    return run_examples(tmp_path_factory.mktemp("examples"))


def _single_runs(directory):
    """{flight: (scenario, metrics of its single offline run)} of every flight of a
    campaign directory: ``simulate`` of the flight's resolved scenario, its path and
    design made from that scenario (once per distinct value of the keys they depend on,
    as simulate would make them), then ``scenario_metrics``."""
    spec, _, plan = CampaignDirectory(directory).open()
    designs, out = {}, {}
    for k in range(plan.total):
        sc = campaign_flight_scenario(directory, k)
        key = (sc.design, sc.path, sc.filter)
        if key not in designs:
            path = sc.reference_path()
            designs[key] = (path, sc.controller_design(path))
        path, design = designs[key]
        out[k] = (sc, scenario_metrics(simulate(sc, path=path, design=design).record, sc))
    return out


@pytest.mark.parametrize("name", EXAMPLES)
def test_every_flight_equals_its_single_offline_run(examples, name):
    """Every row of the campaign, all flights, against the flight flown alone: each
    metric to 1e-9 (relative to max(1, |value|)), the failure reason, the seed."""
    directory = examples[name][0]
    rows = CampaignDirectory(directory).table().to_pylist()
    single = _single_runs(directory)
    assert [r["flight"] for r in rows] == list(range(len(single)))
    worst = 0.0
    for row in rows:
        k = row["flight"]
        sc, metrics = single[k]
        assert row["seed"] == sc.simulation.seed
        for key in METRICS:
            if key not in metrics:
                assert row[key] is None or math.isnan(row[key]), (k, key)
            elif key == "no_fall":
                assert row[key] == metrics[key], k
            else:
                error = abs(row[key] - metrics[key]) / max(1.0, abs(metrics[key]))
                assert error <= 1e-9, (k, key, row[key], metrics[key])
                worst = max(worst, error)
        assert row["failure"].startswith("fell") != metrics["no_fall"], k
    print(f"{name}: {len(rows)} flights, largest relative difference {worst:.3g}")


def test_campaign_flight_scenario_is_the_flight(examples):
    directory = examples["S2_mass_inertia_lift"][0]
    _, base, plan = CampaignDirectory(directory).open()
    sc = campaign_flight_scenario(directory, 7)
    assert sc.aircraft.mass == plan.values["aircraft.mass"][7]
    assert sc.design.aircraft == base.design.aircraft       # the design model stays the base's
    with pytest.raises(ParameterError, match="flights 0..199"):
        campaign_flight_scenario(directory, 200)


def test_campaign_doc_blocks_are_current(examples):
    doc = ROOT / "docs" / "campaigns.md"
    stale = stale_blocks(doc, blocks(examples))
    assert not stale, (f"docs/campaigns.md blocks {stale} are stale: run python -m "
                       f"swqa_core.campaign.examples --update-doc docs/campaigns.md "
                       f"--figures docs/figures")
    import re
    for figure in re.findall(r"figures/(campaign_\w+\.png)", doc.read_text()):
        assert (ROOT / "docs" / "figures" / figure).is_file(), figure


def test_report_files_and_wilson_interval(examples, tmp_path):
    # By hand: 8 of 10, z^2 = 3.841459: centre (0.8 + 0.192073)/1.384146 = 0.716740,
    # half 1.959964/1.384146 sqrt(0.016 + 0.009604) = 0.226578.
    lo, hi = wilson_interval(8, 10)
    assert (lo, hi) == pytest.approx((0.490162, 0.943318), abs=2e-6)
    assert wilson_interval(0, 5)[0] == 0.0 and wilson_interval(5, 5)[1] == 1.0
    directory = examples["S2_stall_gust_grid"][0]
    path, s = write_report(directory, prefix="check")
    text = path.read_text()
    k, n = s["no_fall"], s["flights"]
    expect = wilson_interval(k, n)
    assert f"{k}/{n} = {k / n:.1%}, Wilson 95 % interval {expect[0]:.1%} - {expect[1]:.1%}" in text
    for figure in ("check_distributions.png", "check_bands.png", "check_scatter.png"):
        assert (directory / figure).stat().st_size > 1000
        assert figure in text
    assert {"wind.gust.start", "wind.gust.amplitude[0]"} == set(s["influential"])


# -- processes: Dask = in-process, resume after a kill, no worker survives -------------
@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """The SMALL campaign as a file, and its uninterrupted in-process table (one chunk)."""
    from swqa_core.campaign.parallel import run_campaign
    directory = tmp_path_factory.mktemp("small")
    path = directory / "small.yaml"
    path.write_text(yaml.safe_dump(SMALL))
    out = run_campaign(load_campaign(path), directory / "whole", progress=False)
    return path, _rows(out.table())


def _survivors(token):
    """PIDs of live processes whose environment carries ``token``."""
    found = []
    for environ in Path("/proc").glob("[0-9]*/environ"):
        try:
            if token.encode() in environ.read_bytes():
                found.append(int(environ.parent.name))
        except OSError:
            continue
    return found


def test_local_cluster_of_two_gives_the_in_process_table(small, tmp_path):
    path, whole = small
    token = f"SWQA_TEST_{uuid.uuid4().hex}"
    env = dict(os.environ, SWQA_TEST_TOKEN=token)
    proc = _cli(str(path), "--out", str(tmp_path / "dask"), "--workers", "2", "--chunk", "7",
                "--no-report", env=env)
    out, err = proc.communicate(timeout=240)
    assert proc.returncode == 0, err
    assert "LocalCluster of 2 workers" in out
    assert _rows(CampaignDirectory(tmp_path / "dask").table()) == whole
    deadline = time.monotonic() + 10.0      # processes that just exited may linger briefly
    while _survivors(token) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _survivors(token) == [], "a Dask process outlived swqa-campaign"


def test_a_killed_campaign_resumes_from_its_finished_chunks(small, tmp_path):
    path, whole = small
    target = tmp_path / "killed"
    proc = _cli(str(path), "--out", str(target), "--chunk", "2", "--no-report", "--quiet")
    chunks = target / "chunks"
    deadline = time.monotonic() + 180.0
    while len(list(chunks.glob("*.parquet"))) < 3:
        assert proc.poll() is None, "the campaign ended before it could be killed"
        assert time.monotonic() < deadline, "no chunk on disk in time"
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    done = CampaignDirectory(target).done()
    assert 3 <= len(done) < 20 and not (target / "flights.parquet").exists()
    before = {i: (chunks / f"{i:05d}.parquet").stat().st_mtime_ns for i in done}
    again = _cli(str(path), "--out", str(target), "--chunk", "2", "--no-report", "--quiet")
    _, err = again.communicate(timeout=240)
    assert again.returncode == 0, err
    assert all((chunks / f"{i:05d}.parquet").stat().st_mtime_ns == t for i, t in before.items())
    rows = _rows(CampaignDirectory(target).table())
    assert rows["flight"] == list(range(40))                  # each flight once
    assert rows == whole                                      # nothing lost, nothing changed


def test_another_campaign_in_the_same_directory_is_refused(small, tmp_path):
    path, _ = small
    from swqa_core.campaign.parallel import run_campaign
    spec = load_campaign(path)
    run_campaign(spec, tmp_path / "d", progress=False)
    other = campaign_from_mapping({**SMALL, "seed": 6})
    with pytest.raises(ParameterError, match="holds another campaign"):
        run_campaign(other, tmp_path / "d", progress=False)
