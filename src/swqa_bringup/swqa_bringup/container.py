"""graph_container: several of the graph's nodes in one process, on one loop.

    graph_container SPEC.json

SPEC lists the nodes and each one's ROS arguments (its own parameters file, ``-p`` and
``-r`` remaps: they apply to that node only):

    {"nodes": [{"node": "swqa_reference/reference_node", "ros_args": ["--params-file", "s2.yaml"]},
               {"node": "swqa_controller/controller_node", "ros_args": ["--params-file", "s2.yaml"]},
               {"node": "swqa_plant/plant_node", "ros_args": ["--params-file", "s2.yaml",
                                                               "-p", "mode:=lock_step"]}]}

Like a ROS 2 component container, it builds each node in the same process, each with its
own name and parameters, and runs them in one loop (swqa_graph.container): a lock-step
tick passes between them without a process switch. The nodes are those that ``ros2 run``
starts one per process (COMPOSABLE), the same classes and parameters; ``swqa-run
--composed`` uses it. The exit code is the first non-zero of the nodes'; a bad spec gives
one line and exit 2.
"""

import importlib
import json
import sys
from pathlib import Path

from swqa_graph.exit_codes import ExitCode
from swqa_graph.spin import exit_now, run_loop_nodes

__all__ = ["COMPOSABLE", "main", "spec_text"]

# package/executable -> the loop node class it runs (module:Class).
COMPOSABLE = {
    "swqa_reference/reference_node": "swqa_reference.reference_node:ReferenceNode",
    "swqa_controller/controller_node": "swqa_controller.controller_node:ControllerNode",
    "swqa_plant/plant_node": "swqa_plant.plant_node:PlantNode",
    "swqa_bag/recorder": "swqa_bag.recorder_node:RecorderNode",
}


def spec_text(nodes):
    """The SPEC JSON of [(package/executable, [ros args])]."""
    return json.dumps({"nodes": [{"node": n, "ros_args": list(a)} for n, a in nodes]},
                      indent=1)


def _factory(entry, where):
    if not isinstance(entry, dict) or set(entry) - {"node", "ros_args"} or "node" not in entry:
        raise ValueError(f"{where}: each node is {{node: package/executable, ros_args: "
                         f"[...]}}")
    name, args = entry["node"], entry.get("ros_args", [])
    if name not in COMPOSABLE:
        raise ValueError(f"{where}: {name!r} cannot be composed; composable: "
                         f"{', '.join(COMPOSABLE)}")
    if not isinstance(args, list) or not all(isinstance(a, str) for a in args):
        raise ValueError(f"{where}: ros_args of {name} must be a list of strings")
    module, _, cls = COMPOSABLE[name].partition(":")
    node_class = getattr(importlib.import_module(module), cls)

    def build(wakeup):
        return node_class(wakeup=wakeup, cli_args=["--ros-args", *args],
                          use_global_arguments=False)
    return build


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: graph_container SPEC.json", file=sys.stderr)
        exit_now(ExitCode.BAD_INPUT)
    try:
        spec = json.loads(Path(argv[0]).read_text())
        entries = spec["nodes"]
        factories = [_factory(e, argv[0]) for e in entries]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        print(f"graph_container: {argv[0]}: {exc}", file=sys.stderr)
        exit_now(ExitCode.BAD_INPUT)
    exit_now(run_loop_nodes(factories, args=[], name="graph_container"))


if __name__ == "__main__":
    main()
