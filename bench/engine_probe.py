"""Timings of one swqa_core source tree, in a process of its own: what bench/campaign.py
runs for this tree and for the engine of another revision (its own git worktree), so
the two are measured side by side in one run. Only interfaces both revisions have are
used; every result is one JSON line on stdout.

    python bench/engine_probe.py campaign BASE FLIGHTS CHUNK WORKERS
    python bench/engine_probe.py offline SCENARIO RUNS
    python bench/engine_probe.py plant SCENARIO REPEATS

``campaign``: the wall time [s] of run_campaign (bench/campaign.py's varied keys, seed 7)
in-process (WORKERS 0; the engine's threads follow OMP_NUM_THREADS) or on WORKERS
worker processes (--workers), after the kernels (if the tree has any) are loaded: their loading is timed
apart (``load``); ``chunks_at`` and ``table_at``: when each chunk's file and flights.csv
were written [s after the start]. ``offline``: the wall times of ``simulate`` of SCENARIO with its path
and design made beforehand, after one warm-up run. ``plant``: the mean wall time per
control period of the plant node's calls (advance, measure, air_data, wind_at,
disturbance_at) on a replay of the offline flight's commands, per replay.
"""

import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

VARY = {
    "aircraft.mass": {"uniform": [-0.1, 0.1], "relative": True},
    "aircraft.inertia_y": {"uniform": [-0.1, 0.1], "relative": True},
    "aircraft.aero.CL1": {"uniform": [-0.1, 0.1], "relative": True},
    "aircraft.air_density": {"uniform": [-0.1, 0.1], "relative": True},
    "disturbance.amplitude": {"uniform": [-0.5, 0.5], "relative": True},
}


def campaign_mapping(base, flights, chunk):
    return {"name": f"bench_{base}", "base": base, "flights": flights, "seed": 7,
            "chunk": chunk, "vary": VARY}


def load_kernels():
    """Wall time [s] to load (or compile) this tree's kernels; 0 without any."""
    started = time.perf_counter()
    try:
        from swqa_core import jit
    except ImportError:
        return 0.0
    jit.compiled()
    try:
        from swqa_core.cli.kernels import warm_up
    except ImportError:                       # a tree of before the warm-up's own module
        warm_up = jit.warm_up
    warm_up()
    return time.perf_counter() - started


def campaign(base, flights, chunk, workers):
    from swqa_core.campaign.parallel import run_campaign
    from swqa_core.campaign.spec import campaign_from_mapping
    load = load_kernels()
    spec = campaign_from_mapping(campaign_mapping(base, int(flights), int(chunk)))
    directory = Path(tempfile.mkdtemp(prefix="swqa_probe_"))
    try:
        epoch = time.time()
        started, cpu = time.perf_counter(), time.process_time()
        run_campaign(spec, directory / "run", workers=int(workers), progress=False)
        wall, cpu = time.perf_counter() - started, time.process_time() - cpu
        # when each chunk's table reached the disk, and the whole table [s after start]
        chunks = sorted(f.stat().st_mtime - epoch
                        for f in (directory / "run" / "chunks").glob("*.parquet"))
        csv = directory / "run" / "flights.csv"
        table = csv.stat().st_mtime - epoch if csv.exists() else None
    finally:
        shutil.rmtree(directory, ignore_errors=True)
    return {"wall": wall, "cpu": cpu, "load": load, "chunks_at": chunks, "table_at": table}


def offline(name, runs):
    from swqa_core.scenario import load_scenario
    from swqa_core.sim.simulate import simulate
    load = load_kernels()
    sc = load_scenario(name)
    path = sc.reference_path()
    design = sc.controller_design(path)
    simulate(sc, design=design, path=path)
    times = []
    for _ in range(int(runs)):
        started = time.perf_counter()
        simulate(sc, design=design, path=path)
        times.append(time.perf_counter() - started)
    return {"times": times, "load": load}


def plant(name, repeats):
    from swqa_core.scenario import load_scenario
    from swqa_core.sim.plant import PlantSimulator
    from swqa_core.sim.simulate import simulate
    load = load_kernels()
    sc = load_scenario(name)
    result = simulate(sc)
    tick_time = sc.simulation.tick_time
    commands = [(tick_time(n), out.thrust, out.moment)
                for n, out in enumerate(result.outputs[:-1])]
    times = []
    for _ in range(int(repeats)):
        p = PlantSimulator(sc, tuple(result.record.state[0]))
        p.measure(0)
        started = time.perf_counter()
        for n, (t, thrust, moment) in enumerate(commands):
            p.advance(t, thrust, moment)
            t1 = tick_time(n + 1)
            p.measure(n + 1)
            p.air_data(t1)
            p.wind_at(t1)
            p.disturbance_at(t1)
        times.append((time.perf_counter() - started) / len(commands))
    return {"times": times, "load": load}


def main(argv):
    what, *args = argv
    out = {"campaign": campaign, "offline": offline, "plant": plant}[what](*args)
    out["pid_threads"] = os.environ.get("OMP_NUM_THREADS", "")
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1:])
