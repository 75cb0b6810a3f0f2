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

__all__ = ["run_chunk", "worker_version"]

_CACHE = DesignCache()      # a worker's designs, across its chunks


def worker_version():
    """This package's version (version.project_version), as a Dask worker reports it."""
    return project_version()


@functools.lru_cache(maxsize=4)
def _campaign(text_hash, text):
    stored = yaml.safe_load(text)
    base = load_scenario(stored["base"])
    spec = campaign_from_mapping(stored["campaign"], source="campaign.yaml", base=base)
    return base, plan_flights(spec, base.flat())


def run_chunk(text, start, stop):
    """(table, series) of flights [start, stop) of the campaign whose campaign.yaml is
    ``text`` (results.chunk_table, engine.FlightOutcome.series)."""
    base, plan = _campaign(hashlib.sha256(text.encode()).hexdigest(), text)
    flights = range(start, stop)
    scenarios = []
    for k, overrides in zip(flights, plan.overrides_of(flights)):
        try:
            scenarios.append(base.with_values(overrides, source=f"flight {k}"))
        except ValueError as exc:
            scenarios.append(exc)
    outcome = fly_flights(scenarios, _CACHE, series_grid(base))
    return chunk_table(plan, flights, outcome), outcome.series
