"""Running a campaign's chunks: in this process, on worker processes of this machine
(pool.py), or on an existing Dask scheduler (on_dask.py); resumable.

A chunk is a range of flight indices. ``run_chunk`` (worker.py: what a worker runs)
rebuilds the flights from the text of campaign.yaml alone (the spec, the resolved base:
every flight's values and seed follow from them, sampling.py, and only the chunk's are
computed), flies them (engine.fly_flights) and returns the chunk's table and series;
the driver writes each to the result directory as it arrives. A chunk's flights are the
same whoever flies it and whatever else is in its chunk, so the table does not depend on
the number of workers, nor on the chunking. Chunks already on disk are not flown again:
a campaign stopped half-way continues from its finished chunks when started again (with
any chunk size). Ctrl-C (KeyboardInterrupt) gives CampaignStopped: "stopped after K of N
chunks".
"""

import shutil
import sys
import time
from pathlib import Path

from .faults import CampaignError, CampaignStopped, Tally
from .on_dask import DASK_TIMEOUT, run_on_dask
from .pool import WorkerPool, run_on_pool
from .results import CampaignDirectory, holds_finished, prune_to_tables
from .worker import run_chunk, worker_version

__all__ = ["run_chunk", "run_campaign", "Progress", "CampaignError", "CampaignStopped",
           "WorkerPool", "worker_version", "run_stored_campaign", "DASK_TIMEOUT"]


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

    def advance(self, flights, done, chunks):
        """``flights`` more flown; ``done`` of ``chunks`` chunks on disk now."""
        self.count += flights
        if self.bar is not None:
            self.bar.update(flights)
            return
        elapsed = time.perf_counter() - self.started
        print(f"{self.label}: chunk {done}/{chunks} done, {self.count}/{self.total} "
              f"flights ({elapsed:.1f} s)", file=self.stream, flush=True)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def run_campaign(spec, directory, workers=0, address=None, progress=True,
                 timeout=DASK_TIMEOUT, pool=None):
    """Fly every flight of CampaignSpec ``spec`` not yet in ``directory`` (a path), in
    chunks of ``spec.chunk``, then write flights.parquet and flights.csv; returns the
    CampaignDirectory.

    Parameters
    ----------
    workers : int
        0 runs in this process; N > 0 starts a WorkerPool of N worker processes (one
        thread each), closed on return.
    address : str or None
        A Dask scheduler address (tcp://host:port): submit there instead.
    pool : WorkerPool or None
        An open WorkerPool to run on instead (left open: swqa-tune's).
    progress : bool
        Print the progress on stderr (module Progress).
    timeout : float, s
        How long to wait for a Dask scheduler to answer, for a worker to appear, and
        without any worker, before failing (CampaignError).

    Raises
    ------
    ParameterError
        The directory cannot hold this campaign (results.CampaignDirectory.create).
    CampaignError
        A worker's or Dask's fault (pool.py, on_dask.py); CampaignStopped on
        KeyboardInterrupt.
    """
    out = CampaignDirectory(directory)
    out.create(spec, spec.base_scenario())
    text = (out.path / "campaign.yaml").read_text()
    done = out.done()
    todo = out.todo(spec.total, spec.chunk)
    tally = Tally(len(done), len(done) + len(todo))
    bar = Progress(spec.total, sum(b - a for a, b in done), stream=sys.stderr) \
        if progress else None

    def store(flights, result):
        out.write_chunk(flights, *result)
        tally.done += 1
        if bar is not None:
            bar.advance(flights[1] - flights[0], tally.done, tally.chunks)

    try:
        if not todo:
            pass
        elif pool is not None:
            run_on_pool(text, todo, store, pool, tally)
        elif address is not None:
            run_on_dask(text, todo, store, address, timeout, tally)
        elif workers:
            with WorkerPool(workers) as own:
                run_on_pool(text, todo, store, own, tally)
        else:
            for flights in todo:
                store(flights, run_chunk(text, *flights))
    except KeyboardInterrupt:           # counted on disk: it may come in a chunk's writing
        raise CampaignStopped(len(out.done()), tally.chunks) from None
    finally:
        if bar is not None:
            bar.close()
    out.assemble()
    return out


def run_stored_campaign(spec, directory):
    """A campaign kept in the repository (a doc's): fly ``spec`` into ``directory`` in
    this process unless every flight is there already (another campaign's directory:
    ParameterError; a partial one is flown anew, whole), then prune it to its tables
    (results.prune_to_tables). The wall time [s] of the flying; None when on disk."""
    directory = Path(directory)
    if holds_finished(directory, spec):
        return None
    if directory.exists():
        shutil.rmtree(directory)
    started = time.perf_counter()
    run_campaign(spec, directory, workers=0, progress=False)
    elapsed = time.perf_counter() - started
    prune_to_tables(directory)
    return elapsed
