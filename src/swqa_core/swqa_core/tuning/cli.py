"""swqa-tune: choose the design for P(success) over a campaign, and prove it on held-out
flights.

    swqa-tune SPEC [--out DIR] [--workers N | --dask ADDRESS] [--evaluations N]
                   [--wall-time S] [--no-validation] [--quiet]
    swqa-tune report DIR [--out OUT]

SPEC is a tuning file (or a name under config/tuning/); the tuning goes to DIR (default
tuning/<name>): every evaluated candidate with its rows, the held-out campaigns, the
record (candidates.csv, training.csv, validation.csv, result.yaml), the tuned design as a
scenario file (<name>_tuned.yaml) and report.md with its figures. Run again with the same
SPEC and DIR, it continues from the candidates on disk (a larger --evaluations continues
the search). docs/tuning.md describes it all.
"""

import argparse
import sys
import time
from pathlib import Path

from ..errors import SwqaError
from .report import Record, held_out, write_report
from .search import tune
from .spec import load_tuning

__all__ = ["main"]


def _summary(directory):
    record = Record(directory)
    test, _ = held_out(record)
    train, _ = held_out(record, "training")
    best = record.result["best"]
    lines = [f"best: candidate {best['candidate']} "
             f"({', '.join(f'{k}={v}' for k, v in best['values'].items())})",
             f"training flights: paper's design {train['first']['success']['count']}/"
             f"{train['n']}, tuned {train['second']['success']['count']}/{train['n']}",
             f"held-out flights: paper's design {test['first']['success']['count']}/"
             f"{test['n']}, tuned {test['second']['success']['count']}/{test['n']}; the "
             f"tuned saves {test['saved']}, loses {test['lost']} (McNemar p = "
             f"{test['p']:.3g})"]
    return lines


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        if argv[:1] == ["report"]:
            parser = argparse.ArgumentParser(prog="swqa-tune report",
                                             description="write the report of a tuning")
            parser.add_argument("directory")
            parser.add_argument("--out", help="where report.md and its figures go "
                                              "(default: the directory)")
            args = parser.parse_args(argv[1:])
            print(f"report: {write_report(args.directory, args.out)}")
            print("\n".join(_summary(args.directory)))
            return 0
        parser = argparse.ArgumentParser(prog="swqa-tune", description=__doc__.split("\n\n")[0])
        parser.add_argument("spec", help="tuning file, or a name under config/tuning/")
        parser.add_argument("--out", help="tuning directory (default tuning/<name>)")
        where = parser.add_mutually_exclusive_group()
        where.add_argument("--workers", type=int, default=0,
                           help="worker processes on this machine, one thread each "
                                "(default: none, in this process)")
        where.add_argument("--dask", metavar="ADDRESS", help="an existing Dask scheduler")
        parser.add_argument("--evaluations", type=int,
                            help="budget: candidates in all (default: the file's)")
        parser.add_argument("--wall-time", type=float, metavar="S",
                            help="budget: seconds of flying (default: the file's)")
        parser.add_argument("--no-validation", action="store_true",
                            help="search only: no held-out flights, no record")
        parser.add_argument("--quiet", action="store_true", help="no progress lines")
        args = parser.parse_args(argv)
        if args.workers < 0:
            parser.error("--workers must be >= 0")
        if args.evaluations is not None and args.evaluations < 1:
            parser.error("--evaluations must be >= 1")
        if args.wall_time is not None and not args.wall_time > 0:
            parser.error("--wall-time must be > 0")
        spec = load_tuning(args.spec)
        directory = Path(args.out or Path("tuning") / spec.name)
        started = time.perf_counter()
        result = tune(spec, directory, workers=args.workers, address=args.dask,
                      evaluations=args.evaluations, wall_time=args.wall_time,
                      validate=not args.no_validation,
                      progress=None if args.quiet else sys.stderr)
        elapsed = time.perf_counter() - started
        print(f"== {spec.name}: {len(result['candidates'])} candidates, stopped by the "
              f"{result['reason']}; {elapsed:.1f} s ({result['executor']}) -> {directory}")
        if not args.no_validation:
            print(f"report: {write_report(directory)}")
            print("\n".join(_summary(directory)))
            print(f"tuned scenario: {directory / result['record']['scenario_file']}")
    except (SwqaError, FileNotFoundError) as exc:
        print(f"swqa-tune: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("swqa-tune: stopped; run the same command again to continue",
              file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
