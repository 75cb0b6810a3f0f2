"""player: publishes a rosbag2 MCAP bag's topics, as serialized CDR, without rosbag2.

Modes (``mode``):
  ``timed``      each message at its recorded log time, scaled by ``rate`` (1.0 = as
                 recorded, 2.0 = twice as fast);
  ``lock_step``  as fast as the subscribers accept: after each message the player waits
                 until every reliable subscriber has acknowledged it, so nothing is dropped.
Messages go out in log-time order across topics. ``topics`` selects (default: every
topic but /clock), ``remap`` renames (``["/from:=/to"]``), ``clock`` also plays the bag's
/clock. Before the first message the player waits for ``min_subscribers`` subscribers on
every played topic (at most ``wait_timeout`` seconds). Each topic is offered with the QoS
the bag recorded for it. At the end it writes a report (messages sent per topic, unacked,
wall time) to the file its ``report`` parameter names, and exits 0.

A bag that cannot be read stops the player at start: exit 2 and one line naming the file
and the problem. A truncated or damaged one (its recorder killed, say) is played up to
its last complete chunk, after a warning saying how much of it was recovered.
"""

import json
import os
import time
from pathlib import Path

from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from swqa_bag.bag_reader import BagError, read_raw
from swqa_bag.recorder_node import message_class
from swqa_bag.settings import PlayerSettings
from swqa_core.errors import ParameterError
from swqa_graph.parameters import SwqaNode, declare_node_parameters
from swqa_graph.processes import project_dds_profile
from swqa_graph.reports import write_report
from swqa_graph.spin import exit_now, run_node

__all__ = ["PlayerNode", "main", "qos_from_profiles"]


def qos_from_profiles(profiles):
    """The QoS to offer for a topic, from the bag's offered_qos_profiles (list of dicts)."""
    if not profiles:
        return QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    p = profiles[0]
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=max(int(p.get("depth", 10) or 10), 1000),
        reliability=(ReliabilityPolicy.BEST_EFFORT if p.get("reliability") == "best_effort"
                     else ReliabilityPolicy.RELIABLE),
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if p.get("durability") == "transient_local"
                    else DurabilityPolicy.VOLATILE))


class PlayerNode(SwqaNode):
    def __init__(self, **node_options):
        super().__init__("swqa_player", **node_options)
        self.settings = st = declare_node_parameters(self, PlayerSettings,
                                                     scenario=False).settings
        bag = st.bag
        self.mode, self.rate, self.clock = st.mode, st.rate, st.clock
        self.min_subscribers, self.wait_timeout = st.min_subscribers, st.wait_timeout
        self.ack_timeout = st.ack_timeout
        wanted, renames = st.topics, st.renames()
        try:
            self.contents = read_raw(bag)
        except BagError as exc:            # names the file and the problem
            raise ParameterError(f"bag = {bag!r}: {exc}") from None
        if self.contents.recovery:
            self.get_logger().warning(f"bag {self.contents.file}: {self.contents.recovery}; "
                                      "playing what was recovered")
        selected = [t for t in wanted if t] or [
            t for t in self.contents.types if t != "/clock" or self.clock]
        if self.clock and "/clock" not in selected and "/clock" in self.contents.types:
            selected.append("/clock")
        missing = [t for t in selected if t not in self.contents.types]
        if missing:
            raise ParameterError(f"topics = {list(wanted)}: not in the bag: "
                                 f"{', '.join(missing)}")
        self.topic_publishers = {}
        for topic in selected:
            qos = qos_from_profiles(self.contents.qos.get(topic))
            type_name = self.contents.types[topic]
            try:
                cls = message_class(type_name)
            except (ImportError, AttributeError, ValueError):
                raise ParameterError(f"bag = {bag!r}: {self.contents.file}: {topic} has type "
                                     f"{type_name!r}, not an installed message type") from None
            self.topic_publishers[topic] = self.create_publisher(
                cls, renames.get(topic, topic), qos)
        self.queue = [m for m in self.contents.messages if m[0] in self.topic_publishers]
        self.sent = {t: 0 for t in selected}
        self.unacked = 0
        self.lateness = []      # [s] timed: how long after its due time each message went
        self.get_logger().info(f"playing {len(self.queue)} messages of {', '.join(selected)} "
                               f"({self.mode}, rate {self.rate:g})")

    def wait_for_subscribers(self, executor):
        end = time.monotonic() + self.wait_timeout
        while time.monotonic() < end:
            if all(p.get_subscription_count() >= self.min_subscribers
                   for p in self.topic_publishers.values()):
                return True
            executor.spin_once(timeout_sec=0.02)
        lacking = [t for t, p in self.topic_publishers.items()
                   if p.get_subscription_count() < self.min_subscribers]
        self.get_logger().warning(f"starting without subscribers on {', '.join(lacking)}")
        return False

    def play(self, executor):
        self.wait_for_subscribers(executor)
        if not self.queue:
            return
        start_wall = time.monotonic()
        start_log = self.queue[0][1]
        ack = Duration(seconds=self.ack_timeout)
        for topic, log_time, data in self.queue:
            if self.mode == "timed":
                due = start_wall + (log_time - start_log) * 1e-9 / self.rate
                while True:
                    now = time.monotonic()
                    if now >= due:
                        break
                    time.sleep(min(due - now, 0.002))
                self.lateness.append(time.monotonic() - due)
            pub = self.topic_publishers[topic]
            pub.publish(data)
            self.sent[topic] += 1
            if self.mode == "lock_step" and not pub.wait_for_all_acked(ack):
                self.unacked += 1
        self.wall = time.monotonic() - start_wall

    def report(self):
        """Messages sent per topic, unacknowledged ones (lock_step), the wall time [s];
        in timed mode the lateness of the sends against the schedule [s]: never negative
        (no message goes early), its median, p99 and max (the machine's load decides)."""
        out = {"sent": self.sent, "unacked": self.unacked,
               "wall_time": getattr(self, "wall", 0.0)}
        if self.lateness:
            late = sorted(self.lateness)
            out.update(lateness_min=late[0], lateness_p50=late[len(late) // 2],
                       lateness_p99=late[min(len(late) - 1, int(0.99 * len(late)))],
                       lateness_max=late[-1])
        return out


def play_once(node, executor):
    """Play the bag, print the report, give late readers a moment, and finish."""
    node.play(executor)
    report = node.report()
    node.get_logger().info("done: " + json.dumps(report))
    write_report(node.settings.report, report)
    end = time.monotonic() + 0.3   # reliable samples still on their way to late readers
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.05)
    return 0


def use_player_dds_profile():
    """config/fastdds_player.xml in place of the project's default profile (or none): its
    1 ms heartbeat makes the lock-step's wait for acknowledgements about a millisecond.
    A profile the user chose is kept."""
    default = project_dds_profile()
    current = os.environ.get("FASTRTPS_DEFAULT_PROFILES_FILE")
    player = Path(default).with_name("fastdds_player.xml") if default else None
    if player is not None and player.is_file() and current in (None, "", default):
        os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(player)


def main(args=None):
    use_player_dds_profile()
    exit_now(run_node(PlayerNode, args=args, name="player", body=play_once,
                      executor_class=SingleThreadedExecutor))


if __name__ == "__main__":
    main()
