"""link_relay: one topic republished on another through an emulated link (swqa_link.link).

    ros2 run swqa_link link_relay --ros-args -p input:=/swqa/plant/measured_state \\
        -p output:=/swqa/link/measured_state -p delay_ticks:=2
    ros2 run swqa_link link_relay --ros-args -p input:=/swqa/plant/measured_state \\
        -p output:=/swqa/link/measured_state -p mode:=realtime -p delay:=0.01 \\
        -p jitter:=0.002 -p loss:=0.05

A reader remapped to ``output`` (``-r /swqa/plant/measured_state:=/swqa/link/measured_state``)
then sees the link; ``swqa-run --link`` does the wiring. ``lock_step`` delays by ticks and
needs no clock; ``realtime`` delays by wall seconds. Messages pass as serialized bytes;
in lock-step a message with ticks (MeasuredState, ControlCommand, ...) is decoded and
re-encoded with swqa_graph.cdr.CdrCodec, the codec of the nodes, to carry the payload of
an older tick under the current tick's sequence, time and stamp.

QoS: the graph's DATA_QOS on both sides (reliable, transient local, keep last 1000):
the writers and readers of the graph see the relay as one of their own, a loss happens
only where the relay decides it, and a reader that matches late still gets the start.

Start: the relay joins the topics only once the input has a publisher (whose type it
takes when ``type`` is empty) and the output a subscriber, within ``start_timeout`` (else
exit 3). A plant's start gate, which counts the relay among the readers of its state or
as the publisher of its commands, therefore opens only when the link is connected end
to end: the controller behind it is up.

What a lost message does to the plant (the plant's own late and watchdog logic; the
relay never stands in for anyone). Lock-step: a lost measured state is never answered,
and a lost command never arrives, so the plant's watchdog steps with the failsafe after
``command_timeout`` and counts a late period. Real time: the plant holds the last valid
command over the period and counts it late.

Stop (SIGINT, SIGTERM): it stops reading, delivers what is still in flight at its time,
and reports: the parameters; received, delivered, dropped,
reordered, pending (held at the end), malformed; in real time the achieved delay from
receipt to publication at the relay (p50, p99, max) and how late the relay published
against the drawn time (p99, max). The report goes to the file its ``report`` parameter
names (JSON), and to the log.
"""

import importlib
import json
import time

import numpy as np
import rclpy

from swqa_core.errors import ParameterError
from swqa_graph import topics
from swqa_graph.cdr import CdrCodec, MalformedMessage
from swqa_graph.exit_codes import ExitCode
from swqa_graph.parameters import SwqaNode, declare_node_parameters
from swqa_graph.reports import write_report
from swqa_graph.spin import main_wrapper, stop_requested
from swqa_link.link import LinkCounts, LockStepLink, RealtimeLink
from swqa_link.settings import RelaySettings

__all__ = ["LinkRelay", "main"]
_TICK_FIELDS = ("sequence", "t", "header_stamp_sec", "header_stamp_nanosec")
_IDLE = 0.05          # [s] longest wait between looks at the stop flag
_GATE_POLL = 0.01     # [s] how often the relay looks for its endpoints at the start


def message_class(type_name):
    """The rclpy message class of ``package/msg/Name``; ParameterError when there is none."""
    package, kind, name = (type_name.split("/") + ["", "", ""])[:3]
    try:
        if kind != "msg" or not name:
            raise ImportError("expected package/msg/Name")
        return getattr(importlib.import_module(f"{package}.msg"), name)
    except (ImportError, AttributeError) as exc:
        raise ParameterError(f"type = {type_name!r}: no message type ({exc})") from None


def retagger(msg_class):
    """``retag(old, new)`` for a type whose messages carry ticks: the CDR bytes of Record
    ``old`` with the tick fields of Record ``new``; with the codec to decode them. (None,
    None) for a type without a ``sequence``."""
    if "sequence" not in msg_class.get_fields_and_field_types():
        return None, None
    codec = CdrCodec(msg_class)
    tick = [f for f in _TICK_FIELDS if f in codec.Record._fields]

    def retag(old, new):
        return codec.encode(old._replace(**{f: getattr(new, f) for f in tick}))
    return retag, codec


class LinkRelay(SwqaNode):
    """The relay: parameters at construction, the link once both ends are there."""

    def __init__(self, **node_options):
        super().__init__("swqa_link", **node_options)
        self.settings = st = declare_node_parameters(self, RelaySettings,
                                                     scenario=False).settings
        self.type_name, self.mode = st.type, st.mode
        self.delay_ticks, self.delay, self.jitter = st.delay_ticks, st.delay, st.jitter
        self.loss, self.reorder, self.seed = st.loss, st.reorder, st.seed
        self.start_timeout = st.start_timeout
        for name in ("input", "output"):        # what the schema cannot say: names
            value = getattr(st, name)
            try:
                setattr(self, name, self.resolve_topic_name(value))
            except Exception as exc:   # noqa: BLE001  rclpy raises its own for a bad name
                raise ParameterError(f"{name} = {value!r}: no valid topic name "
                                     f"({exc})") from None
        if self.input == self.output:
            raise ParameterError(f"input and output are the same topic {self.input}")
        self.msg_class = message_class(self.type_name) if self.type_name else None
        self.link = None            # LockStepLink or RealtimeLink, once connected
        self.codec = None           # lock-step, a type with ticks: its CdrCodec
        self.malformed = 0
        self.pub = None
        self.sub = None

    # -- start ------------------------------------------------------------------------
    def connect(self, executor):
        """Wait for a publisher of input and a subscriber of output, then join both
        topics; False when the wait ended without them."""
        deadline = time.monotonic() + self.start_timeout
        while True:
            publishers = self.get_publishers_info_by_topic(self.input)
            readers = self.count_subscribers(self.output)
            if publishers and readers:
                break
            if stop_requested() or not rclpy.ok():
                return False
            if time.monotonic() > deadline:
                missing = ([f"a publisher of {self.input}"] if not publishers else []) + (
                    [f"a subscriber of {self.output}"] if not readers else [])
                self.get_logger().error(f"no link after start_timeout ({self.start_timeout:g}"
                                        f" s): missing {' and '.join(missing)}")
                return False
            executor.spin_once(timeout_sec=_GATE_POLL)
        offered = sorted({p.topic_type for p in publishers})
        if not self.type_name:
            if len(offered) > 1:
                raise ParameterError(f"type: the publishers of {self.input} offer "
                                     f"{', '.join(offered)}; say which")
            self.type_name = offered[0]
            self.msg_class = message_class(self.type_name)
        elif self.type_name not in offered:
            raise ParameterError(f"type = {self.type_name!r} differs from what the "
                                 f"publishers of {self.input} offer ({', '.join(offered)})")
        if self.mode == "lock_step":
            retag, self.codec = retagger(self.msg_class)
            self.link = LockStepLink(self.delay_ticks, self.loss, self.seed, retag)
        else:
            self.link = RealtimeLink(self.delay, self.jitter, self.loss, self.reorder, self.seed)
        self.pub = self.create_publisher(self.msg_class, self.output, topics.DATA_QOS)
        self.sub = self.create_subscription(self.msg_class, self.input, self.on_message,
                                            topics.DATA_QOS, raw=True)
        self.get_logger().info(f"{self.input} -> {self.output} [{self.type_name}]: "
                               f"{self.describe()}; QoS {topics.describe_qos(topics.DATA_QOS)}")
        return True

    def describe(self):
        if self.mode == "lock_step":
            what = (f"{self.delay_ticks} ticks, payload retagged" if self.codec
                    else f"{self.delay_ticks} messages")
            head = f"lock_step, delay {what}"
        else:
            head = (f"realtime, delay {self.delay * 1e3:g} ms +- {self.jitter * 1e3:g} ms, "
                    f"{'reordering' if self.reorder else 'FIFO'}")
        return f"{head}, loss {self.loss:g}, seed {self.seed}"

    # -- relaying ---------------------------------------------------------------------
    def on_message(self, data):
        if self.mode == "realtime":
            self.link.receive(data, time.monotonic())
            self.release()
            return
        if self.codec is not None:
            try:
                data = self.codec.decode(data)
            except MalformedMessage as exc:
                self.malformed += 1
                self.get_logger().warning(f"not relayed: malformed message ({exc}); "
                                          f"{self.malformed} so far")
                return
        for out in self.link.receive(data):
            self.pub.publish(out)

    def release(self):
        for out in self.link.release(time.monotonic()):
            self.pub.publish(out)

    def run(self, executor):
        """The body: connect, relay until a stop signal, deliver what is in flight,
        report; the exit code."""
        if not self.connect(executor):
            write_report(self.settings.report, self.report())
            return ExitCode.OK if stop_requested() else ExitCode.GRAPH_INCOMPLETE
        while rclpy.ok() and not stop_requested():
            due = self.link.next_due() if self.mode == "realtime" else None
            wait = _IDLE if due is None else min(_IDLE, max(0.0, due - time.monotonic()))
            executor.spin_once(timeout_sec=wait)
            if self.mode == "realtime":
                self.release()
        self.destroy_subscription(self.sub)
        if self.mode == "realtime":
            while (due := self.link.next_due()) is not None:
                time.sleep(max(0.0, due - time.monotonic()))
                self.release()
        write_report(self.settings.report, self.report())
        return ExitCode.OK

    def report(self):
        out = {"input": self.input, "output": self.output, "type": self.type_name,
               "mode": self.mode, "delay_ticks": self.delay_ticks, "delay": self.delay,
               "jitter": self.jitter, "loss": self.loss, "reorder": self.reorder,
               "seed": self.seed, "connected": self.link is not None,
               **(self.link.counts if self.link else LinkCounts()).as_dict(),
               "malformed": self.malformed}
        if self.mode == "realtime" and self.link and self.link.delays:
            delays, late = np.array(self.link.delays), np.array(self.link.lateness)
            out.update(delay_p50=float(np.percentile(delays, 50)),
                       delay_p99=float(np.percentile(delays, 99)), delay_max=float(delays.max()),
                       late_p99=float(np.percentile(late, 99)), late_max=float(late.max()))
        self.get_logger().info("stopped: " + json.dumps(out))
        return out


def main(args=None):
    main_wrapper(LinkRelay, "link_relay", args=args, body=LinkRelay.run)


if __name__ == "__main__":
    main()
