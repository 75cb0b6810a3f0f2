"""SIGINT and SIGTERM in the tools that start node processes (swqa-run, swqa-replay-check).

The nodes run in sessions of their own, so a Ctrl-C in the terminal reaches only the
tool. ``raise_on_signals()`` makes both signals raise ``Interrupted`` in the main thread:
the tool then stops the nodes it started, as at the end of a run, says so in one line and
exits ``128 + signum`` (130, 143), instead of dying with a traceback (SIGINT) or at once
(SIGTERM) and leaving its nodes running.
"""

import signal

__all__ = ["Interrupted", "raise_on_signals", "signals_held", "signal_of"]


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM (``signum``, a signal.Signals) interrupted the tool; ``result``:
    what the interrupted work had to report once its nodes stopped (swqa-run: the
    RunResult), or None."""

    def __init__(self, signum, result=None):
        super().__init__(signal.Signals(signum).name)
        self.signum, self.result = signal.Signals(signum), result


def signal_of(exc):
    """The signal a KeyboardInterrupt stands for: its ``signum`` (Interrupted), else SIGINT."""
    return getattr(exc, "signum", signal.SIGINT)


_held = {"depth": 0, "pending": None}


def _raise(signum, frame):
    if _held["depth"]:
        _held["pending"] = signum        # signals_held: raised when the block ends
        return
    raise Interrupted(signum)


def raise_on_signals():
    """Make SIGINT and SIGTERM raise Interrupted (call it from the main thread)."""
    signal.signal(signal.SIGINT, _raise)
    signal.signal(signal.SIGTERM, _raise)


class signals_held:
    """A block that the handlers of ``raise_on_signals`` do not interrupt: a signal that
    comes meanwhile is raised as Interrupted when the block ends (``deliver``), or dropped
    (``deliver=False``: the caller is stopping already). Around starting a node process,
    so that the process is recorded before an interrupt can skip that, and around
    stopping the nodes, so that a second Ctrl-C does not leave them running. (Not the
    signal mask: a child process would inherit it, and ignore its stop signal.)"""

    def __init__(self, deliver=True):
        self.deliver = deliver

    def __enter__(self):
        _held["depth"] += 1
        return self

    def __exit__(self, kind, value, traceback):
        _held["depth"] -= 1
        if _held["depth"] or _held["pending"] is None:
            return False
        signum, _held["pending"] = _held["pending"], None
        if self.deliver and kind is None:
            raise Interrupted(signum)
        return False
