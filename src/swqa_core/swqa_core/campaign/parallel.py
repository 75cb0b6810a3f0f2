"""Running a campaign's chunks: in this process, on worker processes of this machine
(a process pool), or on an existing Dask scheduler; resumable.

A chunk is a range of flight indices. ``run_chunk`` (what a worker runs) rebuilds the
flights from the text of campaign.yaml alone (the spec, the resolved base: every flight's
values and seed follow from them, sampling.py, and only the chunk's are computed), flies
them (engine.fly_flights) and returns the chunk's table and series; the driver writes
each to the result directory as it arrives. A chunk's flights are the same whoever flies
it and whatever else is in its chunk, so the table does not depend on the number of
workers, nor on the chunking. Chunks already on disk are not flown again: a campaign
stopped half-way continues from its finished chunks when started again (with any chunk
size).

``--workers N`` runs on a ``WorkerPool``: N processes of the standard library's
ProcessPoolExecutor, not a Dask LocalCluster, whose scheduler, nannies and worker
start-up cost about 5 s more on 10 000 flights (docs/campaigns.md, T2). A worker that
dies fails the campaign in one line (CampaignError: which process, how, and that a
rerun resumes).

On Dask, the driver holds at most ``2 x threads`` chunks in flight (at least 4), and
fails with a CampaignError (one line: what happened, and that a rerun resumes) rather
than hang or print a traceback:

    the scheduler cannot be reached         within ``timeout`` (--dask-timeout)
    the scheduler has no worker             within ``timeout``
    a worker cannot import this package,    checked on every worker before anything is
    or runs another version of it           submitted (``worker_version``)
    a chunk's workers keep dying            KilledWorker (after the scheduler's
                                            distributed.scheduler.allowed-failures)
    no workers left                         for ``timeout``
    the scheduler is lost                   the client's futures are cancelled
Ctrl-C (KeyboardInterrupt) gives CampaignStopped: "stopped after K of N chunks".
"""

import collections
import concurrent.futures
import contextlib
import functools
import hashlib
import multiprocessing
import os
import shutil
import signal
import sys
import threading
import time
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import yaml

from ..errors import ParameterError, SwqaError
from ..scenario import load_scenario
from ..version import project_version
from .engine import DesignCache, fly_flights, series_grid
from .results import CampaignDirectory, chunk_table, holds_finished, prune_to_tables
from .sampling import plan_flights
from .spec import campaign_from_mapping

__all__ = ["run_chunk", "run_campaign", "Progress", "CampaignError", "CampaignStopped",
           "WorkerPool", "worker_version", "run_stored_campaign", "DASK_TIMEOUT"]

DASK_TIMEOUT = 10.0         # [s] default of --dask-timeout
_POLL = 0.5                 # [s] how often the driver looks at the scheduler while waiting
_CACHE = DesignCache()      # a worker's designs, across its chunks
# What each Dask worker evaluates before chunks are submitted: this package's version.
# An expression for builtins.eval, so that a worker without the package can run it (a
# function of this package would not even unpickle there) and say so.
_PROBE = ("__import__('swqa_core.campaign.parallel', fromlist=['worker_version'])"
          ".worker_version()")


class CampaignError(SwqaError):
    """A campaign that could not finish (a Dask fault); the message is one line: what
    happened, and how to go on."""


class CampaignStopped(CampaignError):
    """A campaign stopped by Ctrl-C: ``done`` of ``chunks`` chunks are on disk."""

    def __init__(self, done, chunks):
        super().__init__(f"stopped after {done} of {chunks} chunks; run the same command "
                         f"again to resume")
        self.done, self.chunks = done, chunks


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


class _Tally:
    """Chunks on disk of all, for the messages."""

    def __init__(self, done, chunks):
        self.done, self.chunks = done, chunks

    def resume(self):
        return (f"{self.done} of {self.chunks} chunks are on disk: run the same command "
                f"again to resume")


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
        A Dask fault (module docstring); CampaignStopped on KeyboardInterrupt.
    """
    out = CampaignDirectory(directory)
    out.create(spec, spec.base_scenario())
    text = (out.path / "campaign.yaml").read_text()
    done = out.done()
    todo = out.todo(spec.total, spec.chunk)
    tally = _Tally(len(done), len(done) + len(todo))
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
            _run_pool(text, todo, store, pool, tally)
        elif address is not None:
            _run_dask(text, todo, store, address, timeout, tally)
        elif workers:
            with WorkerPool(workers) as own:
                _run_pool(text, todo, store, own, tally)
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


class WorkerPool:
    """``workers`` processes of this machine that run tasks (chunks, swqa-tune's
    candidates): a concurrent.futures ProcessPoolExecutor whose processes are started
    by 'spawn' (a fresh interpreter: no lock, thread or numba state of the driver is
    inherited). Each flies on one thread (OMP_NUM_THREADS=1, engine.default_threads)
    and ignores SIGINT: a terminal's Ctrl-C reaches the whole process group, and only
    the driver is to answer it. They are started on entering, with SIGINT ignored
    meanwhile (kept through exec: no interrupt can reach one before its initializer).
    Leaving waits for them, or, on an exception (Ctrl-C, a fault), terminates them.

    ``submit(function, *args)`` gives a concurrent.futures.Future; ``failure(exc)`` the
    one-line account of a task's BrokenProcessPool (which process died, and how).
    """

    def __init__(self, workers):
        if workers < 1:
            raise ValueError("a WorkerPool needs at least one worker")
        self.workers = workers
        self._executor, self._processes = None, []

    def __enter__(self):
        before = set(multiprocessing.active_children())
        self._executor = concurrent.futures.ProcessPoolExecutor(
            self.workers, mp_context=multiprocessing.get_context("spawn"),
            initializer=_worker_started)
        with _sigint_ignored():
            # one task per worker: the executor starts a process per task while none is
            # idle, so every worker starts here
            started = [self._executor.submit(os.getpid) for _ in range(self.workers)]
        self._processes = [p for p in multiprocessing.active_children() if p not in before]
        try:
            for future in started:
                future.result()
        except BrokenProcessPool as exc:
            # what a worker prints (the usual cause: a script that starts a pool when it
            # is imported, without `if __name__ == "__main__":`) is on stderr already
            reason = self.failure(exc)
            self.terminate()
            raise CampaignError(f"the worker processes did not start: {reason}; a script "
                                f"that runs flights on worker processes needs its work "
                                f"under `if __name__ == \"__main__\":` (each worker imports "
                                f"the main module)") from None
        except BaseException:
            self.terminate()
            raise
        return self

    def submit(self, function, *args):
        return self._executor.submit(function, *args)

    def failure(self, exc):
        """What became of the pool's processes, after BrokenProcessPool ``exc``."""
        for p in self._processes:       # the executor stops the others: wait for it
            p.join(timeout=10)
        dead = [p for p in self._processes if p.exitcode not in (None, 0)]
        # the executor ends the survivors with SIGTERM: a death of another kind first
        dead.sort(key=lambda p: p.exitcode == -signal.SIGTERM)
        if not dead:
            return f"a worker process died ({_line(exc)})"
        p = dead[0]
        how = (f"killed by {signal.Signals(-p.exitcode).name}" if p.exitcode < 0 else
               f"exit status {p.exitcode}")
        return f"worker process {p.pid} died ({how})"

    def terminate(self):
        """Stop every worker now (SIGTERM), their tasks abandoned."""
        if self._executor is None:
            return
        self._executor.shutdown(wait=False, cancel_futures=True)
        for p in self._processes:
            if p.is_alive():
                p.terminate()
        for p in self._processes:
            p.join(timeout=10)
        self._executor = None

    def __exit__(self, exc_type, *rest):
        if exc_type is None:
            self._executor.shutdown(wait=True)
            self._executor = None
        else:
            self.terminate()
        return False


def _worker_started():
    """A WorkerPool process's initializer (class docstring)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.environ["OMP_NUM_THREADS"] = "1"


def _run_pool(text, todo, store, pool, tally):
    """Fly the chunks ``todo`` on WorkerPool ``pool``, ``2 x workers`` at a time, and
    store each as it completes; CampaignError when a worker dies or a chunk fails."""
    queue = collections.deque(todo)
    pending = {}
    while queue or pending:
        while queue and len(pending) < 2 * pool.workers:
            start, stop = queue.popleft()
            pending[pool.submit(run_chunk, text, start, stop)] = (start, stop)
        finished, _ = concurrent.futures.wait(
            pending, return_when=concurrent.futures.FIRST_COMPLETED)
        for future in finished:
            start, stop = pending.pop(future)
            try:
                result = future.result()
            except BrokenProcessPool as exc:
                raise CampaignError(f"{pool.failure(exc)} while flights {start}..{stop - 1} "
                                    f"were in flight; {tally.resume()}") from None
            except Exception as exc:
                raise CampaignError(f"flights {start}..{stop - 1} failed in a worker "
                                    f"process: {type(exc).__name__}: {_line(exc)}; "
                                    f"{tally.resume()}") from None
            store((start, stop), result)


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


def _run_dask(text, todo, store, address, timeout, tally):
    with _quiet_dask():
        _run_dask_quietly(text, todo, store, address, timeout, tally)


@contextlib.contextmanager
def _quiet_dask():
    """Dask's own log records (a lost connection, a dying worker: tracebacks) below
    CRITICAL are dropped meanwhile: the driver says what happened in one line."""
    import gc
    import logging

    import distributed  # noqa: F401  (configures its loggers)

    loggers = [logging.getLogger(name) for name in list(logging.root.manager.loggerDict)
               if name == "distributed" or name.startswith("distributed.")]
    # asyncio's too: a result abandoned at its timeout (a chunk whose worker died) leaves
    # a task of Dask's whose exception nobody retrieves, reported when it is collected.
    loggers += [logging.getLogger("distributed"), logging.getLogger("asyncio")]
    levels = [logger.level for logger in loggers]
    for logger in loggers:
        logger.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        gc.collect()                     # those tasks, while their report is dropped
        for logger, level in zip(loggers, levels):
            logger.setLevel(level)


def _run_dask_quietly(text, todo, store, address, timeout, tally):
    from dask.distributed import Client
    from distributed.comm.addressing import get_address_host_port

    where = f"the Dask scheduler at {address}"
    try:
        get_address_host_port(address)
    except ValueError as exc:
        raise ParameterError(f"--dask {address}: not a scheduler address such as "
                             f"tcp://host:8786 ({_line(exc)})") from None
    try:
        client = Client(address, timeout=timeout)
    except OSError:
        raise CampaignError(f"cannot reach {where} within {timeout:g} s "
                            f"(--dask-timeout)") from None
    with client:
        _check_workers(client, where, timeout)
        _submit(client, text, todo, store, where, timeout, tally)


@contextlib.contextmanager
def _sigint_ignored():
    """SIGINT ignored in this process meanwhile (when called from the main thread)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _check_workers(client, where, timeout):
    """Wait up to ``timeout`` for a worker, then ask every worker for its version of this
    package (``_PROBE``); CampaignError unless each has this one."""
    try:
        client.wait_for_workers(1, timeout=timeout)
    except TimeoutError:
        raise CampaignError(f"{where} has no workers (waited {timeout:g} s, "
                            f"--dask-timeout): start some, then run the command "
                            f"again") from None
    mine = project_version()
    answers = client.run(eval, _PROBE, on_error="return")
    bad = []
    for worker, answer in sorted(answers.items()):
        if isinstance(answer, BaseException):
            bad.append(f"Dask worker {worker} cannot import swqa_core "
                       f"({type(answer).__name__}: {_line(answer)})")
        elif answer != mine:
            bad.append(f"Dask worker {worker} runs swqa_core {answer}")
    if bad:
        more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
        raise CampaignError(f"{bad[0]}{more}; this driver runs {mine}: every worker needs "
                            f"this package at this version (nothing was submitted)")


def _submit(client, text, todo, store, where, timeout, tally):
    """Submit the chunks ``todo`` a window at a time and store each as it completes;
    CampaignError on a fault (module docstring)."""
    from distributed import wait
    from distributed.client import FuturesCancelledError

    tag = hashlib.sha256(text.encode()).hexdigest()[:12]
    queue = collections.deque(todo)
    pending = {}
    lonely = None           # time.monotonic() since which the scheduler has no worker
    while queue or pending:
        window = max(4, 2 * sum(_threads(client, where, tally).values()))
        while queue and len(pending) < window:
            start, stop = queue.popleft()
            future = client.submit(run_chunk, text, start, stop,
                                   key=f"swqa-chunk-{start}-{stop}-{tag}", pure=False)
            pending[future] = (start, stop)
        try:
            finished, _ = wait(list(pending), timeout=_POLL, return_when="FIRST_COMPLETED")
        except TimeoutError:
            finished = ()
        except FuturesCancelledError:
            raise CampaignError(f"lost {where} (the chunks in flight were cancelled); "
                                f"{tally.resume()}") from None
        stored = False
        for future in finished:
            start, stop = pending[future]
            if future.status == "error":
                raise _chunk_failure(future.exception(), start, stop, tally) from None
            try:
                # A chunk done on a worker that died before its result was fetched is
                # computed again: its result waits for a worker, as the pending ones do.
                result = future.result(timeout=_POLL)
            except TimeoutError:
                continue
            except Exception as exc:                   # its second run failed
                raise _chunk_failure(exc, start, stop, tally) from None
            del pending[future]
            store((start, stop), result)
            future.release()
            stored = True
        if stored:
            continue
        if _threads(client, where, tally):
            lonely = None
        elif lonely is None:
            lonely = time.monotonic()
        elif time.monotonic() - lonely > timeout:
            raise CampaignError(f"no Dask workers left on {where} for {timeout:g} s "
                                f"(--dask-timeout); {tally.resume()} (with workers)")


def _chunk_failure(exc, start, stop, tally):
    """The CampaignError of the chunk ``start``..``stop`` whose task raised ``exc``."""
    from distributed import KilledWorker
    if isinstance(exc, KilledWorker):
        deaths = exc.allowed_failures + 1
        return CampaignError(
            f"the Dask workers flying flights {start}..{stop - 1} died "
            f"{deaths} time{'s' if deaths > 1 else ''} (KilledWorker; the last "
            f"was {exc.last_worker.address}); {tally.resume()}")
    return CampaignError(f"flights {start}..{stop - 1} failed on a Dask worker: "
                         f"{type(exc).__name__}: {_line(exc)}; {tally.resume()}")


def _threads(client, where, tally):
    """{worker: threads} of the scheduler now; CampaignError when it cannot answer."""
    try:
        return client.nthreads()
    except (OSError, TimeoutError) as exc:
        raise CampaignError(f"lost {where} ({type(exc).__name__}: {_line(exc)}); "
                            f"{tally.resume()}") from None


def _line(exc):
    """The first line of an exception's message (or its type's name)."""
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__
