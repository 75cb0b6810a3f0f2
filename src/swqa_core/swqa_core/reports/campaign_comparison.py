"""Controllers side by side over campaigns: each law flies the same N flights of each
scenario, paired flight by flight (docs/baselines.md, "Over campaigns").

``campaign_spec(scenario, law)`` is the campaign of one law on one scenario: the
scenario for its duration (CAMPAIGNS) with the law's values
(control.factory.variant_values) as overrides, and the same ``vary`` section, campaign
seed and flight count for every law. The campaign engine draws each key by its name
and gives flight k the simulation.seed seed * 2^32 + k (campaign.sampling), so flight k
of every law has the same plant, the same turbulence and the same sensor noise: the
laws are compared on the same flights.

What varies (UNCERTAINTY): on every scenario the plant's mass, pitch inertia and lift
slope uniformly within +-10 % (config/campaigns/S2_mass_inertia_lift.yaml; the design
stays the paper's aircraft's); on S2_real also the turbulence intensities sigma_u,
sigma_w and the six sensor noise levels within +-50 %, and each flight its own
turbulence and noise realisation (config/campaigns/S2_real_turbulence_noise.yaml). S2,
S2_gust and S2_stall have no turbulence or noise to vary: their flights differ by the
plant only. Each flies for the outcome's JUDGING_HORIZON (10 s); ``S2_real_15s`` is the
campaign of S2_real (the same flights) flown for 15 s, which tells a flight that is
slower to reach level flight from one that never does (CAMPAIGNS).

``fly_campaigns(root)`` flies every law x scenario into ``root/<scenario>/<law>/`` (a
campaign result directory, campaign.results; ``px4:path`` as ``px4_path``), on up to
``processes`` processes, one campaign each; a directory whose flights are all on disk is
left as it is. Only campaign.yaml and the chunk tables are kept
(``campaign.results.prune_to_tables``): the series (chunks/*.npz, 1.2 MB per 200 flights) and the assembled copies of the table
(flights.parquet/.csv) are removed, so ``CampaignDirectory(dir).table()`` reads the
results and ``campaign_flight_scenario(dir, k)`` re-creates any flight.

The report (``comparison_blocks``): per law x scenario the rate of each outcome class
with its Wilson 95 % interval (campaign.report); per baseline the paired difference of
its success rate from lq's, with McNemar's exact test (the two-sided binomial test of
the discordant pairs, scipy.stats.binomtest) and the flights it saved (lq failed, it
succeeded) and lost (lq succeeded, it failed); the controller-neutral metrics' median
and worst over the flown flights.
"""

import json
import math
import os
import time
from pathlib import Path

import numpy as np

from ..campaign.report import mcnemar_exact as mcnemar, rate as _rate
from ..campaign.results import CampaignDirectory
from ..campaign.spec import campaign_from_mapping
from ..control.factory import variant_values
from ..analysis.docblocks import markdown_table
from ..analysis.outcome import JUDGING_HORIZON, OUTCOMES, REFUSED

__all__ = ["LAWS", "CAMPAIGNS", "SCENARIOS", "FLIGHTS", "SEED", "UNCERTAINTY", "campaign_spec",
           "campaign_directory", "fly_campaigns", "load_results", "paired",
           "mcnemar", "outcome_table", "paired_table", "metrics_table", "flying_table",
           "comparison_blocks", "FLYING_RECORD"]

LAWS = ("lq", "px4", "px4:path", "ardupilot", "ardupilot:path")
# {campaign name: (scenario, duration [s])}: each scenario over the outcome's horizon, and
# S2_real over 15 s too (what the 10 s judge as incomplete, whether it is merely slower).
CAMPAIGNS = {"S2": ("S2", JUDGING_HORIZON), "S2_gust": ("S2_gust", JUDGING_HORIZON),
             "S2_stall": ("S2_stall", JUDGING_HORIZON), "S2_real": ("S2_real", JUDGING_HORIZON),
             "S2_real_15s": ("S2_real", 15.0)}
SCENARIOS = tuple(CAMPAIGNS)
FLIGHTS = 200
SEED = 1
FLYING_RECORD = "flying.json"       # root/flying.json: how the campaigns were flown

_PLANT = {
    "aircraft.mass": {"uniform": [-0.10, 0.10], "relative": True},
    "aircraft.inertia_y": {"uniform": [-0.10, 0.10], "relative": True},
    "aircraft.aero.CL1": {"uniform": [-0.10, 0.10], "relative": True},
}
_TURBULENCE_NOISE = {
    "wind.dryden.sigma_u": {"uniform": [-0.5, 0.5], "relative": True},
    "wind.dryden.sigma_w": {"uniform": [-0.5, 0.5], "relative": True},
    "sensors.noise": {"uniform": [-0.5, 0.5], "relative": True},
}
# {scenario: vary section}: the plant everywhere; turbulence and noise where they exist.
UNCERTAINTY = {"S2": _PLANT, "S2_gust": _PLANT, "S2_stall": _PLANT,
               "S2_real": {**_PLANT, **_TURBULENCE_NOISE}}


def _folder(law):
    return law.replace(":", "_")


def campaign_directory(root, scenario, law):
    """root/<scenario>/<law> (``scenario``: a name of CAMPAIGNS; ``px4:path`` as
    ``px4_path``)."""
    return Path(root) / scenario / _folder(law)


def campaign_spec(scenario, law, flights=FLIGHTS, seed=SEED):
    """The CampaignSpec of ``law`` on ``scenario``, a name of CAMPAIGNS (module
    docstring): one chunk of all its flights."""
    base, duration = CAMPAIGNS[scenario]
    vary = UNCERTAINTY[base]
    what = "mass, I_y and C_L1 within +-10 %"
    if "sensors.noise" in vary:
        what += ", sigma_u, sigma_w and the sensor noise within +-50 %, a new turbulence " \
                "and noise realisation per flight"
    return campaign_from_mapping({
        "name": f"compare_{scenario}_{_folder(law)}",
        "description": f"{base} flown by {law} for {duration:g} s: {what} "
                       f"(the same flights for every law)",
        "base": base,
        "overrides": {"simulation.duration": duration, **variant_values(law)},
        "flights": flights, "seed": seed, "chunk": flights,
        "vary": {k: dict(v) for k, v in vary.items()}})


def _fly_one_campaign(job):
    """(scenario, law, wall time [s] or None when already on disk) of one campaign."""
    root, scenario, law, flights, seed = job
    from ..campaign.parallel import run_stored_campaign
    spec = campaign_spec(scenario, law, flights, seed)
    return scenario, law, run_stored_campaign(spec, campaign_directory(root, scenario, law))


def _one_thread():
    os.environ["OMP_NUM_THREADS"] = "1"     # engine.default_threads: lq's batches


def fly_campaigns(root, laws=LAWS, scenarios=SCENARIOS, flights=FLIGHTS, seed=SEED,
                  processes=2, say=print):
    """Fly every law x scenario into ``root`` (module docstring), ``processes`` campaigns
    at a time, each in a process of its own flying on one thread; writes
    root/flying.json (the wall time of this run and of each campaign flown) and returns
    its mapping."""
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    jobs = [(str(root), s, law, flights, seed) for s in scenarios for law in laws]
    # The baselines first (a flight each, seconds apart), lq's batched flights last.
    jobs.sort(key=lambda j: j[2] == "lq")
    started = time.perf_counter()
    walls = {}
    if processes <= 1:
        _one_thread()
        results = map(_fly_one_campaign, jobs)
        for scenario, law, wall in results:
            walls[f"{scenario}/{law}"] = wall
            say(f"  {scenario:9s} {law:15s} " + ("on disk" if wall is None else f"{wall:.1f} s"))
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor
        context = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(processes, mp_context=context,
                                 initializer=_one_thread) as pool:
            for scenario, law, wall in pool.map(_fly_one_campaign, jobs):
                walls[f"{scenario}/{law}"] = wall
                say(f"  {scenario:9s} {law:15s} "
                    + ("on disk" if wall is None else f"{wall:.1f} s"))
    elapsed = time.perf_counter() - started
    file = root / FLYING_RECORD
    old = json.loads(file.read_text()) if file.is_file() else {}
    flown = {k: round(v, 1) for k, v in walls.items() if v is not None}
    if not flown:
        return old
    # A run that found some campaigns on disk adds its wall time to the earlier runs'.
    record = {"flights": flights, "seed": seed, "processes": processes,
              "cpu": os.cpu_count(), "runs": old.get("runs", 0) + 1,
              "wall_s": round(old.get("wall_s", 0.0) + elapsed, 1),
              "campaigns_s": {**old.get("campaigns_s", {}), **flown}}
    file.write_text(json.dumps(record, indent=2) + "\n")
    return record


# -- the report: from the stored tables alone ------------------------------------------
_PAIRED_COLUMNS = ("flight", "seed")


def load_results(root, laws=LAWS, scenarios=SCENARIOS):
    """{(scenario, law): {column: array}} of the stored tables, each checked to be the
    same flights (flight, seed and every varied value) as lq's on its scenario;
    FileNotFoundError for a campaign not on disk, ValueError for flights that differ."""
    out = {}
    for scenario in scenarios:
        for law in laws:
            directory = campaign_directory(root, scenario, law)
            table = CampaignDirectory(directory).table()
            if table is None:
                raise FileNotFoundError(f"{directory}: no flights on disk: swqa-compare "
                                        f"--campaign flies it")
            spec, base, _ = CampaignDirectory(directory).open()
            data = {k: np.array(v, dtype=object if k in ("outcome", "criteria", "reasons",
                                                         "tracking_ok") else None)
                    for k, v in table.to_pydict().items()}
            data["_varied"] = tuple(c for d in spec.vary for c in d.columns(base.flat()))
            out[(scenario, law)] = data
        reference = out[(scenario, laws[0])]
        for law in laws[1:]:
            data = out[(scenario, law)]
            same = data["_varied"] == reference["_varied"] and all(
                np.array_equal(data[c], reference[c])
                for c in _PAIRED_COLUMNS + reference["_varied"])
            if not same:
                raise ValueError(f"{scenario}: the flights of {law} are not those of "
                                 f"{laws[0]} (flight, seed or varied values differ)")
    return out


def paired(reference, other):
    """The paired comparison of the success of ``other`` against ``reference`` (two
    tables of the same flights; refused flights of either left out): {n, reference,
    other (success counts), saved (reference failed, other succeeded), lost (reference
    succeeded, other failed), difference (of the success rates), p (McNemar, exact)}."""
    flew = (reference["outcome"] != REFUSED) & (other["outcome"] != REFUSED)
    a = reference["outcome"][flew] == "success"
    b = other["outcome"][flew] == "success"
    saved, lost = int((~a & b).sum()), int((a & ~b).sum())
    n = int(flew.sum())
    return {"n": n, "reference": int(a.sum()), "other": int(b.sum()), "saved": saved,
            "lost": lost, "difference": (saved - lost) / n if n else math.nan,
            "p": mcnemar(saved, lost)}


def _rates(data):
    outcome = data["outcome"]
    flown = int((outcome != REFUSED).sum())
    return flown, {c: _rate(int((outcome == c).sum()), flown) for c in OUTCOMES}


def outcome_table(results, laws=LAWS, scenarios=SCENARIOS):
    """One row per scenario x law: the flown flights and each class's rate with its
    Wilson 95 % interval (the one-sided bound at 0 events)."""
    rows = []
    for scenario in scenarios:
        for law in laws:
            flown, rates = _rates(results[(scenario, law)])
            rows.append([scenario, law, flown, *(_rate_cell(rates[c]) for c in OUTCOMES)])
    return markdown_table(["scenario", "law", "flown", *OUTCOMES], rows)


def _rate_cell(r):
    """'k = p% [lo, hi]', or '0 (< u%)' (the n is the row's)."""
    if not r["n"]:
        return "-"
    if r["count"] == 0:
        return f"0 (< {r['upper']:.1%})"
    lo, hi = r["interval"]
    return f"{r['count']} = {r['rate']:.1%} [{lo:.1%}, {hi:.1%}]"


def _p_text(p):
    return "1" if p >= 0.9995 else f"{p:.3f}" if p >= 0.001 else f"{p:.1e}"


def paired_table(results, laws=LAWS, scenarios=SCENARIOS):
    """One row per scenario x baseline: the success of lq and of the baseline on the same
    flights, the baseline's saved and lost flights, the difference of the success rates
    and McNemar's exact p."""
    rows = []
    for scenario in scenarios:
        reference = results[(scenario, laws[0])]
        for law in laws[1:]:
            d = paired(reference, results[(scenario, law)])
            rows.append([scenario, law, d["n"], d["reference"], d["other"], d["saved"],
                         d["lost"], f"{100 * d['difference']:+.1f}", _p_text(d["p"])])
    return markdown_table(["scenario", f"baseline (vs {laws[0]})", "pairs",
                           f"{laws[0]} success", "baseline success",
                           "saved", "lost", "difference [points]", "McNemar p"], rows)


# (column, header, worst: 'max' | 'abs' (largest |x|) | 'far' (farthest from V_N), format)
_METRICS = (("altitude_lost", "alt. lost [m]", "max", "{:.2f}"),
            ("time_to_level", "t to level [s]", "max", "{:.2f}"),
            ("alpha_abs_max_deg", "peak abs alpha [deg]", "max", "{:.1f}"),
            ("alpha_abs_max_after_0_5s_deg", "after 0.5 s [deg]", "max", "{:.1f}"),
            ("stall_time", "t above alpha0 [s]", "max", "{:.2f}"),
            ("max_thrust_over_weight", "max F/W", "max", "{:.2f}"),
            ("final_speed", "final V [m/s]", "far", "{:.2f}"),
            ("final_gamma_deg", "final Gamma [deg]", "abs", "{:.2f}"))


def _median_worst(values, worst, fmt, target):
    """'median / worst' of a metric over the flown flights; time_to_level's NaN (never
    level) counts as never (infinite)."""
    values = np.asarray(values, dtype=float)
    if not values.size:
        return "-"
    median = float(np.median(values))
    if worst == "max":
        w = float(np.max(values))
    elif worst == "abs":
        w = float(values[np.argmax(np.abs(values))])
    else:
        w = float(values[np.argmax(np.abs(values - target))])

    def text(v):
        return "never" if math.isinf(v) else "nan" if math.isnan(v) else fmt.format(v)
    return f"{text(median)} / {text(w)}"


def _column(data, column):
    """A metric's (F,) floats; ``alpha_abs_max_after_0_5s_deg``: the largest |alpha| from
    0.5 s on (the first half second starts from hover, near zero airspeed, where
    turbulence turns the airflow's direction all round)."""
    if column == "alpha_abs_max_after_0_5s_deg":
        return np.maximum(np.abs(data["alpha_min_after_0_5s_deg"].astype(float)),
                          np.abs(data["alpha_max_after_0_5s_deg"].astype(float)))
    return data[column].astype(float)


def metrics_table(results, laws=LAWS, scenarios=SCENARIOS, target=15.0):
    """One row per scenario x law: each controller-neutral metric's median / worst over
    the flown flights (worst: the largest; final V: the farthest from ``target``, the
    path's V_N; final Gamma: the largest |Gamma|). A flight that never reached level flight
    has the time to level 'never'."""
    rows = []
    for scenario in scenarios:
        for law in laws:
            data = results[(scenario, law)]
            flew = data["outcome"] != REFUSED
            cells = []
            for column, _, worst, fmt in _METRICS:
                values = _column(data, column)[flew]
                if column == "time_to_level":
                    values = np.where(np.isnan(values), math.inf, values)
                else:
                    values = values[np.isfinite(values)]
                cells.append(_median_worst(values, worst, fmt, target))
            rows.append([scenario, law, *cells])
    return markdown_table(["scenario", "law", *(h for _, h, _, _ in _METRICS)], rows)


def flying_table(root, laws=LAWS, scenarios=SCENARIOS):
    """What was flown (per scenario: flights per law, seed, the varied keys) and the
    wall time of root/flying.json."""
    file = Path(root) / FLYING_RECORD
    record = json.loads(file.read_text()) if file.is_file() else {}
    times = record.get("campaigns_s", {})
    rows = []
    for scenario in scenarios:
        spec, _, _ = CampaignDirectory(campaign_directory(root, scenario, laws[0])).open()
        vary = ", ".join(f"`{d.key}` {100 * d.params[0]:+g}..{100 * d.params[1]:+g} %"
                         for d in spec.vary)
        flown = [times.get(f"{scenario}/{law}") for law in laws]
        rows.append([scenario, spec.base, spec.total, spec.seed,
                     f"{spec.overrides['simulation.duration']:g}",
                     "-" if None in flown else f"{sum(flown):.0f}", vary])
    lines = markdown_table(["campaign", "scenario", "flights per law", "campaign seed",
                            "duration [s]", "flying [s]",
                            "varied (uniform, relative to the scenario's value)"], rows)
    if record:
        total = len(laws) * sum(r[2] for r in rows)
        lines += ["", f"{total} flights in {record['wall_s']:.0f} s of wall time "
                      f"({record['wall_s'] / 60:.1f} min; {record['runs']} run(s)), "
                      f"{record['processes']} campaigns at a time on a {record['cpu']}-core "
                      f"machine, nice 10, shared with other work; flying: the wall times "
                      f"of the campaign's {len(laws)} laws added (each on one process)."]
    return lines


def comparison_blocks(root, laws=LAWS, scenarios=SCENARIOS):
    """The generated blocks of docs/baselines.md, from the stored tables of ``root``."""
    results = load_results(root, laws, scenarios)
    return {"campaign_flying": flying_table(root, laws, scenarios),
            "campaign_outcomes": outcome_table(results, laws, scenarios),
            "campaign_paired": paired_table(results, laws, scenarios),
            "campaign_metrics": metrics_table(results, laws, scenarios)}
