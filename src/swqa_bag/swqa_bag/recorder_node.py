"""recorder: records topics of the graph to a rosbag2 MCAP bag, from raw subscriptions.

It waits for a publisher of every topic it is asked for, subscribes with a QoS matched
to what the publishers offer (reliable and transient-local when they all are), and,
once every subscription has matched, publishes a latched ``/swqa/recorder/ready`` so the
plant can start: nothing is missed at the beginning.

Its subscriptions are swqa_graph.rcl_reader RawReaders sharing one Wakeup, read by a
loop of its own rather than an executor: each message comes with its receive and send
times (the log and publish times of the bag), and after each wake-up the loop takes every
pending message of every topic, at a fraction of an executor's cost per message
(bench/record.py), which matters on a lock-step's two cores. Once recording it takes in
batches, ``batch_period`` apart: a third less CPU per lock-step tick than waking for each
message (bench/sil.py prints the CPU per tick).

SIGINT or SIGTERM: it keeps taking the messages received before the signal (each
topic's queue is drained until a message received after the signal shows up on it, or
none has come for ``drain_idle`` seconds; at most ``drain_max``), writes them, closes the
MCAP file and writes metadata.yaml, then prints a report (per topic: received, written,
lost sequence numbers; topics that never appeared; whether every node announced the same
scenario) and exits 0.

The resolved scenario the nodes announce on /swqa/scenario is recorded like any topic and
also stored, with the project version, in metadata.yaml's custom_data
(``swqa.resolved_scenario``, ``swqa.version``) and in an MCAP metadata record ``swqa``:
a bag says by itself what was flown.
"""

import importlib
import json
import time

import rclpy
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Bool

from swqa_bag.bag_writer import COMPRESSIONS, BagWriter, qos_profile_dict
from swqa_core.errors import ParameterError
from swqa_core.version import project_version
from swqa_graph import topics
from swqa_graph.cdr import CdrCodec, MalformedMessage
from swqa_graph.parameters import declare, reject_undeclared
from swqa_graph.rcl_reader import RawReader, Wakeup
from swqa_graph.spin import exit_now, run_node, stop_requested

# Types whose messages carry a ``sequence`` (one per tick): the recorder checks each
# topic of these for gaps as it records.
_SEQUENCED = ("swqa_msgs/msg/ReferenceState", "swqa_msgs/msg/PlantState",
              "swqa_msgs/msg/MeasuredState", "swqa_msgs/msg/ControlCommand",
              "swqa_msgs/msg/ControllerStatus")

__all__ = ["RecorderNode", "main"]

# The recorder's history per topic. Discovery does not tell a publisher's history depth
# (it reads 0), and a latched topic delivers its whole history at once when the recorder
# matches (the reference: every tick of the flight): a deep keep-last history never drops
# one, and costs nothing until samples wait in it (Fast DDS allocates as they come).
_READER_DEPTH = 1_000_000


def message_class(type_name):
    package, _, name = type_name.split("/")
    return getattr(importlib.import_module(f"{package}.msg"), name)


class RecorderNode(Node):
    def __init__(self):
        super().__init__("swqa_recorder")
        self.topic_names = list(declare(self, "topics", list(topics.GRAPH_TOPICS),
                                        "topics to record (default: every topic of the graph)"))
        bag = declare(self, "bag", "", "output bag directory (created; must not exist)")
        chunk_size = declare(self, "chunk_size", 64 * 1024,
                             "[bytes] MCAP chunk size: the most a SIGKILL can lose")
        compression = declare(self, "compression", "lz4", "chunk compression: none, lz4, zstd")
        self.flush_period = declare(self, "flush_period", 0.5,
                                    "[s] a chunk is closed at least this often")
        self.drain_idle = declare(self, "drain_idle", 0.05,
                                  "[s] on stop, quiet time that ends the drain")
        self.drain_max = declare(self, "drain_max", 5.0, "[s] on stop, longest drain")
        self.batch_period = declare(
            self, "batch_period", 0.01,
            "[s] once recording, wait this long after a take before the next: one wake-up "
            "per batch, not per message (0: take each message as it comes)")
        reject_undeclared(self)
        if not bag:
            raise ParameterError("parameter bag is required (the output bag directory)")
        if compression not in COMPRESSIONS:
            raise ParameterError(f"parameter compression {compression!r} unknown; valid: "
                                 f"{', '.join(COMPRESSIONS)}")
        if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1024:
            raise ParameterError(f"parameter chunk_size must be an integer >= 1024, got {chunk_size!r}")
        if not 0.0 <= self.batch_period <= min(self.flush_period, 1.0):
            raise ParameterError(f"parameter batch_period must be in [0, min(flush_period, "
                                 f"1 s)], got {self.batch_period!r}")
        if not self.topic_names or any(not t.startswith("/") for t in self.topic_names):
            raise ParameterError("parameter topics must list absolute topic names")
        try:
            self.writer = BagWriter(bag, chunk_size=chunk_size, compression=compression)
        except FileExistsError as exc:
            raise ParameterError(f"parameter bag: {exc}") from None
        self.version = project_version()     # now, not on the way out (git describe)
        self.wakeup = Wakeup()
        self.readers = {}             # topic -> RawReader
        self.handlers = {}
        self.received = {t: 0 for t in self.topic_names}
        self.lost = {t: 0 for t in self.topic_names}
        self.next_sequence = {}
        self.scenarios = []           # distinct resolved scenarios announced, in order
        self.stop_ns = None           # receive time of the stop signal, once stopping
        self.after_stop = set()       # topics that delivered a message received after it
        self.last_wall = {}           # topic -> monotonic time of its last message
        self.ready_sent = False
        self.ready_pub = self.create_publisher(Bool, topics.RECORDER_READY, topics.LATCHED_QOS)
        self.get_logger().info(f"recording {', '.join(self.topic_names)} to {bag}")

    # -- discovery --------------------------------------------------------------------
    def discover(self):
        """Subscribe to the topics whose publishers have appeared; send ready once all
        have matched. Returns True when every topic is subscribed."""
        for topic in self.topic_names:
            if topic in self.readers:
                continue
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            type_name = infos[0].topic_type
            offered = [i.qos_profile for i in infos]
            reliable = all(q.reliability == ReliabilityPolicy.RELIABLE for q in offered)
            latched = all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offered)
            qos = QoSProfile(
                history=HistoryPolicy.KEEP_LAST, depth=_READER_DEPTH,
                reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            self.writer.add_topic(topic, type_name, [qos_profile_dict(q) for q in offered])
            self.handlers[topic] = self._handler(topic, type_name)
            self.readers[topic] = RawReader(self, message_class(type_name), topic, qos,
                                            self.wakeup)
            self.get_logger().info(f"subscribed {topic} [{type_name}]: "
                                   f"{topics.describe_qos(qos)}")
        complete = len(self.readers) == len(self.topic_names)
        if not self.ready_sent and complete and all(
                r.publisher_count() > 0 for r in self.readers.values()):
            self.ready_sent = True
            self.ready_pub.publish(Bool(data=True))
            self.get_logger().info("all publishers matched: ready")
        return complete

    def _handler(self, topic, type_name):
        codec = CdrCodec(message_class(type_name)) if (
            type_name in _SEQUENCED or type_name == "std_msgs/msg/String") else None
        is_scenario = topic == topics.SCENARIO

        def on_message(data, received_ns, source_ns):
            self.last_wall[topic] = time.monotonic()
            if self.stop_ns is not None and received_ns > self.stop_ns:
                self.after_stop.add(topic)
                return
            self.received[topic] += 1
            self.writer.write(topic, data, received_ns, source_ns, self.received[topic])
            if codec is None:
                return
            try:
                if is_scenario:
                    text = codec.decode(data).data
                    if text not in self.scenarios:
                        self.scenarios.append(text)
                elif type_name in _SEQUENCED:
                    self._check_sequence(topic, codec.field(data, "sequence"))
            except MalformedMessage as exc:
                self.get_logger().warning(f"{topic}: a message that is not {type_name}: {exc}")
        return on_message

    def take_pending(self):
        """Take and record every message already waiting in the subscriptions."""
        taken = 0
        for topic, reader in self.readers.items():
            handler = self.handlers[topic]
            while True:
                item = reader.take()
                if item is None:
                    break
                data, _, received_ns, source_ns = item
                handler(data, received_ns, source_ns)
                taken += 1
        return taken

    def _check_sequence(self, topic, seq):
        expected = self.next_sequence.get(topic, 0)
        if seq > expected:
            self.lost[topic] += seq - expected
            self.get_logger().warning(f"lost {seq - expected} messages of {topic} before "
                                      f"sequence {seq}")
        self.next_sequence[topic] = max(seq + 1, expected)

    # -- stop -------------------------------------------------------------------------
    def begin_stop(self):
        self.stop_ns = time.time_ns()
        self.stop_wall = time.monotonic()

    def drained(self):
        now = time.monotonic()
        if now - self.stop_wall > self.drain_max:
            return True
        return all(t in self.after_stop
                   or now - max(self.last_wall.get(t, 0.0), self.stop_wall) > self.drain_idle
                   for t in self.readers)

    def report(self):
        written = {t: e["count"] for t, e in self.writer.topics.items()}
        return {"bag": str(self.writer.bag_dir),
                "topics": {t: {"received": self.received[t], "written": written.get(t, 0)}
                           for t in self.topic_names},
                "lost": {t: n for t, n in self.lost.items() if n},
                "missing": [t for t in self.topic_names if t not in self.readers],
                "scenarios": len(self.scenarios)}

    def close(self):
        if self.writer.closed:
            return
        if self.scenarios:
            if len(self.scenarios) > 1:
                self.get_logger().error(f"the nodes announced {len(self.scenarios)} different "
                                        f"scenarios; the bag keeps the first")
            stored = {"swqa.resolved_scenario": self.scenarios[0],
                      "swqa.version": self.version, "swqa.layout": "2"}
            self.writer.custom_data.update(stored)
            self.writer.add_metadata("swqa", stored)
        self.writer.close()
        for reader in self.readers.values():
            reader.close()
        self.wakeup.close()


_DISCOVERY_POLL = 0.02   # [s] how often the graph is asked for new publishers


def record_until_signal(node, executor):
    """Record until SIGINT/SIGTERM, drain, close the bag, print the report."""
    now = time.monotonic()
    next_discovery, next_flush = now, now + node.flush_period
    complete = False
    while not stop_requested() and rclpy.ok():
        now = time.monotonic()
        if now >= next_discovery and not complete:
            executor.spin_once(timeout_sec=0)       # parameter services, nothing else
            complete = node.discover()
            next_discovery = now + _DISCOVERY_POLL
        if now >= next_flush:
            node.writer.flush()
            next_flush = now + node.flush_period
        if node.take_pending():
            # Nothing waits on the recorder: its readers' histories hold every sample
            # while it sleeps, and fewer wake-ups leave the two cores to the loop.
            if complete and node.batch_period > 0:
                time.sleep(node.batch_period)
        else:
            deadline = next_flush if complete else min(next_flush, next_discovery)
            node.wakeup.wait(min(deadline, time.monotonic() + 0.05))
    node.begin_stop()
    while not node.drained():
        if not node.take_pending():
            node.wakeup.wait(time.monotonic() + 0.01)
    node.close()
    report = node.report()
    for topic in report["missing"]:
        node.get_logger().warning(f"{topic}: no publisher ever appeared; nothing recorded")
    node.get_logger().info("stopped: " + json.dumps(report))
    print("SWQA_RECORDER_REPORT " + json.dumps(report), flush=True)
    return 0


def main(args=None):
    exit_now(run_node(RecorderNode, args=args, name="recorder",
                              body=record_until_signal))


if __name__ == "__main__":
    main()
