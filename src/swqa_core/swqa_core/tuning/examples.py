"""The shipped example (config/tuning/S2_real.yaml): its record in docs/tuning/S2_real/,
the tuned scenario config/scenarios/S2_real_tuned.yaml, and the generated blocks and
figures of docs/tuning.md.

    python -m swqa_core.tuning.examples [--from DIR] [--update-doc docs/tuning.md]
                                        [--figures docs/figures]

``--from DIR`` takes a finished tuning directory of the example (``swqa-tune S2_real
--workers 2`` writes tuning/S2_real; tens of minutes, ``make tuning``) and copies its
record (store.RECORD_FILES) into docs/tuning/S2_real/ and its tuned design into
config/scenarios/S2_real_tuned.yaml. Then, from the record alone, it prints the blocks,
rewrites them in the document (``--update-doc``) and draws the figures (``--figures``;
they fly a few held-out flights again). A test checks that the blocks are current, that
the record is of today's tuning file, that the tuned scenario is the record's best, and
flies a sample of the held-out and training flights again (``refly``).
"""

import argparse
import shutil
import sys
from pathlib import Path

import numpy as np

from ..analysis.docblocks import print_blocks, update_blocks
from ..campaign.engine import DesignCache, fly_flights
from ..scenario.config_paths import config_dir
from .report import Record, blocks, figures
from .search import scenario_file_text
from .store import RECORD_FILES

__all__ = ["EXAMPLE", "record_dir", "tuned_scenario_path", "refly", "main"]

EXAMPLE = "S2_real"


def record_dir():
    """docs/tuning/<EXAMPLE>: the committed record of the shipped example."""
    return config_dir().parent / "docs" / "tuning" / EXAMPLE


def tuned_scenario_path():
    return config_dir() / "scenarios" / f"{EXAMPLE}_tuned.yaml"


def adopt(directory):
    """Copy a finished tuning directory's record into record_dir() and write its tuned
    design as config/scenarios/<EXAMPLE>_tuned.yaml."""
    target = record_dir()
    target.mkdir(parents=True, exist_ok=True)
    for name in RECORD_FILES:
        shutil.copyfile(Path(directory) / name, target / name)
    record = Record(target)
    best = record.result["best"]
    train = record.candidates["candidate"].index(best["candidate"])
    c = record.candidates
    tuned_scenario_path().write_text(scenario_file_text(record.spec, best["values"], [
        f"{EXAMPLE} with the design swqa-tune chose for P(success) (config/tuning/"
        f"{EXAMPLE}.yaml):",
        f"candidate {best['candidate']} of {record.result['search']['evaluations']}, "
        f"{c['successes'][train]}/{c['flights'][train]} training flights to success "
        f"(10 s flights).",
        "docs/tuning.md: how it was chosen and how it does on held-out flights",
        f"(its record: docs/tuning/{EXAMPLE}/)."]))
    return target


def refly(record, sample=(("validation", 24, 8), ("training", 8, 4))):
    """Fly again, with both designs and in one batch of the campaign engine, a sample of
    the record's flights: for each (part, discordant, others) of ``sample``, the flights
    of ``part`` where the two designs' outcomes differ (up to ``discordant``) and the
    first ``others`` others.

    Returns
    -------
    list of str : each difference from the record (an outcome, or a metric beyond
    1e-6 relative and 1e-9 absolute); empty when the sample flies as recorded.
    """
    from .report import flight_scenarios
    jobs, scenarios = [], []
    for part, discordant, others in sample:
        table = getattr(record, part)
        differ = [k for k, a, b in zip(table["flight"], table["paper:outcome"],
                                       table["tuned:outcome"]) if a != b][:discordant]
        flights = differ + [k for k in table["flight"] if k not in differ][:others]
        built = flight_scenarios(record, flights, part)
        for column, label in ((0, "paper"), (1, "tuned")):
            for k in flights:
                jobs.append((part, table, k, label))
                scenarios.append(built[k][column])
    flown = fly_flights(scenarios, DesignCache(), np.zeros(0))
    problems = []
    for j, (part, table, k, label) in enumerate(jobs):
        i = table["flight"].index(k)
        if flown.outcome[j] != table[f"{label}:outcome"][i]:
            problems.append(f"{part} flight {k}, {label}: {flown.outcome[j]} (recorded "
                            f"{table[f'{label}:outcome'][i]})")
        for name in table:
            if not name.startswith(f"{label}:") or name.endswith((":outcome", ":criteria")):
                continue
            m = name.split(":", 1)[1]
            got, want = float(flown.metrics[m][j]), float(table[name][i])
            if not (np.isnan(got) and np.isnan(want)) and not np.isclose(
                    got, want, rtol=1e-6, atol=1e-9):
                problems.append(f"{part} flight {k}, {label}: {m} = {got!r} (recorded "
                                f"{want!r})")
    return problems


def main(argv=None):
    parser = argparse.ArgumentParser(prog="examples", description=__doc__.split("\n\n")[0])
    parser.add_argument("--from", dest="source", help="adopt this tuning directory's record")
    parser.add_argument("--update-doc", help="rewrite the generated blocks of this file")
    parser.add_argument("--figures", help="write the figures here")
    args = parser.parse_args(argv)
    if args.source:
        print(f"record: {adopt(args.source)}; scenario: {tuned_scenario_path()}")
    record = Record(record_dir())
    out = blocks(record)
    print_blocks(out)
    if args.figures:
        for name in figures(record, args.figures, f"tuning_{EXAMPLE}"):
            print(f"figure: {Path(args.figures) / name}")
    if args.update_doc:
        update_blocks(args.update_doc, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
