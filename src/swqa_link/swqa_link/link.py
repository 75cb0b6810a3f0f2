"""The link a relay emulates, without ROS: what it delivers, when, and what it loses.

One model per plant mode; the relay node feeds each received message in and publishes
what comes out.

``LockStepLink``: no wall clock. In lock-step the plant cannot advance before it is
answered, so a delay cannot be a time: it is counted in messages, and each received
message triggers at most one delivery, at once.

- A message with ticks (the graph's own types: a ``sequence``, a header stamp, maybe a
  ``t``) is delayed by ``delay_ticks`` = k ticks: received message n is delivered with its
  own tick fields and the payload of message n - k (of message 0 while n < k). On the
  measured state this is the sensors' delay (measured_n = s_{n-k}, swqa_core
  model.sensors); on the command, the plant applies in period n the answer to state n - k.
  The relay's ``retag(old, new)`` builds that message.
- Any other message is delayed by k messages: a FIFO of k, so message n is delivered when
  message n + k arrives, and the last k are still held (``pending``) at the end.

``RealtimeLink``: the wall clock. A message received at r is due at r + delay + jitter (2u
- 1), u uniform on [0, 1) (netem's ``delay D jitter J``: uniform, mean D; jitter <= delay
keeps it causal). Without ``reorder`` the link is FIFO, as a serial line or a TCP stream
is: a message is never delivered before the one received ahead of it, it waits for it.
With ``reorder`` each message goes at its own time, and a later one may overtake: a
message counts as reordered when one received after it was delivered first.

Loss: one uniform draw per received message; below ``loss``, the delivery it triggers is
lost. The draws come from a stream of ``seed`` of their own (the jitter from another), so
which messages are lost depends on the seed and the message's index only: with the same
seed a larger loss loses the same messages and more, and the delay does not change them.
"""

import heapq
from collections import deque
from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["LinkCounts", "LockStepLink", "RealtimeLink", "lost_messages"]

_LOSS, _JITTER = 0, 1      # spawn keys of the two streams of a seed


def _stream(seed, which):
    """The numpy Generator of stream ``which`` (_LOSS, _JITTER) of a link's ``seed``."""
    return np.random.Generator(np.random.PCG64(
        np.random.SeedSequence(int(seed), spawn_key=(which,))))


def lost_messages(seed, loss, count):
    """Indices, among the first ``count`` received messages, whose delivery a link of
    ``seed`` and ``loss`` loses: the draws the links make, for tests and offline models."""
    draws = _stream(seed, _LOSS).random(count)
    return [i for i, u in enumerate(draws) if u < loss]


@dataclass
class LinkCounts:
    """What a link did; received = delivered + dropped + pending."""

    received: int = 0
    delivered: int = 0
    dropped: int = 0        # lost on purpose (the loss draws)
    reordered: int = 0      # delivered after a message received later
    pending: int = 0        # received, neither delivered nor dropped yet

    def as_dict(self):
        return asdict(self)


class LockStepLink:
    """k = ``delay_ticks``. ``retag(old, new)`` builds the message to deliver from the
    payload of ``old`` and the ticks of ``new``; None for messages without ticks (then the
    link is a FIFO of k)."""

    def __init__(self, delay_ticks, loss, seed, retag=None):
        self.counts = LinkCounts()
        self._loss = loss
        self._draws = _stream(seed, _LOSS)
        self._retag = retag
        # With ticks: the last k + 1 messages, oldest first; until k + 1 have come the
        # oldest is message 0 (the sensors' delay line shows the initial state likewise).
        self._line = deque(maxlen=delay_ticks + 1) if retag else deque()
        self._k = delay_ticks

    def receive(self, message):
        """Messages to deliver now (zero or one)."""
        c = self.counts
        c.received += 1
        lost = self._draws.random() < self._loss
        self._line.append(message)
        if self._retag is not None:
            out = self._retag(self._line[0], message)
        elif len(self._line) > self._k:
            out = self._line.popleft()
        else:
            out = None
        c.pending = 0 if self._retag is not None else len(self._line)
        if out is None:
            return []
        if lost:
            c.dropped += 1
            return []
        c.delivered += 1
        return [out]


class RealtimeLink:
    """``delay``, ``jitter`` [s]; times are wall seconds (time.monotonic) the node passes."""

    def __init__(self, delay, jitter, loss, reorder, seed):
        self.counts = LinkCounts()
        self.delays = []            # [s] achieved, receipt to delivery, per delivered message
        self.lateness = []          # [s] delivery after the drawn time, per delivered message
        self._delay, self._jitter, self._loss, self._reorder = delay, jitter, loss, reorder
        self._loss_draws = _stream(seed, _LOSS)
        self._jitter_draws = _stream(seed, _JITTER)
        self._queue = []            # heap of (due, index, received, message)
        self._last_due = -np.inf
        self._newest_delivered = -1

    def receive(self, message, now):
        c = self.counts
        index = c.received
        c.received += 1
        jitter = self._jitter * (2.0 * self._jitter_draws.random() - 1.0)
        if self._loss_draws.random() < self._loss:
            c.dropped += 1
            return
        due = now + self._delay + jitter
        if not self._reorder:
            due = max(due, self._last_due)
        self._last_due = due
        heapq.heappush(self._queue, (due, index, now, message))
        c.pending = len(self._queue)

    def next_due(self):
        """Wall time of the next delivery, or None when nothing is in flight."""
        return self._queue[0][0] if self._queue else None

    def release(self, now):
        """Messages due at ``now``, in delivery order."""
        c = self.counts
        out = []
        while self._queue and self._queue[0][0] <= now:
            due, index, received, message = heapq.heappop(self._queue)
            if index < self._newest_delivered:
                c.reordered += 1
            self._newest_delivered = max(self._newest_delivered, index)
            self.delays.append(now - received)
            self.lateness.append(now - due)
            c.delivered += 1
            out.append(message)
        c.pending = len(self._queue)
        return out
