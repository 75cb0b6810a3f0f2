"""Offline closed-loop speed: median wall time of one S2 run (5 s of flight, RK4 at 1 kHz,
control at 200 Hz) over 20 runs, and runs per second. The design is made once and is not
timed; the plant and the controller are (the path's tick samples are computed once per
path and clock, in the warm-up run). The first run, which loads the compiled kernels
from their cache on disk (or compiles them: ``python -m swqa_core.cli.kernels``), is timed apart.

    python bench/offline.py [--runs 20] [--scenario S2]
"""

import argparse
import resource
import statistics
import time

from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate


def python_speed_loop(n=1_000_000):
    """A fixed pure-Python workload [s]: the yardstick that makes one run's time comparable
    between machines (the offline run is pure-Python float arithmetic too)."""
    started = time.perf_counter()
    acc = 0.0
    for i in range(n):
        acc += i * 0.5
    return time.perf_counter() - started


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument("--scenario", default="S2")
    args = parser.parse_args()
    sc = load_scenario(args.scenario)
    path = sc.reference_path()
    started = time.perf_counter()
    design = sc.controller_design(path)
    design_time = time.perf_counter() - started
    started = time.perf_counter()
    simulate(sc, design=design, path=path)   # warm-up: loads the kernels, samples the path
    first = time.perf_counter() - started
    times = []
    for _ in range(args.runs):
        started = time.perf_counter()
        simulate(sc, design=design, path=path)
        times.append(time.perf_counter() - started)
    median = statistics.median(times)
    flight = sc.simulation.duration
    print(f"scenario {args.scenario}: {sc.simulation.control_steps} control steps, "
          f"{sc.simulation.control_steps * sc.simulation.substeps} RK4 steps")
    print(f"design (once):          {design_time * 1e3:8.2f} ms")
    print(f"first run (kernels loaded from the cache, path sampled): {first * 1e3:.1f} ms")
    print(f"one run, median of {args.runs}: {median * 1e3:8.2f} ms  (min {min(times) * 1e3:.2f},"
          f" max {max(times) * 1e3:.2f})")
    print(f"runs per second:        {1.0 / median:8.2f}")
    print(f"faster than real time:  {flight / median:8.1f} x   (target <= 10 ms)")
    loop = statistics.median(python_speed_loop() for _ in range(5))
    print(f"machine yardstick:      {loop * 1e3:8.2f} ms for 1e6 pure-Python float adds "
          f"(one run = {median / loop:.2f} of them)")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"peak memory (process):  {peak:8.1f} MiB")


if __name__ == "__main__":
    main()
