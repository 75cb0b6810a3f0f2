"""The generated blocks of docs/outcomes.md: the bench's former no-fall verdict beside
each flight's outcome, for the plant-model scenarios and the shipped campaigns.

    python -m swqa_core.reports.outcomes [--update-doc docs/outcomes.md] [--keep DIR]

Also how close the campaigns' flights came to each limit (the smallest margin of each
criterion), and how the outcome rates of the turbulent campaign move when one default of
the ``outcome`` section changes (``VARIANTS``: the campaign flown again with it).

The former verdict ("no fall", until the outcome replaced it) held when, at every
sample, the altitude stayed within 0.5 m below the reference path, the sink rate over the
ground within 0.5 m/s, and the altitude within 0.5 m below the start. ``former_no_fall``
computes it from a flight's metrics (``tracking_altitude_margin``, ``sink_rate_max``,
``altitude_lost``), so it is judged on exactly the flights the outcome judges.
"""

import argparse
import math
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

from ..analysis.docblocks import markdown_table, print_blocks, update_blocks
from ..analysis.metrics import scenario_metrics
from ..analysis.outcome import OUTCOMES, criteria_of
from ..campaign.examples import run_examples
from ..campaign.parallel import run_campaign
from ..campaign.report import rate_text, summary
from ..campaign.results import CampaignDirectory
from ..campaign.spec import load_campaign
from ..scenario import load_scenario
from ..sim.simulate import simulate

__all__ = ["SCENARIOS", "VARIANTS", "former_no_fall", "scenario_rows", "campaign_rows",
           "limit_rows", "run_variants", "variant_rows", "blocks", "main"]

SCENARIOS = ("S1", "S2", "S2_stall", "S2_gust", "S2_real")
# One default of the outcome section changed at a time, on the turbulent campaign.
VARIANT_CAMPAIGN = "S2_real_turbulence_noise"
VARIANTS = (("outcome.level_window", 0.0), ("outcome.level_speed_band", 1.5),
            ("outcome.level_gamma_band", 2.0), ("outcome.stall_speed_min", 5.0),
            ("outcome.stall_time_max", 1.0), ("outcome.pitch_rate_max", 220.0))
_FORMER_TOLERANCE = 0.5      # [m] and [m/s]: the former verdict's two tolerances


def former_no_fall(m, k=None):
    """The former verdict of the flight of metrics ``m`` (flight ``k`` of arrays): a
    tuple (no fall, the limits it crossed)."""
    def value(name):
        return float(m[name] if k is None else m[name][k])

    crossed = [text for text, broken in (
        ("below the path", value("tracking_altitude_margin") < 0.0),
        ("sink rate", value("sink_rate_max") > _FORMER_TOLERANCE),
        ("below the start", value("altitude_lost") > _FORMER_TOLERANCE)) if broken]
    return not crossed, tuple(crossed)


def _former_text(verdict):
    ok, crossed = verdict
    return "yes" if ok else "NO (" + ", ".join(crossed) + ")"


def scenario_rows(names=SCENARIOS):
    """One row per scenario, flown offline for its own duration."""
    rows = []
    for name in names:
        sc = load_scenario(name)
        m = scenario_metrics(simulate(sc).record, sc)
        level = m["time_to_level"]
        rows.append([name, f"{sc.simulation.duration:g}", _former_text(former_no_fall(m)),
                     m["outcome"] + (f" ({', '.join(m['criteria'])})" if m["criteria"] else ""),
                     "yes" if m["tracking_ok"] else "NO",
                     f"{level:.2f}" if level == level else "never",
                     f"{m['altitude_lost']:.3f}"])
    return markdown_table(["scenario", "duration [s]", "former verdict: no fall", "outcome",
                           "tracks the path", "time to level [s]", "altitude lost [m]"],
                          rows)


def campaign_rows(runs):
    """One row per campaign of ``run_examples``' result: the former no-fall rate beside
    each outcome's rate, over the same flights."""
    rows = []
    for name, (directory, _) in runs.items():
        s = summary(directory)
        table = CampaignDirectory(directory).table().to_pydict()
        flown = [k for k, o in enumerate(table["outcome"]) if o != "refused"]
        former = sum(former_no_fall(table, k)[0] for k in flown)
        rows.append([name, s["flown"], f"{former}/{len(flown)}",
                     *(rate_text(s["rates"][c]) for c in OUTCOMES)])
    return markdown_table(["campaign", "flown", "former: no fall", *OUTCOMES], rows)


# The shipped campaigns fly the take-off: its criteria.
_LIMIT_CRITERIA = criteria_of("takeoff")


def limit_rows(runs):
    """One row per campaign: the smallest margin of each criterion over its flown
    flights (how close the nearest flight came to the limit; negative: beyond it)."""
    rows = []
    for name, (directory, _) in runs.items():
        s = summary(directory)
        table = CampaignDirectory(directory).table().to_pydict()
        flown = [k for k, o in enumerate(table["outcome"]) if o != "refused"]
        cells = []
        for c in _LIMIT_CRITERIA:
            values = [table[f"{c.name}_margin"][k] for k in flown]
            values = [v for v in values if v is not None and math.isfinite(v)]
            cells.append(f"{min(values):+.3g} {c.unit}" if values else "-")
        rows.append([name, s["flown"], *cells])
    return markdown_table(["campaign", "flown", *(c.name for c in _LIMIT_CRITERIA)], rows)


def run_variants(directory, variants=VARIANTS, campaign=VARIANT_CAMPAIGN):
    """Fly ``campaign`` once per variant (key, value) into ``directory``; {(key, value):
    result directory}."""
    spec = load_campaign(campaign)
    out = {}
    for key, value in variants:
        changed = replace(spec, name=f"{spec.name}_{key.split('.')[-1]}",
                          overrides={**spec.overrides, key: value})
        target = Path(directory) / changed.name
        run_campaign(changed, target, progress=False)
        out[(key, value)] = target
    return out


def variant_rows(runs, variants):
    """The default's rates, then one row per changed default."""
    spec = load_campaign(VARIANT_CAMPAIGN)
    base = spec.base_scenario()
    rows = []
    for label, directory in [("defaults", runs[VARIANT_CAMPAIGN][0])] + [
            (f"`{key}` = {value:g} (default {base.flat()[key]:g})", d)
            for (key, value), d in variants.items()]:
        s = summary(directory)
        rows.append([label, *(rate_text(s["rates"][c]) for c in OUTCOMES)])
    return markdown_table(["outcome limits", *OUTCOMES], rows)


def blocks(runs, variants):
    """{block name: lines} of docs/outcomes.md."""
    return {"outcomes_scenarios": scenario_rows(), "outcomes_campaigns": campaign_rows(runs),
            "outcomes_limits": limit_rows(runs),
            "outcomes_variants": variant_rows(runs, variants)}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="outcomes", description=__doc__.split("\n\n")[0])
    parser.add_argument("--update-doc", help="rewrite the generated blocks of this file")
    parser.add_argument("--keep", help="keep the campaigns' result directories here")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="swqa_outcomes_") as scratch:
        where = Path(args.keep or scratch)
        out = blocks(run_examples(where), run_variants(where / "variants"))
    print_blocks(out)
    if args.update_doc:
        update_blocks(args.update_doc, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
