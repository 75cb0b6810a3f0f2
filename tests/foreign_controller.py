"""A foreign process on the run's domain: it answers every measured state at once with
the right sequence number and a thrust no controller of ours would command (123.456 N),
so a test can tell whether the plant ever applied one of its commands.

    python tests/foreign_controller.py DOMAIN
"""

import sys

import rclpy
from rclpy.node import Node
from swqa_msgs.msg import ControlCommand, MeasuredState

from swqa_graph import topics

SENTINEL_THRUST = 123.456


def main():
    rclpy.init(domain_id=int(sys.argv[1]))
    node = Node("foreign_controller")
    pub = node.create_publisher(ControlCommand, topics.COMMAND, topics.DATA_QOS)
    node.create_subscription(
        MeasuredState, topics.MEASURED_STATE,
        lambda m: pub.publish(ControlCommand(sequence=m.sequence, thrust=SENTINEL_THRUST)),
        topics.DATA_QOS)
    print("foreign controller up", flush=True)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
