"""reference_node: publishes the take-off reference and trim, one ReferenceState per control
tick, all of them at start-up.

The reference is a pure function of time (swqa_core ReferencePath, on the design model of
the scenario), so the node publishes every tick's sample, t_0 .. t_N, as soon as it
starts, on a latched topic whose history holds them all (topics.flight_qos): a
controller holds the reference of tick n long before the state of tick n, and during the
flight the reference costs the graph nothing (no clock to follow, no message per tick on
the lock-step's two cores). The node then stays up, so a late subscriber still gets the
whole path, until it is stopped.

The path's kernels (the trim's forces) run interpreted here (swqa_core.jit.interpreted,
bit for bit the compiled numbers): building the node takes 0.17 s of CPU, against 0.91 s
when it imported and loaded numba, CPU that the other nodes need while they all start
(bench/node_startup.py).
"""

from swqa_msgs.msg import ReferenceState

from swqa_core import jit

from swqa_graph import topics
from swqa_graph.conversions import reference_cdr
from swqa_graph.container import LoopNode
from swqa_graph.parameters import SwqaNode, declare_node_parameters
from swqa_graph.scenario_topic import announce_scenario
from swqa_graph.spin import loop_main


class ReferenceNode(SwqaNode, LoopNode):
    def __init__(self, wakeup=None, **node_options):
        super().__init__("swqa_reference", **node_options)
        self.scenario = declare_node_parameters(self).scenario
        sim = self.scenario.simulation
        ticks = sim.control_steps + 1
        with jit.interpreted():
            path = self.scenario.reference_path()
            samples = [path.sample(sim.tick_time(n)) for n in range(ticks)]
        qos = topics.flight_qos(ticks)
        self.pub = self.create_publisher(ReferenceState, topics.REFERENCE, qos)
        for n, sample in enumerate(samples):
            self.pub.publish(reference_cdr(sample, n))
        announce_scenario(self, self.scenario)
        self.get_logger().info(
            f"scenario {self.scenario.name}: published all {ticks} ticks at "
            f"{sim.control_rate:g} Hz; {topics.REFERENCE} QoS {topics.describe_qos(qos)}")


def main(args=None):
    loop_main(ReferenceNode, "reference_node", args=args)


if __name__ == "__main__":
    main()
