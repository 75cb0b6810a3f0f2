"""``--dask ADDRESS``: a campaign's chunks on an existing Dask scheduler (the way beyond
one machine).

The driver holds at most ``2 x threads`` chunks in flight (at least 4), and fails with
a CampaignError (one line: what happened, and that a rerun resumes) rather than hang or
print a traceback:

    the scheduler cannot be reached         within ``timeout`` (--dask-timeout)
    the scheduler has no worker             within ``timeout``
    a worker cannot import this package,    checked on every worker before anything is
    or runs another version of it           submitted (worker.worker_version)
    a chunk's workers keep dying            KilledWorker (after the scheduler's
                                            distributed.scheduler.allowed-failures)
    no workers left                         for ``timeout``
    the scheduler is lost                   the client's futures are cancelled
"""

import collections
import contextlib
import hashlib
import time

from ..errors import ParameterError
from ..version import project_version
from .faults import CampaignError, one_line
from .worker import run_chunk

__all__ = ["DASK_TIMEOUT", "run_on_dask"]

DASK_TIMEOUT = 10.0         # [s] default of --dask-timeout
_POLL = 0.5                 # [s] how often the driver looks at the scheduler while waiting
# What each Dask worker evaluates before chunks are submitted: this package's version.
# An expression for builtins.eval, so that a worker without the package can run it (a
# function of this package would not even unpickle there) and say so. It names
# campaign.parallel, where every version of the package has had worker_version, so that
# a worker of another version answers with its version, not an ImportError.
_PROBE = ("__import__('swqa_core.campaign.parallel', fromlist=['worker_version'])"
          ".worker_version()")


def run_on_dask(text, todo, store, address, timeout, tally):
    """Fly the chunks ``todo`` of the campaign whose campaign.yaml is ``text`` on the
    Dask scheduler at ``address`` and ``store((start, stop), result)`` each as it
    completes; CampaignError on a fault (module docstring), ``tally`` counting the
    chunks on disk for its message."""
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
                             f"tcp://host:8786 ({one_line(exc)})") from None
    try:
        client = Client(address, timeout=timeout)
    except OSError:
        raise CampaignError(f"cannot reach {where} within {timeout:g} s "
                            f"(--dask-timeout)") from None
    with client:
        _check_workers(client, where, timeout)
        _submit(client, text, todo, store, where, timeout, tally)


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
                       f"({type(answer).__name__}: {one_line(answer)})")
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
                         f"{type(exc).__name__}: {one_line(exc)}; {tally.resume()}")


def _threads(client, where, tally):
    """{worker: threads} of the scheduler now; CampaignError when it cannot answer."""
    try:
        return client.nthreads()
    except (OSError, TimeoutError) as exc:
        raise CampaignError(f"lost {where} ({type(exc).__name__}: {one_line(exc)}); "
                            f"{tally.resume()}") from None
