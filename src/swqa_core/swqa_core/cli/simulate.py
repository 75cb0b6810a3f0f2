"""swqa-simulate: fly a scenario offline (no ROS) and print its metrics.

    swqa-simulate S2 [--set section.key=value ...] [--json PATH]

The same metrics as ``swqa-run`` prints for the same scenario through the ROS graph, and
the same exit status: 0 success, 6 incomplete, 7 lost control, 8 fell (the outcome,
docs/outcomes.md); 2 for an invalid or refused scenario.
"""

import argparse
import json
import sys
import time

from ..analysis.metrics import scenario_metrics
from ..analysis.outcome import OUTCOME_EXIT_CODES
from ..analysis.summary import format_metrics
from ..errors import SwqaError
from ..scenario import load_scenario
from ..sim.simulate import simulate

__all__ = ["main"]


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-simulate", description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario", help="scenario name under config/scenarios/ or YAML path")
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a scenario key (repeatable)")
    parser.add_argument("--json", help="write the metrics to this file")
    args = parser.parse_args(argv)
    try:
        sc = load_scenario(args.scenario, sets=args.set)
        started = time.perf_counter()
        result = simulate(sc)
        elapsed = time.perf_counter() - started
    except (SwqaError, FileNotFoundError) as exc:
        print(f"swqa-simulate: {exc}", file=sys.stderr)
        return 2
    metrics = scenario_metrics(result.record, sc)
    print(f"== {sc.name} offline ({elapsed:.3f} s for {sc.simulation.duration:g} s of flight)")
    print("\n".join(format_metrics(metrics, sc)))
    if args.json:
        with open(args.json, "w") as out:
            json.dump(metrics, out, indent=2)
    return OUTCOME_EXIT_CODES[metrics["outcome"]]


if __name__ == "__main__":
    sys.exit(main())
