"""``--workers N``: N processes of this machine (the standard library's process pool)
that fly a campaign's chunks, or swqa-tune's candidates.

Not a Dask LocalCluster: its scheduler, nannies and worker start-up cost about 5 s more
on 10 000 flights (docs/campaigns.md, T2). A worker that dies fails the campaign in
one line (CampaignError: which process, how, and that a rerun resumes).
"""

import collections
import concurrent.futures
import contextlib
import multiprocessing
import os
import signal
import threading
from concurrent.futures.process import BrokenProcessPool

from .faults import CampaignError, one_line
from .worker import run_chunk

__all__ = ["WorkerPool", "run_on_pool"]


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
            return f"a worker process died ({one_line(exc)})"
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


def run_on_pool(text, todo, store, pool, tally):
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
                                    f"process: {type(exc).__name__}: {one_line(exc)}; "
                                    f"{tally.resume()}") from None
            store((start, stop), result)
