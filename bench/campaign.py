"""Campaign engine speed: this tree's compiled engine against the numpy engine of an
earlier revision, side by side in one run, with each target and whether it is met.

    python bench/campaign.py [--old-ref 4469c42] [--repeats 3] [--big 10000] [--quick]

The old revision is checked out in a temporary git worktree (removed at the end); every
measurement runs in a fresh process of its own (bench/engine_probe.py, or swqa-campaign
itself), the old and the new interleaved, ``repeats`` times each, and the medians are
compared. The compiled kernels' compile time is measured first, into an empty cache,
and printed apart; every later figure loads them from the cache (its load time is
printed too, and is part of only the start-up figure). Campaigns vary the plant's
mass, pitch inertia, lift slope, air density and the disturbance amplitude (the design
made once). The machine's load average and a pure-Python yardstick are printed with
the figures: other work shares the cores, so compare the ratios of one run.

Targets (a flight's ms = wall / flights):
  T1  10 000 S2_real flights in-process: >= 5x fewer ms per flight than the old engine
  T2  the same with --workers 2: >= 1.8x the throughput of in-process on one thread (the
      scaling over processes: each worker flies on one thread)
  T3  1000 S2 flights, a fresh swqa-campaign process (start-up included, the kernels
      cached): <= 1.5 s wall
  T4  one offline S2 flight (simulate, path and design given) after warm-up: <= 10 ms
  T5  the plant node's compute per control period (advance, measure, air data, wind,
      disturbance) on S2 and S2_real: no worse than the old engine's
"""

import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from engine_probe import campaign_mapping

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
PROBE = HERE / "engine_probe.py"


# A fresh process's first kernel call, timed from before the import of swqa_core.
_FIRST_KERNEL = ("import time; t = time.perf_counter(); "
                 "from swqa_core.model.aero import stall_blend; stall_blend(0.1, 0.2, 50.0); "
                 "print(time.perf_counter() - t)")


# What a fresh swqa-campaign imports before it reads its file.
_T3_IMPORTS = "import swqa_core.campaign.cli, swqa_core.campaign.parallel"


def load():
    return "load average %.2f %.2f %.2f" % os.getloadavg()


def yardstick(n=1_000_000):
    """Median wall time [s] of a fixed pure-Python loop (bench/offline.py's)."""
    times = []
    for _ in range(5):
        started = time.perf_counter()
        acc = 0.0
        for i in range(n):
            acc += i * 0.5
        times.append(time.perf_counter() - started)
    return statistics.median(times)


class Tree:
    """A swqa_core source tree and the environment its processes run in."""

    def __init__(self, name, root, cache=None):
        self.name, self.root = name, Path(root)
        self.env = dict(os.environ)
        self.env["PYTHONPATH"] = os.pathsep.join(
            [str(self.root / "src" / "swqa_core")] + [p for p in os.environ.get(
                "PYTHONPATH", "").split(os.pathsep) if p])
        self.env["SWQA_CONFIG_DIR"] = str(self.root / "config")
        if cache is not None:
            self.env["NUMBA_CACHE_DIR"] = str(cache)

    def run(self, argv, threads=None, timeout=3600):
        """(wall [s], stdout) of ``python argv`` in this tree's environment."""
        env = dict(self.env)
        if threads is not None:
            env["OMP_NUM_THREADS"] = str(threads)
        started = time.perf_counter()
        out = subprocess.run([sys.executable, *argv], env=env, capture_output=True,
                             text=True, timeout=timeout, cwd=self.root)
        wall = time.perf_counter() - started
        if out.returncode != 0:
            raise RuntimeError(f"{self.name}: {' '.join(map(str, argv))} failed:\n"
                               f"{out.stderr[-3000:]}")
        return wall, out.stdout

    def probe(self, *args, threads=None):
        _, stdout = self.run([str(PROBE), *map(str, args)], threads=threads)
        return json.loads(stdout.strip().splitlines()[-1])


def old_worktree(ref, where):
    """A detached git worktree of ``ref`` in ``where``; its short hash."""
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "--force",
                    str(where), ref], check=True, capture_output=True, text=True)
    return subprocess.run(["git", "-C", str(where), "rev-parse", "--short", "HEAD"],
                          check=True, capture_output=True, text=True).stdout.strip()


def median(values):
    return statistics.median(values)


def verdict(ok):
    return "PASS" if ok else "FAIL"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--old-ref", default="4469c42",
                        help="the revision of the old engine (default: the last numpy one)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--big", type=int, default=10000, help="flights of T1 and T2")
    parser.add_argument("--flights", type=int, default=1000, help="flights of T3")
    parser.add_argument("--quick", action="store_true",
                        help="1 repeat, 2000 flights for T1/T2 (a smoke run, not the targets)")
    args = parser.parse_args()
    if args.quick:
        args.repeats, args.big = 1, 2000
    rounds = range(args.repeats)
    scratch = Path(tempfile.mkdtemp(prefix="swqa_bench_"))
    try:
        short = old_worktree(args.old_ref, scratch / "old")
        old = Tree(f"old ({args.old_ref} = {short})", scratch / "old")
        new = Tree("new (this tree)", ROOT)
        print(f"# {os.cpu_count()} cores, {load()}; yardstick {yardstick() * 1e3:.1f} ms per "
              f"1e6 pure-Python float adds; old = {old.name}, new = {new.name}; medians of "
              f"{args.repeats}")

        # -- the compile, apart ---------------------------------------------------------
        cold = Tree("new, empty cache", ROOT, cache=scratch / "numba-cache")
        wall, out = cold.run(["-m", "swqa_core.cli.kernels"])
        print(f"compile: {wall:.1f} s for every kernel into an empty cache (a fresh clone's "
              f"`make setup` does it once): {out.strip()}")
        first = [float(new.run(["-c", _FIRST_KERNEL])[1]) for _ in rounds]
        print(f"cached: a process's first kernel call (numba's import and initialisation, "
              f"one kernel loaded from the cache) {median(first):.2f} s  [{load()}]")

        # -- T1, T2: 10 000 S2_real flights -------------------------------------------------
        chunk = 1000
        t1 = {"old": [], "new": [], "new1": [], "new_w2": []}
        timelines = []                          # --workers 2: when its chunks were written
        loaded = []
        for _ in rounds:
            t1["old"].append(old.probe("campaign", "S2_real", args.big, chunk, 0)["wall"])
            out = new.probe("campaign", "S2_real", args.big, chunk, 0)
            t1["new"].append(out["wall"])
            loaded.append(out["load"])
            t1["new1"].append(new.probe("campaign", "S2_real", args.big, chunk, 0,
                                        threads=1)["wall"])
            pool = new.probe("campaign", "S2_real", args.big, chunk, 2)
            t1["new_w2"].append(pool["wall"])
            timelines.append(pool)
        ms = {k: median(v) / args.big * 1e3 for k, v in t1.items()}
        print(f"(each new in-process run: its kernels loaded from the cache, and the warm-up "
              f"flights flown, in {median(loaded):.2f} s before the timing starts)")
        threads = len(os.sched_getaffinity(0))
        ratio = ms["old"] / ms["new"]
        print(f"T1 {args.big} S2_real flights in-process (chunks of {chunk}): old "
              f"{ms['old']:.2f} ms/flight, new {ms['new']:.2f} ms/flight on {threads} threads "
              f"(on 1 thread: {ms['new1']:.2f} ms/flight, {ms['old'] / ms['new1']:.1f}x): "
              f"{ratio:.1f}x fewer (target >= 5x): {verdict(ratio >= 5.0)}  [{load()}]")
        scaling = ms["new1"] / ms["new_w2"]
        print(f"T2 the same on --workers 2: new {ms['new_w2']:.2f} ms/flight = {scaling:.2f}x "
              f"the throughput of in-process on one thread (target >= 1.8x): "
              f"{verdict(scaling >= 1.8)}; {ms['new'] / ms['new_w2']:.2f}x that of in-process "
              f"on {threads} threads  [{load()}]")
        line = timelines[-1]
        steps = [b - a for a, b in zip(line["chunks_at"][::2], line["chunks_at"][2::2])]
        print(f"T2's timeline (the last run): the first chunk on disk {line['chunks_at'][0]:.2f} s "
              f"after the start, then one every {median(steps) if steps else math.nan:.2f} s per "
              f"worker, the last at "
              f"{line['chunks_at'][-1]:.2f} s, the table at {line['table_at']:.2f} s, the "
              f"command done at {line['wall']:.2f} s")

        # -- T3: 1000 S2 flights, a fresh swqa-campaign process -----------------------------
        spec = scratch / "bench_S2.yaml"
        mapping = campaign_mapping("S2", args.flights, 500)
        del mapping["name"]                     # a file's name is its own
        spec.write_text(yaml.safe_dump(mapping))
        t3 = {"old": [], "new": []}
        for k in rounds:
            for name, tree in (("old", old), ("new", new)):
                out = scratch / f"t3_{name}_{k}"
                wall, _ = tree.run(["-m", "swqa_core.campaign.cli", str(spec), "--out",
                                    str(out), "--no-report", "--quiet"])
                t3[name].append(wall)
                shutil.rmtree(out, ignore_errors=True)
        walls = {k: median(v) for k, v in t3.items()}
        print(f"T3 {args.flights} S2 flights, `swqa-campaign FILE --no-report --quiet` in a "
              f"fresh process (start-up and the kernels' cache load included): old "
              f"{walls['old']:.2f} s, new {walls['new']:.2f} s ({walls['old'] / walls['new']:.1f}x;"
              f" target <= 1.5 s): {verdict(walls['new'] <= 1.5)}  [{load()}]")
        # where T3's wall goes: a process that only imports the command's modules, one
        # that also makes its first kernel call, and the flights in a process past both
        parts = {"imports": [], "kernel": [], "flights": []}
        for _ in rounds:
            parts["imports"].append(new.run(["-c", _T3_IMPORTS])[0])
            parts["kernel"].append(new.run(["-c", _T3_IMPORTS + "; " + _FIRST_KERNEL])[0])
            parts["flights"].append(new.probe("campaign", "S2", args.flights, 500, 0)["wall"])
        part = {k: median(v) for k, v in parts.items()}
        print(f"T3's parts: interpreter and swqa-campaign's imports {part['imports']:.2f} s, "
              f"with numba's first kernel call {part['kernel']:.2f} s; the {args.flights} "
              f"flights (designs, kernels, metrics, tables) in a process past both "
              f"{part['flights']:.2f} s")

        # -- T4: one offline S2 flight -------------------------------------------------------
        t4 = {"old": [], "new": []}
        for _ in rounds:
            for name, tree in (("old", old), ("new", new)):
                t4[name].append(median(tree.probe("offline", "S2", 20)["times"]))
        flight = {k: median(v) * 1e3 for k, v in t4.items()}
        print(f"T4 one offline S2 flight after warm-up (simulate, path and design given; "
              f"median of 20 runs): old {flight['old']:.1f} ms, new {flight['new']:.2f} ms "
              f"(target <= 10 ms): {verdict(flight['new'] <= 10.0)}  [{load()}]")

        # -- T5: the plant node's compute per period ------------------------------------------
        parts, ok = [], True
        for scenario in ("S2", "S2_real"):
            t5 = {"old": [], "new": []}
            for _ in rounds:
                for name, tree in (("old", old), ("new", new)):
                    t5[name].append(median(tree.probe("plant", scenario, 15)["times"]))
            us = {k: median(v) * 1e6 for k, v in t5.items()}
            ok = ok and us["new"] <= us["old"]
            parts.append(f"{scenario} old {us['old']:.1f} us, new {us['new']:.1f} us "
                         f"({us['old'] / us['new']:.1f}x)")
        print(f"T5 the plant node's compute per control period (advance, measure, air data, "
              f"wind, disturbance; median of 15 replays of 1000 periods): {'; '.join(parts)} "
              f"(target: no worse): {verdict(ok)}  [{load()}]")
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force",
                        str(scratch / "old")], capture_output=True)
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
