"""Controllers side by side over campaigns: each law flies the same N flights of each
scenario, paired flight by flight (docs/baselines.md, "Over campaigns").

``campaign_spec(scenario, law)`` is the campaign of one law on one scenario: the
scenario for JUDGING_HORIZON with the law's values (control.factory.variant_values) as
overrides, and the same ``vary`` section, campaign seed and flight count for every law.
The campaign engine draws each key by its name and gives flight k the simulation.seed
seed * 2^32 + k (campaign.sampling), so flight k of every law has the same plant, the
same turbulence and the same sensor noise: the laws are compared on the same flights.

What varies (UNCERTAINTY): on every scenario the plant's mass, pitch inertia and lift
slope uniformly within +-10 % (config/campaigns/S2_mass_inertia_lift.yaml; the design
stays the paper's aircraft's); on S2_real also the turbulence intensities sigma_u,
sigma_w and the six sensor noise levels within +-50 %, and each flight its own
turbulence and noise realisation (config/campaigns/S2_real_turbulence_noise.yaml). S2,
S2_gust and S2_stall have no turbulence or noise to vary: their flights differ by the
plant only.

``fly_campaigns(root)`` flies every law x scenario into ``root/<scenario>/<law>/`` (a
campaign result directory, campaign.results; ``px4:path`` as ``px4_path``), on up to
``processes`` processes, one campaign each; a directory whose flights are all on disk is
left as it is. Only campaign.yaml and the chunk tables are kept (``prune``): the series
(chunks/*.npz, 1.2 MB per 200 flights) and the assembled copies of the table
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
import shutil
import time
from pathlib import Path

import numpy as np

from ..campaign.report import _rate, rate_text
from ..campaign.results import CampaignDirectory
from ..campaign.spec import campaign_from_mapping
from ..control.factory import variant_values
from .docblocks import markdown_table
from .outcome import JUDGING_HORIZON, OUTCOMES, REFUSED

__all__ = ["LAWS", "SCENARIOS", "FLIGHTS", "SEED", "UNCERTAINTY", "campaign_spec",
           "campaign_directory", "fly_campaigns", "prune", "FLYING_RECORD"]

LAWS = ("lq", "px4", "px4:path", "ardupilot", "ardupilot:path")
SCENARIOS = ("S2", "S2_gust", "S2_stall", "S2_real")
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
    """root/<scenario>/<law> (``px4:path`` as ``px4_path``)."""
    return Path(root) / scenario / _folder(law)


def campaign_spec(scenario, law, flights=FLIGHTS, seed=SEED):
    """The CampaignSpec of ``law`` on ``scenario`` (module docstring): one chunk of all
    its flights."""
    vary = UNCERTAINTY[scenario]
    what = "mass, I_y and C_L1 within +-10 %"
    if "sensors.noise" in vary:
        what += ", sigma_u, sigma_w and the sensor noise within +-50 %, a new turbulence " \
                "and noise realisation per flight"
    return campaign_from_mapping({
        "name": f"compare_{scenario}_{_folder(law)}",
        "description": f"{scenario} flown by {law} for {JUDGING_HORIZON:g} s: {what} "
                       f"(the same flights for every law)",
        "base": scenario,
        "overrides": {"simulation.duration": JUDGING_HORIZON, **variant_values(law)},
        "flights": flights, "seed": seed, "chunk": flights,
        "vary": {k: dict(v) for k, v in vary.items()}})


def prune(directory):
    """Keep campaign.yaml and chunks/*.parquet of a finished result directory."""
    directory = Path(directory)
    for name in ("flights.parquet", "flights.csv"):
        (directory / name).unlink(missing_ok=True)
    for npz in (directory / "chunks").glob("*.npz"):
        npz.unlink()


def _complete(directory, total):
    out = CampaignDirectory(directory)
    if not (out.path / "campaign.yaml").is_file():
        return False
    return sum(b - a for a, b in out.done()) == total


def _fly_one_campaign(job):
    """(scenario, law, wall time [s] or None when already on disk) of one campaign."""
    root, scenario, law, flights, seed = job
    from ..campaign.parallel import run_campaign
    spec = campaign_spec(scenario, law, flights, seed)
    directory = campaign_directory(root, scenario, law)
    if _complete(directory, spec.total):
        return scenario, law, None
    if directory.exists():
        shutil.rmtree(directory)     # a partial run: fly it whole again (one chunk)
    started = time.perf_counter()
    run_campaign(spec, directory, workers=0, progress=False)
    elapsed = time.perf_counter() - started
    prune(directory)
    return scenario, law, elapsed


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
