"""What each node costs to start: per node class (reference, controller, plant), a fresh
process that inits rclpy on a domain of its own, builds the node from a resolved S2
parameters file and exits; the CPU [s] of the whole process, of building the node, and
whether numba was loaded.

    python bench/node_startup.py [--repeats 3]

The nodes of a run start together on two cores, so CPU spent here is start-up that the
others wait for.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from swqa_core.scenario import load_scenario
from swqa_graph.domains import domain_lease
from swqa_graph.params_file import ros_params_yaml
from swqa_graph.processes import ros_env

NODES = {"reference": "swqa_reference.reference_node:ReferenceNode",
         "controller": "swqa_controller.controller_node:ControllerNode",
         "plant": "swqa_plant.plant_node:PlantNode"}

# One node built in a process of its own; prints one JSON line.
_BUILD = """
import importlib, json, sys, time
import rclpy
module, name = sys.argv[2].split(":")
rclpy.init(args=["--ros-args", "--params-file", sys.argv[1]])
cls = getattr(importlib.import_module(module), name)
cpu = time.process_time()
node = cls()
built = time.process_time() - cpu
node.destroy_node()
rclpy.shutdown()
print(json.dumps({"build": built, "numba": "numba" in sys.modules}))
"""


def start_once(params, target, env):
    """(CPU of the whole process [s], CPU of building the node [s], numba loaded)."""
    before = _children_cpu()
    out = subprocess.run([sys.executable, "-c", _BUILD, str(params), target], env=env,
                         capture_output=True, text=True, check=True, timeout=120)
    report = json.loads(out.stdout.strip().splitlines()[-1])
    return _children_cpu() - before, report["build"], report["numba"]


def _children_cpu():
    t = os.times()
    return t.children_user + t.children_system


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    with domain_lease() as domain, tempfile.TemporaryDirectory() as scratch:
        params = Path(scratch) / "S2.yaml"
        params.write_text(ros_params_yaml(load_scenario("S2")))
        env = ros_env(domain)
        for label, target in NODES.items():
            runs = [start_once(params, target, env) for _ in range(args.repeats)]
            whole = statistics.median(r[0] for r in runs)
            build = statistics.median(r[1] for r in runs)
            numba = "loads numba" if any(r[2] for r in runs) else "no numba"
            print(f"{label}: {whole:.2f} s of CPU for the whole process, {build:.2f} s of it "
                  f"building the node; {numba} (medians of {args.repeats})")


if __name__ == "__main__":
    main()
