"""What a worker runs, wherever it is (this process, a WorkerPool's process, a Dask
worker): a chunk of flights rebuilt from the text of campaign.yaml alone, and this
package's version for the driver's check."""

import functools
import hashlib

import yaml

from ..scenario import load_scenario
from ..version import project_version
from .engine import DesignCache, fly_flights, series_grid
from .results import chunk_table
from .sampling import plan_flights
from .spec import campaign_from_mapping

__all__ = ["run_chunk", "planned", "flight_scenarios", "worker_version"]

_CACHE = DesignCache()      # a worker's designs, across its chunks


def worker_version():
    """This package's version (version.project_version), as a Dask worker reports it."""
    return project_version()


def planned(text, source="campaign.yaml"):
    """(base Scenario, sampling.FlightPlan) of the campaign stored as ``text``: YAML of
    {campaign: its mapping, base: the resolved base scenario}, as campaign.yaml holds it;
    ``source`` names it in errors. Cached: a worker gets the same text for each chunk."""
    return _planned(hashlib.sha256(text.encode()).hexdigest(), text, source)


@functools.lru_cache(maxsize=8)
def _planned(digest, text, source):
    stored = yaml.safe_load(text)
    base = load_scenario(stored["base"])
    spec = campaign_from_mapping(stored["campaign"], source=source, base=base)
    return base, plan_flights(spec, base.flat())


def flight_scenarios(base, plan, flights):
    """The Scenario of each flight of ``flights`` (a range of indices), or the ValueError
    that refused its values (a flight refused before flying)."""
    scenarios = []
    for k, overrides in zip(flights, plan.overrides_of(flights)):
        try:
            scenarios.append(base.with_values(overrides, source=f"flight {k}"))
        except ValueError as exc:
            scenarios.append(exc)
    return scenarios


def run_chunk(text, start, stop):
    """(table, series) of flights [start, stop) of the campaign whose campaign.yaml is
    ``text`` (results.chunk_table, engine.FlightOutcome.series)."""
    base, plan = planned(text)
    flights = range(start, stop)
    outcome = fly_flights(flight_scenarios(base, plan, flights), _CACHE, series_grid(base))
    return chunk_table(plan, flights, outcome), outcome.series
