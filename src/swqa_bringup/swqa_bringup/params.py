"""swqa-params: a resolved scenario as the ROS 2 parameters file every node takes.

    swqa-params S2 [--set section.key=value ...] [--node NAME] > s2.yaml
    ros2 run swqa_plant plant_node --ros-args --params-file s2.yaml

The file is what swqa-run hands every node (swqa_graph.params_file): ``scenario: ''`` and
every scenario key, so each node resolves exactly this scenario. Exit 2, naming the key
and where its value came from, for an invalid scenario.
"""

import argparse
import sys

from swqa_core.errors import SwqaError
from swqa_core.scenario import load_scenario
from swqa_graph.params_file import ros_params_yaml

__all__ = ["main"]


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-params", description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario", help="name under config/scenarios/ or YAML path")
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    parser.add_argument("--node", default="/**", help="the nodes the file applies to "
                        "(default /**: every node)")
    args = parser.parse_args(argv)
    try:
        scenario = load_scenario(args.scenario, sets=args.set)
    except (SwqaError, FileNotFoundError) as exc:
        print(f"swqa-params: {exc}", file=sys.stderr)
        return 2
    print(ros_params_yaml(scenario, args.node), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
