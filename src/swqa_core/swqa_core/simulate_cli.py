"""swqa-simulate: fly a scenario offline (no ROS) and print its metrics.

    python -m swqa_core.simulate_cli S2 [--set section.key=value ...] [--json PATH]

The same metrics as ``swqa-run`` prints for the same scenario through the ROS graph.
"""

import argparse
import json
import sys
import time

from .errors import SwqaError
from .metrics import flight_metrics
from .scenario import load_scenario, parse_overrides
from .simulate import simulate
from .summary import format_metrics

__all__ = ["main"]


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-simulate", description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario")
    parser.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE")
    parser.add_argument("--json", help="write the metrics to this file")
    args = parser.parse_args(argv)
    try:
        sc = load_scenario(args.scenario, parse_overrides(args.set))
        model = sc.model()
        started = time.perf_counter()
        result = simulate(sc, model=model)
        elapsed = time.perf_counter() - started
    except (SwqaError, FileNotFoundError) as exc:
        print(f"swqa-simulate: {exc}", file=sys.stderr)
        return 2
    metrics = flight_metrics(result.record, model, sc.path.t_N, sc.no_fall)
    print(f"== {sc.name} offline ({elapsed:.3f} s for {sc.simulation.duration:g} s of flight)")
    print("\n".join(format_metrics(metrics, sc.name)))
    if args.json:
        with open(args.json, "w") as out:
            json.dump(metrics, out, indent=2)
    return 0 if metrics["no_fall"] else 1


if __name__ == "__main__":
    sys.exit(main())
