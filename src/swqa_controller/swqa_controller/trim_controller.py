"""trim_controller: the open-loop baseline, and the smallest controller the plant accepts.

It answers every MeasuredState n with the reference trim of tick n (F-bar, Tq-bar of
(II.7)-(II.10)) and no feedback: u = 0 in (IV.1). Without feedback the SWQA does not
follow the path (in S1 it pitches over and falls), which is the point of a baseline.

It is also the template for swapping in a controller of your own (``swqa-run S1
--controller my_pkg:my_controller``); the protocol with the plant is:

- subscribe ``/swqa/plant/measured_state`` (MeasuredState: what the sensors report) and
  ``/swqa/reference`` (ReferenceState: the reference node publishes every tick at start-up,
  latched, so the reference of tick n is there long before the state; subscribe with a
  history that holds them all, swqa_graph.topics.flight_qos);
- publish one ``/swqa/controller/command`` (ControlCommand) per state, with
  ``sequence`` = the state's ``sequence``; in lock-step the plant waits for it and
  rejects (and counts) any other sequence or a non-finite value;
- QoS: swqa_graph.topics.DATA_QOS (reliable, transient local, depth 1000) otherwise;
- be the only publisher of the command topic: the plant takes commands from the one
  publisher it matched at the start and ignores (and counts) any other.

It uses ordinary rclpy messages, as any node may: only the graph's own nodes take the
byte-level shortcut of swqa_graph.cdr.
"""

from rclpy.node import Node
from swqa_msgs.msg import ControlCommand, MeasuredState, ReferenceState

from swqa_graph import topics
from swqa_graph.spin import main_wrapper


class TrimController(Node):
    def __init__(self):
        super().__init__("swqa_trim_controller")
        self.states = {}        # sequence -> MeasuredState waiting for its reference
        self.references = {}    # sequence -> ReferenceState waiting for its state
        self.pruned = 0         # references below this tick are gone
        self.pub = self.create_publisher(ControlCommand, topics.COMMAND, topics.DATA_QOS)
        self.create_subscription(MeasuredState, topics.MEASURED_STATE, self.on_state, topics.DATA_QOS)
        # The reference node publishes the whole path at start-up: a history for every
        # tick of a long flight (10 min at 200 Hz) keeps the first ticks (topics.flight_qos).
        self.create_subscription(ReferenceState, topics.REFERENCE, self.on_reference,
                                 topics.flight_qos(120_001))
        self.get_logger().info("open loop: trim of the reference only, no feedback")

    def on_state(self, msg):
        self.states[msg.sequence] = msg
        self.answer(msg.sequence)

    def on_reference(self, msg):
        self.references[msg.sequence] = msg
        self.answer(msg.sequence)

    def answer(self, n):
        if n not in self.states or n not in self.references:
            return
        state, ref = self.states.pop(n), self.references.pop(n)
        cmd = ControlCommand(sequence=n, thrust=ref.thrust, pitch_moment=ref.pitch_moment,
                             part_names="trim")
        cmd.part_thrust[0], cmd.part_pitch_moment[0] = ref.thrust, ref.pitch_moment
        cmd.header.stamp = state.header.stamp
        cmd.header.frame_id = "body"
        self.pub.publish(cmd)
        # References of ticks already answered are never needed again (pruned tick by
        # tick: a scan of the whole path at every tick would grow with the flight).
        for old in range(self.pruned, n):
            self.references.pop(old, None)
        self.pruned = max(self.pruned, n)


def main(args=None):
    main_wrapper(TrimController, "trim_controller", args=args)


if __name__ == "__main__":
    main()
