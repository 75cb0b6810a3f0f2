"""The campaign driver's memory and the planning cost, at a million flights.

    python bench/campaign_driver.py [--flights 1000000] [--chunk 500] [--fly 8]
                                    [--duration 10] [--workers 0] [--report]
                                    [--whole DURATION]

A campaign of S2_mass_inertia_lift's keys with ``flights`` flights (S2, ``duration`` s
each, 10 s as the shipped campaigns):

1. planning: the seeds and values of every flight, chunk by chunk as the workers compute
   them (sampling.FlightPlan), against the per-flight SeedSequence of the old draws;
2. the driver while flying: ``swqa-campaign`` (in-process, or ``--workers N``) on a fresh
   directory, its VmRSS sampled every 0.2 s from outside beside the chunks on disk, and
   stopped with SIGINT after ``fly`` chunks (the rest would take hours on 2 cores);
3. the driver's end: the same campaign with every chunk but the last two already on
   disk (copies of a real chunk, the flight column renumbered), run to the end by
   ``run_campaign`` in a child process: done-set bookkeeping, the last two chunks flown,
   flights.parquet and flights.csv of all rows; its peak RSS (ru_maxrss).
   ``--report`` then times the summary and the report of that directory (they hold every
   row at once: what sets spec.MAX_FLIGHTS).
4. ``--whole DURATION``: every flight flown, each DURATION s long (short, so that a
   million fit in minutes), by ``run_campaign`` in a child process (``--workers``), its
   VmRSS sampled every second from outside beside the chunks on disk, to the end
   (flights.parquet and flights.csv written; no report).

Memory is the resident set [MiB] of the process named; the machine's load average is
printed beside the times (other work shares its cores).
"""

import argparse
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from swqa_core.campaign.results import CampaignDirectory
from swqa_core.campaign.sampling import plan_flights
from swqa_core.campaign.spec import campaign_from_mapping

VARY = {"aircraft.mass": {"uniform": [-0.1, 0.1], "relative": True},
        "aircraft.inertia_y": {"uniform": [-0.1, 0.1], "relative": True},
        "aircraft.aero.CL1": {"uniform": [-0.1, 0.1], "relative": True}}


def mapping(flights, chunk, duration):
    return {"name": "bench_driver", "base": "S2", "flights": flights, "seed": 11,
            "chunk": chunk, "overrides": {"simulation.duration": duration}, "vary": VARY}


def load():
    return "load average %.2f %.2f %.2f" % os.getloadavg()


def rss_mib(pid):
    """VmRSS [MiB] of process ``pid`` (None once it is gone)."""
    try:
        text = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return None
    return int(text.split("VmRSS:")[1].split()[0]) / 1024.0


def planning(spec, chunk):
    plan = plan_flights(spec)
    started = time.perf_counter()
    plan.seeds[range(spec.total)]
    seeds = time.perf_counter() - started
    started = time.perf_counter()
    for start in range(0, spec.total, chunk):
        flights = range(start, min(start + chunk, spec.total))
        plan.seeds[flights]
        plan.overrides_of(flights)
    new = time.perf_counter() - started
    sample = min(spec.total, 100_000)
    started = time.perf_counter()
    for k in range(sample):
        np.random.SeedSequence(spec.seed, spawn_key=(2, k)).generate_state(1)
    old = (time.perf_counter() - started) * spec.total / sample
    print(f"planning {spec.total} flights: every seed at once {seeds * 1e3:.1f} ms; in "
          f"chunks of {chunk} (as the workers do) seeds, values and each flight's overrides "
          f"{new:.2f} s ({new / spec.total * 1e6:.2f} us/flight); the old per-flight "
          f"SeedSequence alone {old:.1f} s ({old / spec.total * 1e6:.1f} us/flight, timed on "
          f"{sample})  [{load()}]")


def flying(path, directory, fly, workers):
    """Run swqa-campaign on a fresh directory; sample its RSS until ``fly`` chunks."""
    args = [sys.executable, "-m", "swqa_core.campaign.cli", str(path), "--out",
            str(directory), "--quiet", "--no-report"]
    if workers:
        args += ["--workers", str(workers)]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    samples, started = [], time.monotonic()
    try:
        while True:
            done = len(list((directory / "chunks").glob("*.parquet"))) \
                if (directory / "chunks").is_dir() else 0
            rss = rss_mib(proc.pid)
            if rss is None or proc.poll() is not None:
                break
            samples.append((time.monotonic() - started, done, rss))
            if done >= fly:
                break
            time.sleep(0.2)
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    how = f"--workers {workers}" if workers else "in-process"
    print(f"flying ({how}): the driver's VmRSS against the chunks on disk "
          f"(stopped by SIGINT: {err.strip()})")
    for chunks in range(fly + 1):
        at = [s for s in samples if s[1] == chunks]
        if at:
            print(f"  {chunks:3d} chunks on disk: {min(s[2] for s in at):6.0f} - "
                  f"{max(s[2] for s in at):6.0f} MiB  (t = {at[0][0]:.1f} s)")
    print(f"  peak while flying {max(s[2] for s in samples):.0f} MiB  [{load()}]")


def prefilled(spec, source, target, series):
    """``target``: the campaign with every chunk but the last two copied from the first
    chunk of ``source`` (a directory where it was flown), flights renumbered; its series
    too when ``series`` (the report reads them, the driver does not)."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    out = CampaignDirectory(target)
    out.create(spec, spec.base_scenario())
    (start, stop), = CampaignDirectory(source).done()[:1]
    stem = f"{start:010d}-{stop:010d}"
    table = pq.read_table(source / "chunks" / f"{stem}.parquet")
    npz = source / "chunks" / f"{stem}.npz"
    ranges = out.todo(spec.total, spec.chunk)[:-2]
    for a, b in ranges:
        part = table.slice(0, b - a).set_column(0, "flight", pa.array(np.arange(a, b)))
        name = f"{a:010d}-{b:010d}"
        if series:
            shutil.copyfile(npz, out.chunks / f"{name}.npz")
        pq.write_table(part, out.chunks / f"{name}.parquet")
    return len(ranges)


def child_end(target, workers):
    """In a child process: run the campaign in ``target`` to its end; print peak RSS."""
    from swqa_core.campaign.parallel import run_campaign
    spec = campaign_from_mapping(yaml.safe_load((Path(target) / "campaign.yaml").read_text())
                                 ["campaign"])
    started = time.perf_counter()
    run_campaign(spec, target, workers=workers, progress=False)
    print(f"{time.perf_counter() - started:.1f} "
          f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0:.0f}")


def whole(flights, chunk, duration, workers):
    scratch = Path(tempfile.mkdtemp(prefix="swqa_driver_"))
    try:
        path = scratch / "whole.yaml"
        path.write_text(yaml.safe_dump(mapping(flights, chunk, duration), sort_keys=False))
        target = scratch / "whole"
        proc = subprocess.Popen([sys.executable, __file__, "--child", "whole", str(path),
                                 str(workers), str(target)],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        samples, started = [], time.monotonic()
        while proc.poll() is None:
            rss = rss_mib(proc.pid)
            chunks = target / "chunks"
            done = len(list(chunks.glob("*.parquet"))) if chunks.is_dir() else 0
            if rss is not None:
                samples.append((time.monotonic() - started, done, rss))
            time.sleep(1.0)
        out, err = proc.communicate()
        if proc.returncode:
            raise SystemExit(f"the whole campaign failed: {err}")
        wall, peak = out.split()
        total = -(-flights // chunk)
        how = f"--workers {workers}" if workers else "in-process"
        print(f"whole ({how}): {flights} flights of {duration:g} s in {total} chunks, "
              f"{wall} s; the driver's VmRSS [MiB] by chunks on disk:")
        for tenth in range(11):
            at = [r for _, d, r in samples if d <= tenth * total // 10 and
                  d > (tenth - 1) * total // 10] if tenth else [r for _, d, r in samples
                                                                 if d == 0]
            if at:
                print(f"  {tenth * 10:3d} % ({tenth * total // 10:5d} chunks): "
                      f"{min(at):6.0f} - {max(at):6.0f}")
        print(f"  peak (ru_maxrss, flying and assembling) {peak} MiB  [{load()}]")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def child_whole(path, workers, target):
    from swqa_core.campaign.parallel import run_campaign
    from swqa_core.campaign.spec import load_campaign
    started = time.perf_counter()
    run_campaign(load_campaign(path), target, workers=workers, progress=False)
    print(f"{time.perf_counter() - started:.1f} "
          f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0:.0f}")


def child_report(target, what):
    from swqa_core.campaign.report import summary, write_report
    started = time.perf_counter()
    (summary if what == "summary" else write_report)(target)
    print(f"{time.perf_counter() - started:.1f} "
          f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0:.0f}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--flights", type=int, default=1_000_000)
    parser.add_argument("--chunk", type=int, default=500)
    parser.add_argument("--fly", type=int, default=8)
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--workers", type=int, default=0)
    parser.add_argument("--report", action="store_true")
    parser.add_argument("--whole", type=float, metavar="DURATION")
    parser.add_argument("--child", nargs="+", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        what, target, workers, *more = args.child
        if what == "end":
            child_end(target, int(workers))
        elif what == "whole":
            child_whole(target, int(workers), more[0])
        else:
            child_report(target, what)
        return
    if args.whole:
        whole(args.flights, args.chunk, args.whole, args.workers)
        return
    print(f"# {os.cpu_count()} cores, {load()}")
    spec = campaign_from_mapping(mapping(args.flights, args.chunk, args.duration))
    planning(spec, args.chunk)
    scratch = Path(tempfile.mkdtemp(prefix="swqa_driver_"))
    try:
        path = scratch / "bench_driver.yaml"
        path.write_text(yaml.safe_dump(mapping(args.flights, args.chunk, args.duration),
                                       sort_keys=False))
        flying(path, scratch / "flying", args.fly, args.workers)
        copies = prefilled(spec, scratch / "flying", scratch / "end", args.report)
        out = subprocess.run([sys.executable, __file__, "--child", "end", str(scratch / "end"),
                              str(args.workers)], capture_output=True, text=True)
        if out.returncode:
            raise SystemExit(f"the end failed: {out.stderr}")
        wall, peak = out.stdout.split()
        how = f"--workers {args.workers}" if args.workers else "in-process"
        print(f"the end ({how}, {args.duration:g} s flights): "
              f"{copies} chunks on disk, the last 2 flown, flights.parquet and flights.csv of "
              f"{args.flights} rows written: {wall} s, driver peak RSS {peak} MiB  [{load()}]")
        if args.report:
            for what in ("summary", "report"):
                out = subprocess.run([sys.executable, __file__, "--child", what,
                                      str(scratch / "end"), "0"], capture_output=True,
                                     text=True, check=True)
                wall, peak = out.stdout.split()
                print(f"{what} of the {args.flights} rows: {wall} s, peak RSS {peak} MiB "
                      f"({float(peak) * 1024 / args.flights:.1f} kB per flight)  [{load()}]")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
