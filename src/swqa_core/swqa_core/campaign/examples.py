"""The example campaigns of config/campaigns/ and the generated blocks of
docs/campaigns.md.

    python -m swqa_core.campaign.examples [--update-doc docs/campaigns.md]
                                          [--figures docs/figures] [--keep DIR]

Flies every example whole, in this process (they are sized to take seconds), and prints
the blocks; ``--update-doc`` rewrites them in the document (a test checks they are
current), ``--figures`` writes each example's report figures there
(campaign_<name>_*.png), ``--keep`` keeps the result directories.
"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

from ..analysis.docblocks import markdown_table, print_blocks, update_blocks
from .parallel import run_campaign
from ..analysis.outcome import OUTCOMES
from .report import figures, rate_text, rates_table, summary
from .spec import load_campaign

__all__ = ["EXAMPLES", "run_examples", "blocks", "main"]

EXAMPLES = ("S2_mass_inertia_lift", "S2_stall_gust_grid", "S2_real_turbulence_noise")
_SHOWN = (("altitude_loss_margin", "m"), ("stall_margin", "s"), ("level_margin", "s"),
          ("time_to_level", "s"), ("iae_y", "m"), ("alpha_abs_max_deg", "deg"),
          ("max_thrust", "N"))


def run_examples(directory):
    """Fly each example into ``directory``/<name> (fresh); returns {name: (directory,
    wall time [s])}."""
    out = {}
    for name in EXAMPLES:
        target = Path(directory) / name
        started = time.perf_counter()
        run_campaign(load_campaign(name), target, progress=False)
        out[name] = (target, time.perf_counter() - started)
    return out


def blocks(runs):
    """{block name: lines} of docs/campaigns.md from ``run_examples``' result."""
    rows, out = [], {}
    for name, (directory, _) in runs.items():
        s = summary(directory)
        rows.append([name, s["flights"], s["flown"],
                     *(rate_text(s["rates"][c]) for c in OUTCOMES),
                     ", ".join(f"{k} {v}" for k, v in s["reasons"].items()) or "-",
                     ", ".join(s["influential"]) or "-"])
        lines = rates_table(s) + [""]
        lines += markdown_table(["metric", "unit", "p5", "p50", "p95", "min", "max"],
                                [[m, unit, *(f"{s['percentiles'][m][i]:.4g}"
                                             for i in (1, 3, 5, 0, 6))]
                                 for m, unit in _SHOWN if s["percentiles"][m]])
        failed = s["failed"][:5]
        lines += ["", f"Flights that did not succeed: {len(s['failed'])}"
                  + (" (the first five):" if len(s["failed"]) > 5 else
                     (":" if failed else "."))]
        if failed:
            lines += [""] + markdown_table(["flight", "outcome", "reasons"],
                                           [[f["flight"], f["outcome"], f["reasons"]]
                                            for f in failed])
        out[f"campaign_{name}"] = lines
    out["campaign_examples"] = markdown_table(
        ["campaign", "flights", "flown", *OUTCOMES, "reasons", "keys most tied to failure"],
        rows)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(prog="examples", description=__doc__.split("\n\n")[0])
    parser.add_argument("--update-doc", help="rewrite the generated blocks of this file")
    parser.add_argument("--figures", help="write the examples' figures here")
    parser.add_argument("--keep", help="keep the result directories here")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="swqa_examples_") as scratch:
        runs = run_examples(args.keep or scratch)
        out = blocks(runs)
        print_blocks(out)
        for name, (directory, wall) in runs.items():
            print(f"{name}: {wall:.1f} s")
            if args.figures:
                figures(directory, args.figures, f"campaign_{name}")
    if args.update_doc:
        update_blocks(args.update_doc, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
