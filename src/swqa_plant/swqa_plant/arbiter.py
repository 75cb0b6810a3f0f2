"""Which command the plant applies, and when it advances: the start gate and the command
arbitration of the plant node, without ROS (unit-tested on fixed inputs).

Start gate. The plant starts once every condition holds (subscribers of its state topics,
the recorder's ready signal, exactly one publisher of the command topic) and has held for
``settle`` seconds; after ``timeout`` seconds it gives up, naming what is missing. Two or
more command publishers at the start: it refuses to start, naming them.

Arbitration. Only the controller matched at the start commands the plant: a message of
any other publisher is ignored and counted (``foreign``), and so is a publisher that
appears later (reported once, the run fails). A command is applied only when it is
finite and answers the current measured state (sequence = tick; in real time also the
latest one); anything else is rejected and counted. ``lock_step`` advances as soon as
the answer is in; ``realtime`` advances on the wall clock, holding the last valid command
when the answer is late. With no valid command for ``command_timeout`` wall seconds the
failsafe applies (``hover``: thrust m g, zero moment; ``hold``: the last valid command)
and the state is marked stale; in lock-step the plant then advances on its own, once per
``command_timeout``, so a dead controller cannot hang the run. In lock-step the first
command may take ``first_command_timeout`` (the start timeout): the controller may still
be matching the plant's topics, which are latched, so its answer comes.

Times are wall-clock seconds (``time.monotonic``); the node passes them in.
"""

import enum
import math
from dataclasses import dataclass, field

__all__ = ["StartGate", "Gate", "GateVerdict", "CommandArbiter", "Publisher", "MODES",
           "FAILSAFES"]

MODES = ("lock_step", "realtime")
FAILSAFES = ("hover", "hold")


@dataclass(frozen=True)
class Publisher:
    """One publisher of the command topic: its GID (bytes) and ``namespace/node`` name
    (None while discovery has not told the node's name yet)."""

    gid: bytes
    node: str = None

    @property
    def label(self):
        return self.node or f"a node not yet named, GID {self.gid.hex()}"


class Gate(enum.Enum):
    """What the start gate says: wait for the graph, start, or give up."""

    WAIT = "wait"
    START = "start"
    FAIL = "fail"


@dataclass(frozen=True)
class GateVerdict:
    """The start gate's answer: ``state`` (a Gate) and, for FAIL, the ``reason``."""

    state: Gate
    reason: str = ""


_WAIT, _START = GateVerdict(Gate.WAIT), GateVerdict(Gate.START)


@dataclass
class StartGate:
    """Conditions before the first step. ``check`` returns a GateVerdict."""

    expected: dict                # condition -> required count, e.g. {"state subscribers": 1}
    settle: float                 # [s] all conditions held this long before the start
    timeout: float                # [s] give up after this long
    opened: float                 # [s] wall time the gate was created
    complete_since: float = None

    def check(self, counts, command_publishers, now):
        """``counts``: condition -> current count; ``command_publishers``: [Publisher]."""
        timed_out = now - self.opened > self.timeout
        if len(command_publishers) > 1:
            if any(p.node is None for p in command_publishers) and not timed_out:
                return _WAIT            # name them first
            names = ", ".join(sorted(p.label for p in command_publishers))
            return GateVerdict(Gate.FAIL, f"{len(command_publishers)} publishers of the "
                               f"command topic ({names}); exactly one controller may "
                               f"command the plant")
        missing = [f"{need} {name} (have {counts.get(name, 0)})"
                   for name, need in self.expected.items() if counts.get(name, 0) < need]
        if not command_publishers:
            missing.append("a publisher of the command topic")
        if missing or any(p.node is None for p in command_publishers):
            self.complete_since = None
            if timed_out:
                return GateVerdict(Gate.FAIL, "graph incomplete after start_timeout: "
                                   "missing " + "; ".join(missing))
            return _WAIT
        if self.complete_since is None:
            self.complete_since = now
        # Matching is asynchronous on each side: the writers see the readers now; the
        # readers need a moment to see the writers before the first sample.
        return _START if now - self.complete_since >= self.settle else _WAIT


@dataclass
class CommandArbiter:
    """The command the plant holds over each period (see the module docstring)."""

    mode: str
    control_period: float          # [s] sim time of one period
    command_timeout: float         # [s] wall time
    failsafe: str                  # hover | hold
    hover: tuple                   # (thrust [N], moment [N m]) that holds the weight
    realtime_factor: float = 1.0
    first_command_timeout: float = None   # [s] wall time for the first command (lock-step)
    tick: int = 0                  # the measured state the plant waits an answer for
    controller: Publisher = None
    rejected: int = 0
    late: int = 0
    foreign: int = 0
    stale: bool = False
    foreign_publishers: list = field(default_factory=list)
    last_valid: tuple = None       # (sequence, thrust, moment)
    pending: tuple = None          # (thrust, moment) answering the current tick
    last_valid_wall: float = 0.0
    next_tick_wall: float = math.inf
    log: list = field(default_factory=list)   # reasons of every refusal, for the node's log

    # -- start and graph changes --------------------------------------------------------
    def start(self, controller, now):
        """The run begins with ``controller`` (a Publisher) at wall time ``now``."""
        self.controller = controller
        self.last_valid_wall = now
        self.next_tick_wall = now + self.wall_period if self.mode == "realtime" else math.inf

    @property
    def wall_period(self):
        return self.control_period / self.realtime_factor

    def on_publishers(self, publishers):
        """Publishers of the command topic now; the foreign ones newly seen or newly named
        (to report once each)."""
        news = []
        for p in publishers:
            if p.gid == self.controller.gid:
                continue
            known = next((i for i, q in enumerate(self.foreign_publishers) if q.gid == p.gid), None)
            if known is None:
                self.foreign_publishers.append(p)
                news.append(p)
            elif self.foreign_publishers[known].node is None and p.node is not None:
                self.foreign_publishers[known] = p
                news.append(p)
        return news

    # -- commands -----------------------------------------------------------------------
    def on_command(self, gid, sequence, thrust, moment, now):
        """A decoded command from publisher ``gid``. Returns True when the plant should
        advance now (lock-step: the answer to the current tick is in)."""
        if gid != self.controller.gid:
            self.foreign += 1
            if not any(p.gid == gid for p in self.foreign_publishers):
                self.foreign_publishers.append(Publisher(gid))
            return self._refuse(f"command {sequence} from a publisher that is not the "
                                f"controller ({self._name(gid)})", count=False)
        if not (math.isfinite(thrust) and math.isfinite(moment)):
            return self._refuse(f"command {sequence} is not finite (thrust={thrust}, "
                                f"pitch_moment={moment})")
        last = self.last_valid[0] if self.last_valid else -1
        if sequence > self.tick or sequence <= last or (
                self.mode == "lock_step" and sequence != self.tick):
            return self._refuse(f"command {sequence} answers no current state "
                                f"(expected {self.tick})")
        self.last_valid = (sequence, thrust, moment)
        self.last_valid_wall = now
        self.stale = False
        if sequence == self.tick:
            self.pending = (thrust, moment)
        return self.mode == "lock_step"

    def reject(self, reason):
        """A message the node could not even decode."""
        self._refuse(reason)

    def _refuse(self, reason, count=True):
        if count:
            self.rejected += 1
        self.log.append(reason)
        return False

    def _name(self, gid):
        return next((p.label for p in self.foreign_publishers if p.gid == gid), gid.hex())

    # -- time ---------------------------------------------------------------------------
    def deadline(self):
        """Wall time of the next event that does not wait for a message: the real-time
        period boundary, or the watchdog."""
        if self.mode == "realtime":     # staleness is judged at each period boundary
            return self.next_tick_wall
        return self.last_valid_wall + self._timeout()

    def _timeout(self):
        """The watchdog's: until the first valid command, ``first_command_timeout`` (the
        controller may still be matching the plant's topics; they are latched, so its
        answer comes), then ``command_timeout``."""
        if self.last_valid is None and self.first_command_timeout is not None:
            return max(self.first_command_timeout, self.command_timeout)
        return self.command_timeout

    def on_time(self, now):
        """Called at or after ``deadline()``; True when the plant should advance now (the
        command to hold is then ``command()``)."""
        timed_out = now - self.last_valid_wall >= self._timeout()
        if timed_out:
            self.stale = True
        if self.mode == "realtime":
            if now < self.next_tick_wall:
                return False
            self.next_tick_wall += self.wall_period
            if self.pending is None:
                self.late += 1
            return True
        if timed_out:               # lock-step: the controller is silent; go on without it
            self.late += 1
            self.log.append(f"no valid command for {self._timeout():g} s: failsafe")
            self.last_valid_wall = now
            return True
        return False

    def command(self):
        """(thrust, moment) to hold over the period that starts now; consumes the pending
        answer. Stale: the failsafe. Late in real time: the last valid command."""
        pending, self.pending = self.pending, None
        if pending is not None and not self.stale:
            return pending
        if self.last_valid is None or (self.stale and self.failsafe == "hover"):
            return self.hover
        return self.last_valid[1:]

    def advanced(self):
        """The plant advanced one period: the next measured state is the current one."""
        self.tick += 1
