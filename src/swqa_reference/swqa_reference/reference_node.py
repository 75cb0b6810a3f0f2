"""reference_node: publishes the take-off reference and trim, one ReferenceState per
control tick of the sim clock.

The reference is a pure function of time (swqa_core ReferencePath, on the design model
of the scenario), so the node may
publish ahead of the clock: on each /clock message it publishes every tick up to
``lookahead`` ticks past the clock. A controller then never waits for the reference.
"""

from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from swqa_msgs.msg import ReferenceState

from swqa_core.errors import ParameterError
from swqa_graph import topics
from swqa_graph.conversions import reference_cdr
from swqa_graph.parameters import declare, declare_scenario, reject_undeclared
from swqa_graph.scenario_topic import announce_scenario
from swqa_graph.spin import main_wrapper


class ReferenceNode(Node):
    def __init__(self):
        super().__init__("swqa_reference")
        self.scenario = declare_scenario(self)
        self.lookahead = declare(self, "lookahead", 2,
                                 "[ticks] how far ahead of /clock the reference is published")
        if self.lookahead < 0:
            raise ParameterError(f"parameter lookahead must be an integer >= 0, "
                                 f"got {self.lookahead!r}")
        reject_undeclared(self)
        self.path = self.scenario.reference_path()
        sim = self.scenario.simulation
        self.last_tick = sim.control_steps
        self.next_tick = 0
        self.pub = self.create_publisher(ReferenceState, topics.REFERENCE, topics.DATA_QOS)
        self.create_subscription(Clock, topics.CLOCK, self.on_clock, topics.CLOCK_QOS)
        announce_scenario(self, self.scenario)
        self.get_logger().info(
            f"scenario {self.scenario.name}: {self.last_tick + 1} ticks at "
            f"{sim.control_rate:g} Hz, lookahead {self.lookahead}; {topics.REFERENCE} QoS "
            f"{topics.describe_qos(topics.DATA_QOS)}")

    def on_clock(self, msg):
        sim = self.scenario.simulation
        now = msg.clock.sec + msg.clock.nanosec * 1e-9
        current = int(round(now * sim.control_rate))
        upto = min(current + self.lookahead, self.last_tick)
        while self.next_tick <= upto:
            n = self.next_tick
            self.pub.publish(reference_cdr(self.path.sample(sim.tick_time(n)), n))
            self.next_tick += 1


def main(args=None):
    main_wrapper(ReferenceNode, "reference_node")


if __name__ == "__main__":
    main()
