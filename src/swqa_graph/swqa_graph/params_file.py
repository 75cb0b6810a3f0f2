"""The ROS 2 parameters file of a resolved scenario: what swqa-run hands every node
(``--ros-args --params-file``), and what ``swqa-params`` prints for starting the nodes by
hand. ROS-free (PyYAML).
"""

import yaml

from swqa_core.scenario import nested

__all__ = ["ros_params_yaml"]


def ros_params_yaml(scenario, node="/**"):
    """A ROS 2 parameters file that sets every key of the resolved ``scenario`` (and
    ``scenario: ''``, so a node reads nothing else) for the nodes matching ``node``."""
    params = {"scenario": ""}
    params.update(nested(scenario.flat()))
    return yaml.safe_dump({node: {"ros__parameters": params}}, sort_keys=False,
                          default_flow_style=None, width=100)
