"""Nodes in one loop: the graph's nodes run alone (``ros2 run``, one per process) or
composed, several in one process, as a ROS 2 component container runs components.

A loop node reads its topics through swqa_graph.rcl_reader RawReaders on the one Wakeup
the loop waits on, and tells the loop what to do and when:

    take()        handle every message waiting in its readers; how many there were
    due()         time.monotonic() of its next timed duty (inf: none)
    on_time(now)  do the timed duties that are due
    finished      True once it has nothing more to do (the plant, after the flight)
    exit_code     its verdict when the loop ends
    spinning      True while it needs the executor at every turn of the loop (the
                  plant's start gate: the recorder's ready signal is a subscription)
    stop()        the stop signal came: finish what must be finished (the recorder
                  drains and closes the bag); close() then releases its readers

The loop (``NodeLoop.run``) takes from every node, runs the duties that are due, lets
the executor answer parameter services every ``SERVICE_PERIOD``, and otherwise waits on
the Wakeup until the earliest due time. It ends on SIGINT or SIGTERM, on shutdown, or
when every node that ends by itself has finished and no other node is left. One thread,
one loop: a composed lock-step costs no process switch per tick.
"""

import math
import time

import rclpy

__all__ = ["LoopNode", "NodeLoop", "SERVICE_PERIOD"]

SERVICE_PERIOD = 0.05      # [s] how often the executor answers services (parameters)


class LoopNode:
    """Defaults of the loop-node interface (module docstring); a node class mixes it in
    and overrides what it does. ``ends_by_itself``: the loop may end once it finished."""

    finished = False
    exit_code = 0
    ends_by_itself = False
    spinning = False

    def take(self):
        return 0

    def due(self):
        return math.inf

    def on_time(self, now):
        pass

    def stop(self):
        pass


class NodeLoop:
    """Run ``nodes`` (LoopNodes built on ``wakeup``) with ``executor`` (its nodes added)."""

    def __init__(self, nodes, executor, wakeup, stop_requested):
        self.nodes, self.executor, self.wakeup = list(nodes), executor, wakeup
        self.stop_requested = stop_requested

    def _going(self):
        if self.stop_requested() or not rclpy.ok():
            return False
        ending = [n for n in self.nodes if n.ends_by_itself]
        return not (ending and len(ending) == len(self.nodes)
                    and all(n.finished for n in ending))

    def run(self):
        """Loop until the end (module docstring); then stop every node in order."""
        next_service = time.monotonic()
        while self._going():
            took = 0
            for node in self.nodes:
                took += node.take()
            now = time.monotonic()
            for node in self.nodes:
                if node.due() <= now:
                    node.on_time(now)
            if now >= next_service or any(n.spinning for n in self.nodes):
                self.executor.spin_once(timeout_sec=0)
                next_service = now + SERVICE_PERIOD
            if not took:
                deadline = min([next_service] + [n.due() for n in self.nodes])
                if deadline > time.monotonic():
                    self.wakeup.wait(deadline)
        for node in self.nodes:
            node.stop()
        codes = [int(n.exit_code or 0) for n in self.nodes]
        return next((c for c in codes if c), 0)


