"""The resolved scenario on the graph: every node that holds one announces it, latched, on
/swqa/scenario (std_msgs/String, YAML), so a recorder stores it in the bag and can check
that every node flies the same one."""

from std_msgs.msg import String

from swqa_core.scenario import to_yaml
from swqa_graph import topics

__all__ = ["announce_scenario"]


def announce_scenario(node, scenario):
    """Publish ``scenario`` (resolved) on /swqa/scenario from ``node``; latched."""
    node.scenario_pub = node.create_publisher(String, topics.SCENARIO, topics.LATCHED_QOS)
    node.scenario_pub.publish(String(data=to_yaml(scenario)))
