"""Running a campaign's chunks: in this process, on a Dask LocalCluster of worker
processes, or on an existing Dask scheduler; resumable.

A chunk is a range of flight indices. ``run_chunk`` (what a worker runs) rebuilds the
flights from the text of campaign.yaml alone (the spec, the resolved base: every flight's
values and seed follow from them, sampling.py), flies them (engine.fly_flights) and
returns the chunk's table and series; the driver writes each to the result directory as
it arrives. A chunk's flights are the same whoever flies it and whatever else is in its
chunk, so the table does not depend on the number of workers, nor on the chunking.
Chunks already on disk are not flown again: a campaign killed half-way continues from
its finished chunks when started again.
"""

import functools
import hashlib
import sys
import time

import yaml

from ..scenario import load_scenario
from .engine import DesignCache, fly_flights, series_grid
from .results import CampaignDirectory, chunk_table
from .sampling import plan_flights
from .spec import campaign_from_mapping

__all__ = ["run_chunk", "run_campaign", "Progress"]

_CACHE = DesignCache()      # a worker's designs, across its chunks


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
    scenarios = []
    for k in range(start, stop):
        try:
            scenarios.append(base.with_values(plan.overrides(k), source=f"flight {k}"))
        except ValueError as exc:
            scenarios.append(exc)
    outcome = fly_flights(scenarios, _CACHE, series_grid(base))
    return chunk_table(plan, range(start, stop), outcome), outcome.series


class Progress:
    """A tqdm bar on a terminal, plain lines otherwise (one per chunk)."""

    def __init__(self, total, done, stream=sys.stderr, label="swqa-campaign"):
        self.total, self.count, self.stream, self.label = total, done, stream, label
        self.started = time.perf_counter()
        self.bar = None
        if stream.isatty():
            from tqdm import tqdm
            self.bar = tqdm(total=total, initial=done, unit="flight", file=stream,
                            desc=label, dynamic_ncols=True)

    def advance(self, flights, chunk, chunks):
        self.count += flights
        if self.bar is not None:
            self.bar.update(flights)
            return
        elapsed = time.perf_counter() - self.started
        print(f"{self.label}: chunk {chunk + 1}/{chunks} done, {self.count}/{self.total} "
              f"flights ({elapsed:.1f} s)", file=self.stream, flush=True)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def run_campaign(spec, directory, workers=0, address=None, progress=True):
    """Fly every chunk of CampaignSpec ``spec`` not yet in ``directory`` (a path), then
    write flights.parquet and flights.csv; returns the CampaignDirectory.

    workers : 0 runs in this process; N > 0 starts a Dask LocalCluster of N worker
        processes (one thread each, on 127.0.0.1, no dashboard), closed on return.
    address : a Dask scheduler address (tcp://host:port): submit there instead.
    """
    out = CampaignDirectory(directory)
    out.create(spec, spec.base_scenario())
    text = (out.path / "campaign.yaml").read_text()
    ranges = out.ranges(spec.total, spec.chunk)
    todo = [i for i in range(len(ranges)) if i not in out.done()]
    bar = Progress(spec.total, sum(ranges[i][1] - ranges[i][0] for i in range(len(ranges))
                                   if i not in todo), stream=sys.stderr) if progress else None

    def store(i, result):
        out.write_chunk(i, *result)
        if bar is not None:
            bar.advance(ranges[i][1] - ranges[i][0], i, len(ranges))

    try:
        if not todo:
            pass
        elif address is None and not workers:
            for i in todo:
                store(i, run_chunk(text, *ranges[i]))
        else:
            _run_dask(text, ranges, todo, store, workers, address)
    finally:
        if bar is not None:
            bar.close()
    out.assemble()
    return out


def _run_dask(text, ranges, todo, store, workers, address):
    import logging

    from dask.distributed import Client, LocalCluster, as_completed

    if address is not None:
        with Client(address) as client:
            _submit(client, text, ranges, todo, store, as_completed)
        return
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      host="127.0.0.1", dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        _submit(client, text, ranges, todo, store, as_completed)


def _submit(client, text, ranges, todo, store, as_completed):
    futures = {client.submit(run_chunk, text, *ranges[i], key=f"swqa-chunk-{i}-"
                             f"{hashlib.sha256(text.encode()).hexdigest()[:12]}",
                             pure=False): i for i in todo}
    for future in as_completed(futures):
        store(futures[future], future.result())
