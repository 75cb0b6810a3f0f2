"""swqa-compare: controllers side by side over scenarios, offline and through the graph.

    swqa-compare [--laws lq px4 px4:path ardupilot ardupilot:path trim]
                 [--scenarios S1 S2 S2_stall S2_gust S2_real]
                 [--graph] [--out DIR] [--update-doc docs/baselines.md]

Flies every law over every scenario offline (swqa_core.analysis.comparison) and writes,
in ``--out``: ``comparison.md`` (the controller-neutral metrics: the outcome, altitude lost,
max |alpha| and time above alpha0, time to 15 m/s in level flight and the X used, the
thrust integral, max F/W, min F, final V and Gamma), ``comparison.json`` and one figure
per scenario with the laws overlaid. ``--graph`` flies each pair through the ROS graph
too (swqa-run's run_scenario, bags in DIR/bags) and reports, per pair, the largest
difference between the graph's metrics and the offline ones. ``--update-doc`` rewrites
the generated blocks of docs/baselines.md (the table, and each departure of a
baseline's path preset back to its autopilot's default).

    swqa-compare --campaign [--laws ...]
                 [--scenarios S2 S2_gust S2_stall S2_real S2_real_15s]
                 [--flights 200] [--processes 2] [--campaign-dir DIR]
                 [--update-doc docs/baselines.md]

``--campaign`` flies every law over every scenario as a campaign of ``--flights``
flights, the same flights for every law (swqa_core.reports.campaign_comparison), into
DIR/<scenario>/<law> (default docs/baselines/campaigns; a campaign already on disk is
not flown again), prints the paired comparison and, with ``--update-doc``, rewrites its
generated blocks of docs/baselines.md from the stored tables alone.
"""

import argparse
import json
import math
import sys
from pathlib import Path

from swqa_core.analysis.comparison import (LAWS, SCENARIOS, blocks, compare, figures,
                                           sensitivity, table)
from swqa_core.reports import campaign_comparison as campaigns
from swqa_core.analysis.docblocks import print_blocks, update_blocks
from swqa_core.analysis.transition import transition_metrics
from swqa_core.errors import SwqaError

__all__ = ["main", "graph_differences"]


def _difference(graph, offline):
    """|graph - offline| of one metric; a class or a list of criteria: 0 when equal, else
    inf; NaN on both sides (a flight that never reached level flight) is 0."""
    if isinstance(offline, (str, tuple, list, bool)):
        return 0.0 if graph == offline else math.inf
    if math.isnan(offline) and math.isnan(graph):
        return 0.0
    return abs(float(graph) - float(offline))


def graph_differences(results, out, say=print):
    """Fly each (law, scenario) of ``results`` through the graph; {(law, name): largest
    |graph - offline| over the metrics, or the run's failures}."""
    from swqa_bag.bag_reader import read_bag
    from swqa_bringup.bag_flight import flight_record
    from swqa_bringup.runner import run_scenario
    diffs = {}
    for (law, name), (sc, _, offline) in results.items():
        bag = Path(out) / "bags" / f"{name}_{law.replace(':', '_')}"
        run = run_scenario(sc, bag, say=lambda text: None)
        try:
            graph = transition_metrics(flight_record(read_bag(bag), sc), sc)
        except (ValueError, OSError) as exc:
            diffs[(law, name)] = f"no flight: {exc}"
            continue
        worst = max((_difference(graph[k], offline[k]) for k in offline), default=0.0)
        diffs[(law, name)] = worst
        say(f"  {name:14s} {law:10s} graph vs offline: max |diff| {worst:.3g}"
            + ("" if not run.failures else f"  (run: {run.failures[0].splitlines()[0]})"))
    return diffs


def _campaigns(args, parser):
    """swqa-compare --campaign (module docstring)."""
    laws = args.laws if args.laws != list(LAWS) else list(campaigns.LAWS)
    scenarios = (args.scenarios if args.scenarios != list(SCENARIOS)
                 else list(campaigns.SCENARIOS))
    unknown = [s for s in scenarios if s not in campaigns.CAMPAIGNS]
    if unknown:
        parser.error(f"--campaign: no campaign of {unknown[0]}; scenarios: "
                     f"{', '.join(campaigns.CAMPAIGNS)}")
    if "lq" not in laws:
        parser.error("--campaign: the comparison is paired against lq: give it in --laws")
    if args.flights < 1 or args.processes < 1:
        parser.error("--flights and --processes must be >= 1")
    try:
        record = campaigns.fly_campaigns(args.campaign_dir, laws, scenarios, args.flights,
                                         processes=args.processes)
        if record:
            print(f"flown: {record.get('wall_s', 0):.0f} s of wall time in all "
                  f"({record.get('runs', 1)} run(s), {record.get('processes')} processes)")
        blocks_ = campaigns.comparison_blocks(args.campaign_dir, laws, scenarios)
    except (SwqaError, FileNotFoundError) as exc:
        print(f"swqa-compare: {exc}", file=sys.stderr)
        return 2
    print_blocks(blocks_)
    if args.update_doc:
        update_blocks(args.update_doc, blocks_)
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-compare", description=__doc__.split("\n\n")[0])
    parser.add_argument("--laws", nargs="+", default=list(LAWS))
    parser.add_argument("--scenarios", nargs="+", default=list(SCENARIOS))
    parser.add_argument("--graph", action="store_true", help="also fly each through the graph")
    parser.add_argument("--out", default="bags/compare", help="output directory")
    parser.add_argument("--update-doc", help="rewrite the generated blocks of this file")
    parser.add_argument("--figures", help="write the figures here (default: --out)")
    parser.add_argument("--campaign", action="store_true",
                        help="fly campaigns of paired flights per law and scenario")
    parser.add_argument("--flights", type=int, default=campaigns.FLIGHTS,
                        help=f"flights per campaign (default {campaigns.FLIGHTS})")
    parser.add_argument("--processes", type=int, default=2,
                        help="campaigns flown at once (default 2)")
    parser.add_argument("--campaign-dir", default="docs/baselines/campaigns",
                        help="the campaigns' result directories (default "
                             "docs/baselines/campaigns)")
    args = parser.parse_args(argv)
    if args.campaign:
        return _campaigns(args, parser)
    try:
        results = compare(args.laws, args.scenarios)
    except (SwqaError, FileNotFoundError) as exc:
        print(f"swqa-compare: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lines = table(results)
    print("\n".join(lines))
    (out / "comparison.md").write_text("\n".join(lines) + "\n")
    (out / "comparison.json").write_text(json.dumps(
        {f"{name}/{law}": m for (law, name), (_, _, m) in results.items()}, indent=2))
    for path in figures(results, args.figures or out):
        print(path)
    if args.update_doc:
        update_blocks(args.update_doc, blocks(results, sensitivity()))
    if args.graph:
        diffs = graph_differences(results, out)
        (out / "graph_vs_offline.json").write_text(json.dumps(
            {f"{name}/{law}": d for (law, name), d in diffs.items()}, indent=2))
        bad = {k: d for k, d in diffs.items() if not isinstance(d, float) or d > 1e-9}
        if bad:
            print(f"swqa-compare: {len(bad)} flights differ between graph and offline: "
                  f"{sorted(bad)[:4]}", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
