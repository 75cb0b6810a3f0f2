"""Topic names of the SWQA graph (swqa_graph.names) and the QoS of each, in one place.

Data topics are RELIABLE (lock-step must never lose a message) and TRANSIENT_LOCAL. Their
readers keep ``HISTORY_DEPTH`` samples (DATA_QOS): a subscriber whose match completes a
little after the first messages (discovery is asynchronous) still receives them, so the
start of a run is never missed, and a reader may fall that many samples behind before it
loses any. Their writers keep every tick of the flight, up to 100 000 (``tick_qos``): a
full keep-last history makes every publish also remove the oldest sample. The reference,
published whole at start-up, keeps every tick (``flight_qos``). /clock is published like
the data topics, so a reliable recorder keeps every tick (with a history of 1 a busy
reader could lose samples, which are replaced before it takes them); the rclpy time source
subscribes to it BEST_EFFORT and volatile, which is compatible and gets the latest sample
only (CLOCK_QOS: what a reliable /clock reader uses). The scenario and the recorder's
ready signal are latched: one sample each, kept for late joiners.
"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from swqa_graph.names import (CLOCK, COMMAND, GRAPH_TOPICS, HISTORY_DEPTH,  # noqa: F401
                              MEASURED_STATE, PLANT_STATE, RECORDER_READY, REFERENCE,
                              SCENARIO, STATUS, TICK_TOPICS)

__all__ = ["REFERENCE", "PLANT_STATE", "MEASURED_STATE", "COMMAND", "STATUS", "CLOCK",
           "SCENARIO", "RECORDER_READY", "DATA_QOS", "CLOCK_QOS", "LATCHED_QOS", "flight_qos",
           "tick_qos", "TICK_HISTORY_MAX", "GRAPH_TOPICS", "TICK_TOPICS", "HISTORY_DEPTH",
           "describe_qos"]

DATA_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=HISTORY_DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)
CLOCK_QOS = DATA_QOS


def flight_qos(ticks):
    """Latched and reliable like DATA_QOS, with a history of every tick of a flight
    (``ticks``; at least HISTORY_DEPTH): the reference node publishes the whole path at
    start-up with it, and its readers use the same, so none drops the first ticks."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=max(HISTORY_DEPTH, ticks),
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


TICK_HISTORY_MAX = 100_000   # samples a tick topic's writer keeps at most (~30 MB of states)


def tick_qos(ticks):
    """The QoS of the writers of tick topics (states, /clock, command, status): flight_qos
    up to TICK_HISTORY_MAX. Once a keep-last history is full, every publish also removes
    the oldest sample, which cost 0.07 ms per lock-step tick here (0.26 -> 0.33 ms from
    tick 1000 on with a history of 1000; docs/design.md): a flight's writers never fill
    theirs, up to 100 000 ticks (500 s at 200 Hz)."""
    return flight_qos(min(ticks, TICK_HISTORY_MAX))


LATCHED_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)


def describe_qos(qos):
    """One line for the start-up log."""
    return (f"{qos.reliability.name.lower()}, {qos.durability.name.lower()}, "
            f"{qos.history.name.lower()} depth {qos.depth}")
