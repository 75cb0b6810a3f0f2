"""Campaigns (docs/campaigns.md): the spec's checks, the distributions, each
flight of the batch engine against its own single offline run, worker processes against in-process,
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

from process_helpers import survivors
from swqa_core.analysis.docblocks import stale_blocks
from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.campaign.engine import METRICS
from swqa_core.campaign.examples import EXAMPLES, blocks
from swqa_core.campaign.report import (rank_correlation, ranks, upper_bound_no_events,
                                       wilson_interval, write_report)
from swqa_core.campaign.results import CampaignDirectory, campaign_flight_scenario
from swqa_core.campaign.sampling import BLOCK, draw, key_words, plan_flights
from swqa_core.campaign.spec import (MAX_FLIGHTS, MAX_SEED, Distribution, campaign_from_mapping,
                                     load_campaign)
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
    values = plan.values(range(30))
    cells = [(values["wind.gust.start"][k], tuple(values["wind.gust.amplitude"][k]))
             for k in range(30)]
    assert sorted(set(cells)) == sorted((s, a) for s in (1.0, 2.0, 3.0)
                                        for a in ((-1.0, 0.5), (-2.0, 1.0)))
    assert all(cells.count(c) == 5 for c in set(cells))           # flights per cell
    assert cells[:5] == [cells[0]] * 5                             # row-major, cell by cell
    masses = values["aircraft.mass"]
    assert len(set(masses)) == 30 and all(1.44 <= m <= 1.76 for m in masses)
    assert len(set(plan.seeds[range(30)].tolist())) == 30
    again = plan_flights(spec)                                     # the seed says it all
    assert again.values(range(30)) == values
    assert np.array_equal(again.seeds[range(30)], plan.seeds[range(30)])


def test_relative_values_and_vector_elements():
    spec = _spec({"sensors.noise[4]": {"uniform": [0.0, 0.01]},
                  "disturbance.amplitude": {"choice": [-0.5, 1.0], "relative": True}})
    plan = plan_flights(spec)
    for k in range(plan.total):
        o = plan.overrides(k)
        assert o["sensors.noise"][:4] == (0.0,) * 4 and 0.0 <= o["sensors.noise"][4] <= 0.01
        assert tuple(o["disturbance.amplitude"]) in ((0.75, 0.25), (3.0, 1.0))


# -- draws keyed by name, lazy and bounded plans ---------------------------------------
MASS = {"uniform": [-0.1, 0.1], "relative": True}
INERTIA = {"normal": {"mean": 0.048, "std": 0.002, "truncate": [0.04, 0.056]}}
LIFT = {"uniform": [-0.1, 0.1], "relative": True}
MODEL = {"choice": ["paper", "stall"]}


def test_a_keys_draws_do_not_depend_on_the_other_keys_nor_their_order():
    n = 2 * BLOCK + 5                              # across blocks of the streams
    first = plan_flights(_spec({"aircraft.mass": MASS, "aircraft.inertia_y": INERTIA,
                                "aircraft.aero.CL1": LIFT}, flights=n, seed=9))
    # inertia moved first, C_L1 removed, a choice and a grid key added
    second = plan_flights(_spec({"aircraft.inertia_y": INERTIA, "aero.model": MODEL,
                                 "wind.gust.start": {"grid": [1.0, 2.0]},
                                 "aircraft.mass": MASS}, flights=n, seed=9))
    flights = range(n)
    a, b = first.values(flights), second.values(flights)
    assert list(b) == ["aircraft.inertia_y", "aero.model", "wind.gust.start", "aircraft.mass"]
    for key in ("aircraft.mass", "aircraft.inertia_y"):
        assert a[key] == b[key], key               # bit for bit, every flight
    assert np.array_equal(first.seeds[flights], second.seeds[flights])
    assert len(set(a["aircraft.mass"])) == n and a["aircraft.mass"] != a["aircraft.aero.CL1"]
    other = plan_flights(_spec({"aircraft.mass": MASS}, flights=n, seed=10))
    assert len(set(other.values(flights)["aircraft.mass"]) & set(a["aircraft.mass"])) == 0


def test_a_flights_values_do_not_depend_on_what_else_is_planned():
    plan = plan_flights(_spec({"aircraft.mass": MASS, "aircraft.inertia_y": INERTIA,
                               "aero.model": MODEL}, flights=3 * BLOCK, seed=4))
    whole = plan.values(range(3 * BLOCK))
    for start, stop in ((0, 1), (BLOCK - 3, BLOCK + 2), (2 * BLOCK + 7, 3 * BLOCK)):
        part = plan.values(range(start, stop))
        assert part == {key: v[start:stop] for key, v in whole.items()}
    picked = [3 * BLOCK - 1, 5, BLOCK]
    assert plan.values(picked) == {key: [v[k] for k in picked] for key, v in whole.items()}
    assert plan.overrides(BLOCK + 1)["aircraft.mass"] == whole["aircraft.mass"][BLOCK + 1]


def test_the_key_stream_is_named_by_the_sha256_of_the_key():
    # SHA-256("aircraft.mass") begins ba924c4a c9c0e2fb 7e5ff3cd e6618b5d (sha256sum): its
    # first 16 bytes as four big-endian words; an element key hashes its canonical text.
    assert key_words("aircraft.mass") == (0xba924c4a, 0xc9c0e2fb, 0x7e5ff3cd, 0xe6618b5d)
    assert key_words("sensors.noise[ 4]") == key_words("sensors.noise[4]")
    assert key_words("sensors.noise[4]") != key_words("sensors.noise[5]")
    spec = _spec({"aircraft.mass": {"uniform": [1.0, 2.0]}}, flights=BLOCK + 1, seed=3)
    plan = plan_flights(spec)
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(
        3, spawn_key=(1, *key_words("aircraft.mass"), 1))))       # block 1: flights 1024..
    assert plan.values([BLOCK])["aircraft.mass"] == [rng.uniform(1.0, 2.0, BLOCK)[0]]


def test_flight_seeds_are_distinct_and_computed_per_flight():
    plan = plan_flights(_spec({"aircraft.mass": MASS}, flights=MAX_FLIGHTS, seed=7))
    seeds = plan.seeds[range(MAX_FLIGHTS)]
    assert seeds.dtype == np.int64 and len(np.unique(seeds)) == MAX_FLIGHTS
    assert plan.seeds[123456] == 7 * 2 ** 32 + 123456 == seeds[123456]
    assert plan.overrides(5)["simulation.seed"] == 7 * 2 ** 32 + 5
    top = plan_flights(_spec({"aircraft.mass": MASS}, flights=MAX_FLIGHTS, seed=MAX_SEED))
    assert top.seeds[MAX_FLIGHTS - 1] < 2 ** 63                    # fits the int64 column


def test_a_billion_flights_plan_one_chunk_without_the_others():
    import dataclasses
    import tracemalloc
    spec = _spec({"aircraft.mass": MASS, "aircraft.inertia_y": INERTIA, "aero.model": MODEL,
                  "wind.gust.start": {"grid": [1.0, 2.0]}}, flights=10, seed=2)
    big = dataclasses.replace(spec, flights=10 ** 9 // 2)         # beyond the cap: no checks
    assert big.total == 10 ** 9
    plan_flights(spec).values([0])                  # scipy imported (truncnorm) beforehand
    tracemalloc.start()
    try:
        plan = plan_flights(big)
        chunk = range(10 ** 9 - 500, 10 ** 9)                     # the last chunk of 500
        values = plan.values(chunk)
        seeds = plan.seeds[chunk]
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 5e6, f"{peak} bytes to plan one chunk"          # a whole plan: > 8 GB
    assert values["wind.gust.start"] == [2.0] * 500               # the second cell
    assert all(1.44 <= m <= 1.76 for m in values["aircraft.mass"])
    assert seeds[-1] == 2 * 2 ** 32 + 10 ** 9 - 1
    assert plan.values([10 ** 9 - 1]) == {k: v[-1:] for k, v in values.items()}


@pytest.mark.parametrize("fields, vary, message", [
    ({"flights": MAX_FLIGHTS + 1}, {}, "flights = 1000001: at most 1 000 000 flights per "
                                       "campaign"),
    ({"flights": 10 ** 13}, {}, "flights = 10000000000000: at most 1 000 000 flights"),
    ({"flights": 300000}, {"wind.gust.start": {"grid": [1.0, 2.0, 3.0, 4.0]}},
     "flights = 300000 per cell x 4 grid cells = 1200000 flights: at most 1 000 000"),
    ({"flights": "1e13"}, {}, "flights = '1e13': must be an integer >= 1"),
    ({"flights": 200000, "chunk": 1}, {}, "chunk = 1: 200000 flights would make 200000 "
                                          "chunks, at most 100000 .*at least 2 flights"),
    ({"seed": MAX_SEED + 1}, {}, r"seed = 2147483648: must be an integer in 0..2147483647"),
])
def test_the_flights_cap_and_bounds_are_named(fields, vary, message):
    with pytest.raises(ParameterError, match=message):
        _spec({"aircraft.mass": MASS, **vary}, **fields)


def test_the_cap_itself_is_accepted_and_chunk_overrides_are_checked():
    spec = _spec({"aircraft.mass": MASS}, flights=MAX_FLIGHTS)
    assert spec.total == MAX_FLIGHTS and spec.with_chunk(10).chunk == 10
    with pytest.raises(ParameterError, match="--chunk = 9: 1000000 flights would make "
                                             "111112 chunks"):
        spec.with_chunk(9)
    with pytest.raises(ParameterError, match="--chunk = 0: must be an integer >= 1"):
        spec.with_chunk(0)


# -- the examples: the engine against single runs, the docs ---------------------------
@pytest.fixture(scope="module")
def examples(example_campaigns):
    return example_campaigns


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
            if key not in metrics or (isinstance(metrics[key], float) and
                                      math.isnan(metrics[key])):
                assert row[key] is None or math.isnan(row[key]), (k, key)
            elif key == "tracking_ok":
                assert row[key] == metrics[key], k
            else:
                error = abs(row[key] - metrics[key]) / max(1.0, abs(metrics[key]))
                assert error <= 1e-9, (k, key, row[key], metrics[key])
                worst = max(worst, error)
        assert row["outcome"] == metrics["outcome"], k
        assert row["criteria"] == ",".join(metrics["criteria"]), k
    print(f"{name}: {len(rows)} flights, largest relative difference {worst:.3g}")


def test_campaign_flight_scenario_is_the_flight(examples):
    directory = examples["S2_mass_inertia_lift"][0]
    _, base, plan = CampaignDirectory(directory).open()
    sc = campaign_flight_scenario(directory, 7)
    assert sc.aircraft.mass == plan.values([7])["aircraft.mass"][0]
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


def test_wilson_interval_and_the_bound_without_events():
    # By hand: 8 of 10, z^2 = 3.841459: centre (0.8 + 0.192073)/1.384146 = 0.716740,
    # half 1.959964/1.384146 sqrt(0.016 + 0.009604) = 0.226578.
    lo, hi = wilson_interval(8, 10)
    assert (lo, hi) == pytest.approx((0.490162, 0.943318), abs=2e-6)
    assert wilson_interval(0, 5)[0] == 0.0 and wilson_interval(5, 5)[1] == 1.0
    # 0 events in n: 1 - 0.05^(1/n); n = 200: 1 - exp(-2.995732 / 200) = 1 - 0.985133.
    assert upper_bound_no_events(200) == pytest.approx(0.014867, abs=1e-6)
    assert upper_bound_no_events(1) == pytest.approx(0.95)


def test_ranks_share_the_mean_rank_of_their_ties():
    # by hand: 2.0 twice takes ranks 2 and 3 -> 2.5; 5.0 three times 4, 5, 6 -> 5
    x = np.array([5.0, 2.0, 1.0, 5.0, 2.0, 5.0, 9.0])
    assert ranks(x).tolist() == [5.0, 2.5, 1.0, 5.0, 2.5, 5.0, 7.0]
    from scipy.stats import rankdata
    rng = np.random.default_rng(3)
    draws = rng.integers(0, 30, 500).astype(float)       # many ties
    assert np.array_equal(ranks(draws), rankdata(draws))


def test_rank_correlation_and_its_interval():
    x = np.arange(20.0)
    rho, lo, hi = rank_correlation(x, x ** 3)         # monotone: rho 1, interval at 1
    assert rho == pytest.approx(1.0) and hi == pytest.approx(1.0)
    # Nine adjacent pairs swapped: 18 of the 20 values one rank off, sum d^2 = 18, so
    # rho = 1 - 6 * 18 / (20 * 399) = 0.986466; the interval is
    # tanh(atanh(rho) -+ 1.959964 * 1.06 / sqrt(20 - 3)).
    y = np.array([1, 3, 2, 5, 4, 7, 6, 9, 8, 10, 12, 11, 14, 13, 16, 15, 18, 17, 20, 19.0])
    rho, lo, hi = rank_correlation(x, y)
    half = 1.959963984540054 * 1.06 / math.sqrt(17)
    assert rho == pytest.approx(1 - 6 * 18 / (20 * 399))
    assert (lo, hi) == pytest.approx((math.tanh(math.atanh(rho) - half),
                                      math.tanh(math.atanh(rho) + half)))
    assert all(math.isnan(v) for v in rank_correlation(x, np.ones(20)))


def test_report_of_a_campaign_with_failures(examples, tmp_path):
    directory = examples["S2_real_turbulence_noise"][0]
    path, s = write_report(directory, prefix="check", figures_dir=tmp_path)
    text = path.read_text()
    table = CampaignDirectory(directory).table().to_pydict()
    outcomes = table["outcome"]
    n = len(outcomes)
    for c in ("success", "incomplete", "lost_control", "fell"):
        k = outcomes.count(c)
        r = s["rates"][c]
        assert (r["count"], r["n"]) == (k, n)
        if k:
            lo, hi = wilson_interval(k, n)
            assert f"| {c} " in text and f"{lo:.1%} - {hi:.1%}" in text
        else:
            assert f"< {upper_bound_no_events(n):.1%}" in text
    failed = [k for k, o in enumerate(outcomes) if o != "success"]
    assert [f["flight"] for f in s["failed"]] == failed         # every one, in order
    for k in failed:
        assert f"| {k} " in text and table["reasons"][k] in text
    broken = sum(1 for c in table["criteria"] if "stall" in c.split(","))
    assert s["reasons"].get("stall", 0) == broken > 0
    for figure in ("check_keys.png", "check_distributions.png", "check_bands.png",
                   "check_scatter.png"):
        assert (tmp_path / figure).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", figure
        assert figure in text
    # The rates per bin add up to the campaign's, bin by bin of each key.
    for key, rows in s["bins"].items():
        assert sum(rates["success"]["n"] for _, rates in rows) == n, key
        assert sum(rates["lost_control"]["count"] for _, rates in rows) == \
            s["rates"]["lost_control"]["count"], key


def test_refused_flights_are_counted_apart_and_in_no_rate(tmp_path):
    """Design refused (mass 0.9 kg fails (IV.4)) and scenario refused (pitch_min above
    pitch_max) flights stay in the table as refused and out of every rate."""
    from swqa_core.campaign.parallel import run_campaign
    from swqa_core.campaign.report import summary
    spec = campaign_from_mapping({
        "name": "refusals", "base": "S2", "overrides": {"simulation.duration": 1.0},
        "flights": 2, "seed": 3,
        "vary": {"design.aircraft.mass": {"grid": [0.9, 1.6]},
                 "outcome.pitch_min": {"grid": [-45.0, 150.0]}}})
    run_campaign(spec, tmp_path / "r", progress=False)
    table = CampaignDirectory(tmp_path / "r").table().to_pydict()
    assert table["outcome"].count("refused") == 6
    design = [k for k, m in enumerate(table["design.aircraft.mass"]) if m == 0.9]
    assert all(table["reasons"][k].startswith(("design refused", "scenario refused"))
               for k in design)
    s = summary(tmp_path / "r")
    assert (s["flights"], s["flown"], s["refused"]) == (8, 2, 6)
    assert all(r["n"] == 2 for r in s["rates"].values())
    assert sum(r["count"] for r in s["rates"].values()) == 2
    assert s["refusals"] == {"design refused": 2, "scenario refused": 4}
    path, _ = write_report(tmp_path / "r")
    assert "refused before flying: 6" in path.read_text()


# -- processes: workers = in-process, resume after a kill, no worker survives ----------
@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """The SMALL campaign as a file, and its uninterrupted in-process table (one chunk)."""
    from swqa_core.campaign.parallel import run_campaign
    directory = tmp_path_factory.mktemp("small")
    path = directory / "small.yaml"
    path.write_text(yaml.safe_dump(SMALL))
    out = run_campaign(load_campaign(path), directory / "whole", progress=False)
    return path, _rows(out.table())


def test_two_worker_processes_give_the_in_process_table(small, tmp_path):
    path, whole = small
    token = f"SWQA_TEST_{uuid.uuid4().hex}"
    env = dict(os.environ, SWQA_TEST_TOKEN=token)
    proc = _cli(str(path), "--out", str(tmp_path / "pool"), "--workers", "2", "--chunk", "7",
                "--no-report", env=env)
    out, err = proc.communicate(timeout=240)
    assert proc.returncode == 0, err
    assert "(2 worker processes)" in out
    assert _rows(CampaignDirectory(tmp_path / "pool").table()) == whole
    deadline = time.monotonic() + 10.0      # processes that just exited may linger briefly
    while survivors(token) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert survivors(token) == [], "a worker process outlived swqa-campaign"


def test_the_worker_processes_fly_on_one_thread_and_leave_ctrl_c_to_the_driver():
    from swqa_core.campaign.pool import WorkerPool
    with WorkerPool(2) as pool:
        pids = {pool.submit(os.getpid).result() for _ in range(8)}
        threads = pool.submit(os.getenv, "OMP_NUM_THREADS").result()
        sigint = pool.submit(signal.getsignal, signal.SIGINT).result()
    assert os.getpid() not in pids
    assert threads == "1"
    assert sigint == signal.SIG_IGN


def test_a_script_without_a_main_guard_is_told_why_its_workers_did_not_start(small,
                                                                           tmp_path):
    path, _ = small
    script = tmp_path / "unguarded.py"
    script.write_text(
        "from swqa_core.campaign.parallel import CampaignError, run_campaign\n"
        "from swqa_core.campaign.spec import load_campaign\n"
        "try:\n"
        f"    run_campaign(load_campaign({str(path)!r}), {str(tmp_path / 'd')!r}, workers=2,\n"
        "                 progress=False)\n"
        "except CampaignError as exc:\n"
        "    print(f'refused: {exc}')\n")
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                         timeout=120)
    refused = [line for line in out.stdout.splitlines() if line.startswith("refused: ")]
    assert refused, out.stdout + out.stderr
    assert refused[0].startswith("refused: the worker processes did not start: worker "
                                 "process "), refused[0]
    assert 'needs its work under `if __name__ == "__main__":`' in refused[0]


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
    before = {f: f.stat().st_mtime_ns for f in chunks.glob("*.parquet")}
    assert len(before) == len(done)
    again = _cli(str(path), "--out", str(target), "--chunk", "2", "--no-report", "--quiet")
    _, err = again.communicate(timeout=240)
    assert again.returncode == 0, err
    assert all(f.stat().st_mtime_ns == t for f, t in before.items())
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


# -- the result directory: rechunking, other versions, the old draws -------------------
def test_a_rerun_with_another_chunk_size_flies_only_the_missing_flights(small, tmp_path):
    path, whole = small
    from swqa_core.campaign.parallel import run_campaign
    spec = load_campaign(path)
    target = CampaignDirectory(tmp_path / "rechunked")
    run_campaign(spec.with_chunk(7), target.path, progress=False)
    assert target.done() == [(0, 7), (7, 14), (14, 21), (21, 28), (28, 35), (35, 40)]
    for stem in ("0000000007-0000000014", "0000000035-0000000040"):
        for suffix in (".parquet", ".npz"):
            (target.chunks / (stem + suffix)).unlink()
    assert target.todo(40, 3) == [(7, 9), (9, 12), (12, 14), (35, 36), (36, 39), (39, 40)]
    kept = {f: f.stat().st_mtime_ns for f in target.chunks.glob("*.parquet")}
    run_campaign(spec.with_chunk(3), target.path, progress=False)
    assert all(f.stat().st_mtime_ns == t for f, t in kept.items())
    assert len(target.done()) == 4 + 6
    assert _rows(target.table()) == whole
    import pyarrow.parquet as pq
    assert _rows(pq.read_table(target.path / "flights.parquet")) == whole


def test_a_directory_of_another_version_is_refused_naming_both(small, tmp_path):
    path, _ = small
    spec = load_campaign(path)
    target = CampaignDirectory(tmp_path / "other")
    target.create(spec, spec.base_scenario())
    stored = yaml.safe_load((target.path / "campaign.yaml").read_text())
    (target.path / "campaign.yaml").write_text(yaml.safe_dump(
        {**stored, "version": "0.1.0+git.0000000"}, sort_keys=False))
    with pytest.raises(ParameterError, match=r"flown by swqa_sil 0\.1\.0\+git\.0000000; this "
                                             r"is 0\.1\.0.*give another directory"):
        target.create(spec, spec.base_scenario())


# The old draws (by position in the file) of this campaign, as version 4469c42 of this
# code computed them: flights 7 and 79 (the second grid cell).
OLD = {"name": "old", "base": "S2", "overrides": {"simulation.duration": 1.0},
       "flights": 40, "seed": 5,
       "vary": {"aircraft.mass": MASS, "aircraft.inertia_y": INERTIA, "aero.model": MODEL,
                "wind.gust.start": {"grid": [1.0, 2.0]},
                "sensors.noise[4]": {"normal": {"mean": 0.005, "std": 0.001,
                                                "truncate": [0.0, 1.0]}},
                "disturbance.amplitude": {"uniform": [-0.5, 0.5], "relative": True}}}
OLD_FLIGHTS = {
    7: {"simulation.seed": 1995653370, "aircraft.mass": 1.6293430460070057,
        "aircraft.inertia_y": 0.04582097576955912, "aero.model": "stall",
        "wind.gust.start": 1.0, "sensors.noise[4]": 0.007399084166592598,
        "disturbance.amplitude": (1.7328036156540199, 0.5776012052180066)},
    79: {"simulation.seed": 2676691260, "aircraft.mass": 1.693057352953799,
         "aircraft.inertia_y": 0.04828582196339624, "aero.model": "stall",
         "wind.gust.start": 2.0, "sensors.noise[4]": 0.004622183455510639,
         "disturbance.amplitude": (0.964957481741747, 0.32165249391391565)}}


def test_a_directory_of_the_old_draws_is_read_as_flown_and_not_resumed(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq
    from swqa_core.campaign.parallel import run_campaign
    spec = campaign_from_mapping(OLD)
    target = CampaignDirectory(tmp_path / "old")
    text = yaml.safe_load(target.describe(spec, spec.base_scenario()))
    text.pop("format")                                   # what that version wrote
    text.update(version="0.1.0+git.4469c42", chunk=40)
    target.chunks.mkdir(parents=True)
    (target.path / "campaign.yaml").write_text(yaml.safe_dump(text, sort_keys=False))
    for i in range(2):                                   # its chunks: NNNNN, 40 flights each
        pq.write_table(pa.table({"flight": list(range(40 * i, 40 * i + 40))}),
                       target.chunks / f"{i:05d}.parquet")
    assert target.done() == [(0, 40), (40, 80)]
    assert target.table()["flight"].to_pylist() == list(range(80))
    for k, expect in OLD_FLIGHTS.items():
        sc = campaign_flight_scenario(target.path, k)
        flat = sc.flat()
        assert sc.simulation.seed == expect["simulation.seed"]
        for key in ("aircraft.mass", "aero.model", "wind.gust.start", "disturbance.amplitude"):
            assert flat[key] == expect[key], (k, key)            # uniform, choice: exact
        # the truncated normals pass through scipy's inverse CDF: to its rounding
        assert flat["aircraft.inertia_y"] == pytest.approx(expect["aircraft.inertia_y"],
                                                           rel=1e-13)
        assert flat["sensors.noise"][4] == pytest.approx(expect["sensors.noise[4]"], rel=1e-13)
    new = plan_flights(spec).overrides(7)
    assert new["aircraft.mass"] != OLD_FLIGHTS[7]["aircraft.mass"]   # the draws did change
    with pytest.raises(ParameterError, match=r"flown by swqa_sil 0\.1\.0\+git\.4469c42 \(format "
                                             r"1: draws by the keys' positions in the file\); "
                                             r"this version \(.*\) draws each key by its name"):
        run_campaign(spec, target.path, progress=False)
