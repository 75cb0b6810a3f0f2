"""recorder: records topics of the graph to a rosbag2 MCAP bag, from raw subscriptions.

It waits for a publisher of every topic it is asked for, subscribes with a QoS matched
to what the publishers offer (reliable and transient-local when they all are), and,
once every subscription has matched, publishes a latched ``/swqa/recorder/ready`` so the
plant can start: nothing is missed at the beginning.

Its subscriptions are swqa_graph.rcl_reader RawReaders, and it is a loop node
(swqa_graph.container), alone or composed with the graph's nodes in one process: each
message comes with its receive and send times (the log and publish times of the bag),
and each take drains every pending message of every topic, at a fraction of an
executor's cost per message (bench/record.py), which matters on a lock-step's two cores.
Once recording it takes in batches, ``batch_period`` apart, its readers on a Wakeup of
their own that the loop does not wait on: a third less CPU per lock-step tick than waking
for each message (bench/sil.py prints the CPU per tick). With ``batch_period`` 0 they
share the loop's Wakeup and each message is taken as it comes.

SIGINT or SIGTERM: it keeps taking the messages sent or received before the signal (each
topic's queue is drained until a message sent and received after it shows up on it, or
none has come for ``drain_idle`` seconds; at most ``drain_max``), writes them, closes the
MCAP file and writes metadata.yaml, then writes a report (per topic: received, written,
failed (the write a full disk interrupted: its chunk may have partly reached the disk),
lost sequence numbers; topics that never appeared; whether every node announced the same
scenario; the error, when the bag could not be written) to the file its ``report``
parameter names, and exits 0; 1 when the bag could not be written (a full disk: what was
written before stays readable, swqa-bag reindex completes it).

The resolved scenario the nodes announce on /swqa/scenario is recorded like any topic and
also stored, with the project version, in metadata.yaml's custom_data
(``swqa.resolved_scenario``, ``swqa.version``) and in an MCAP metadata record ``swqa``:
a bag says by itself what was flown.
"""

import importlib
import json
import time

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Bool

from swqa_bag.bag_writer import BagWriter, qos_profile_dict
from swqa_bag.settings import RecorderSettings
from swqa_core.errors import ParameterError
from swqa_core.version import project_version
from swqa_graph import topics
from swqa_graph.cdr import CdrCodec, MalformedMessage
from swqa_graph.container import LoopNode
from swqa_graph.exit_codes import ExitCode
from swqa_graph.parameters import SwqaNode, declare_node_parameters
from swqa_graph.rcl_reader import RawReader, Wakeup
from swqa_graph.reports import write_report
from swqa_graph.spin import loop_main

# Types whose messages carry a ``sequence`` (one per tick): the recorder checks each
# topic of these for gaps as it records.
_SEQUENCED = ("swqa_msgs/msg/ReferenceState", "swqa_msgs/msg/PlantState",
              "swqa_msgs/msg/MeasuredState", "swqa_msgs/msg/ControlCommand",
              "swqa_msgs/msg/ControllerStatus")

__all__ = ["RecorderNode", "main", "sent_after_stop"]

# The recorder's history per topic. Discovery does not tell a publisher's history depth
# (it reads 0), and a latched topic delivers its whole history at once when the recorder
# matches (the reference: every tick of the flight): a deep keep-last history never drops
# one, and costs nothing until samples wait in it (Fast DDS allocates as they come).
_READER_DEPTH = 1_000_000


def sent_after_stop(source_ns, received_ns, stop_ns):
    """True for a message that belongs after the stop: sent *and* received after it
    [ns, system clock]. On one host a message published before the signal has a source
    time before it, however late this process's receive thread takes it in (under load,
    after another subscriber had it: docs/design.md, recorder durability); from another
    host, whose clock may be ahead, the receive time still keeps what came before the
    stop."""
    return min(source_ns, received_ns) > stop_ns


def message_class(type_name):
    package, _, name = type_name.split("/")
    return getattr(importlib.import_module(f"{package}.msg"), name)


class RecorderNode(SwqaNode, LoopNode):
    def __init__(self, wakeup=None, **node_options):
        super().__init__("swqa_recorder", **node_options)
        self.settings = st = declare_node_parameters(self, RecorderSettings,
                                                     scenario=False).settings
        self.topic_names = list(st.topics)
        self.flush_period, self.drain_idle = st.flush_period, st.drain_idle
        self.drain_max, self.batch_period = st.drain_max, st.batch_period
        try:
            self.writer = BagWriter(st.bag, chunk_size=st.chunk_size,
                                    compression=st.compression)
        except FileExistsError as exc:
            raise ParameterError(f"bag = {st.bag!r}: {exc}") from None
        except OSError as exc:
            raise ParameterError(f"bag = {st.bag!r}: cannot create it: {exc}") from None
        self.error = None             # why the bag could not be written, once it could not
        self.version = project_version()     # now, not on the way out (git describe)
        self.own_wakeup = wakeup is None or self.batch_period > 0
        self.wakeup = Wakeup() if self.own_wakeup else wakeup
        now = time.monotonic()
        self.next_discovery, self.next_flush, self.next_take = now, now + self.flush_period, now
        self.complete = False
        self.readers = {}             # topic -> RawReader
        self.handlers = {}
        self.received = {t: 0 for t in self.topic_names}
        self.lost = {t: 0 for t in self.topic_names}
        self.next_sequence = {}
        self.scenarios = []           # distinct resolved scenarios announced, in order
        self.stop_ns = None           # receive time of the stop signal, once stopping
        self.after_stop = set()       # topics that delivered a message sent after it
        self.last_wall = {}           # topic -> monotonic time of its last message
        self.ready_sent = False
        self.ready_pub = self.create_publisher(Bool, topics.RECORDER_READY, topics.LATCHED_QOS)
        self.get_logger().info(f"recording {', '.join(self.topic_names)} to {st.bag}")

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
            if self.stop_ns is not None and sent_after_stop(source_ns, received_ns,
                                                            self.stop_ns):
                self.after_stop.add(topic)
                return
            self.received[topic] += 1
            if self.error is None:
                try:
                    self.writer.write(topic, data, received_ns, source_ns,
                                      self.received[topic])
                except OSError as exc:
                    self.write_failed(exc)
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

    def write_failed(self, exc):
        """The bag cannot be written (a full disk, say): say so once, keep counting what
        arrives, and end with the error in the report (exit 1)."""
        if self.error is None:
            self.error = f"cannot write {self.writer.bag_dir}: {exc}"
            self.get_logger().error(f"{self.error}; recording stops, the bag keeps what "
                                    f"was written before")

    def flush(self):
        if self.error is None:
            try:
                self.writer.flush()
            except OSError as exc:
                self.write_failed(exc)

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
        entries = self.writer.topics
        return {"bag": str(self.writer.bag_dir),
                "topics": {t: {"received": self.received[t],
                               "written": entries.get(t, {}).get("count", 0),
                               "failed": entries.get(t, {}).get("failed", 0)}
                           for t in self.topic_names},
                "lost": {t: n for t, n in self.lost.items() if n},
                "missing": [t for t in self.topic_names if t not in self.readers],
                "scenarios": len(self.scenarios), "error": self.error}

    # -- the loop (swqa_graph.container) ----------------------------------------------
    def take(self):
        """Take what is waiting; once recording in batches, only every batch_period."""
        if self.batch_period > 0:
            now = time.monotonic()
            if now < self.next_take:
                return 0
            self.next_take = now + self.batch_period
        return self.take_pending()

    def due(self):
        times = [self.next_flush]
        if not self.complete:
            times.append(self.next_discovery)
        if self.batch_period > 0:
            times.append(self.next_take)
        return min(times)

    def on_time(self, now):
        if not self.complete and now >= self.next_discovery:
            self.complete = self.discover()
            self.next_discovery = now + _DISCOVERY_POLL
        if now >= self.next_flush:
            self.flush()
            self.next_flush = now + self.flush_period

    def stop(self):
        """Drain what came before the stop signal, close the bag, write the report."""
        self.begin_stop()
        while not self.drained():
            if not self.take_pending():
                self.wakeup.wait(time.monotonic() + 0.01)
        self.close()
        report = self.report()
        for topic in report["missing"]:
            self.get_logger().warning(f"{topic}: no publisher ever appeared; nothing recorded")
        self.get_logger().info("stopped: " + json.dumps(report))
        write_report(self.settings.report, report)
        self.exit_code = ExitCode.FAILED if self.error else ExitCode.OK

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
        try:
            if self.scenarios and self.error is None:
                self.writer.add_metadata("swqa", stored)
            self.writer.close()
        except OSError as exc:
            self.write_failed(exc)
        for reader in self.readers.values():
            reader.close()
        if self.own_wakeup:
            self.wakeup.close()


_DISCOVERY_POLL = 0.02   # [s] how often the graph is asked for new publishers


def main(args=None):
    loop_main(RecorderNode, "recorder", args=args)


if __name__ == "__main__":
    main()
