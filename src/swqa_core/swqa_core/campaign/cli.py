"""swqa-campaign: fly a campaign of offline flights, or report on one.

    swqa-campaign SPEC [--out DIR] [--workers N | --dask ADDRESS] [--dask-timeout S]
                       [--chunk N] [--no-report] [--quiet]
    swqa-campaign report DIR

SPEC is a campaign file (or a name under config/campaigns/); the results go to DIR
(default campaigns/<name>): campaign.yaml, flights.parquet, flights.csv, report.md and
its figures. A run that is stopped continues from its finished chunks when started
again with the same SPEC and DIR (any --chunk). docs/campaigns.md describes it all.

Exit status: 0 done; 1 the campaign could not finish (a Dask fault: the message says
what a rerun does); 2 a bad file, option or directory; 130 stopped by Ctrl-C. Every
error is one line on stderr.
"""

import argparse
import sys
import time
from pathlib import Path

from ..errors import SwqaError
from .parallel import DASK_TIMEOUT, CampaignError, CampaignStopped, run_campaign
from .report import summary, summary_lines, write_report
from .spec import load_campaign

__all__ = ["main"]


def _report(directory):
    path, s = write_report(directory)
    print("\n".join(summary_lines(s)))
    print(f"report: {path}")


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    flown = None                        # the result directory once every chunk is in
    try:
        if argv[:1] == ["report"]:
            parser = argparse.ArgumentParser(prog="swqa-campaign report",
                                             description="report on a campaign's results")
            parser.add_argument("directory")
            args = parser.parse_args(argv[1:])
            _report(args.directory)
            return 0
        parser = argparse.ArgumentParser(prog="swqa-campaign",
                                         description=__doc__.split("\n\n")[0])
        parser.add_argument("spec", help="campaign file, or a name under config/campaigns/")
        parser.add_argument("--out", help="result directory (default campaigns/<name>)")
        where = parser.add_mutually_exclusive_group()
        where.add_argument("--workers", type=int, default=0,
                           help="worker processes on this machine, one thread each "
                                "(default: none, in this process)")
        where.add_argument("--dask", metavar="ADDRESS", help="an existing Dask scheduler")
        parser.add_argument("--dask-timeout", type=float, default=DASK_TIMEOUT,
                            metavar="S", help="seconds to wait for the Dask scheduler, for a "
                            f"worker, and with no worker left (default {DASK_TIMEOUT:g})")
        parser.add_argument("--chunk", type=int, help="flights per chunk (default: the "
                                                      "file's, else 500)")
        parser.add_argument("--no-report", action="store_true", help="skip the report")
        parser.add_argument("--quiet", action="store_true", help="no progress")
        args = parser.parse_args(argv)
        if args.workers < 0:
            parser.error("--workers must be >= 0")
        if not args.dask_timeout > 0:
            parser.error("--dask-timeout must be > 0")
        spec = load_campaign(args.spec)
        if args.chunk is not None:
            spec = spec.with_chunk(args.chunk)
        directory = Path(args.out or Path("campaigns") / spec.name)
        started = time.perf_counter()
        run_campaign(spec, directory, workers=args.workers, address=args.dask,
                     progress=not args.quiet, timeout=args.dask_timeout)
        flown = directory
        elapsed = time.perf_counter() - started
        how = (f"Dask scheduler {args.dask}" if args.dask else
               f"{args.workers} worker processes" if args.workers else "in-process")
        print(f"== {spec.name}: {spec.total} flights in {elapsed:.1f} s ({how}) -> {directory}")
        if args.no_report:
            print("\n".join(summary_lines(summary(directory))))
        else:
            _report(directory)
    except CampaignStopped as exc:
        print(f"swqa-campaign: {exc}", file=sys.stderr)
        return 130
    except KeyboardInterrupt:           # before the first chunk, or while reporting
        print(f"swqa-campaign: stopped while reporting; swqa-campaign report {flown} writes "
              f"the report" if flown is not None else "swqa-campaign: stopped; run the same "
              f"command again to resume", file=sys.stderr)
        return 130
    except CampaignError as exc:
        print(f"swqa-campaign: {exc}", file=sys.stderr)
        return 1
    except (SwqaError, OSError) as exc:
        print(f"swqa-campaign: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
