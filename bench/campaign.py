"""Campaign speed: 1000 S2 flights varying the plant's mass, pitch inertia, lift slope,
air density and the disturbance amplitude (the design included: made once, the plant
varies), against the loop of single offline runs; the same with S2_real's models on;
10 000 flights in-process and on a LocalCluster of 2 workers.

    python bench/campaign.py [--flights 1000] [--sample 20] [--big 10000] [--skip-big]

The loop of single runs (``simulate(scenario)`` of each flight's resolved scenario, as
swqa-simulate does: path and design included, then the metrics) is timed on ``sample``
flights and extrapolated to ``flights``. Times are wall clock [s]; the machine's load
average is printed with them (other processes share its cores).
"""

import argparse
import os
import resource
import shutil
import tempfile
import time
from pathlib import Path

from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.campaign.parallel import run_campaign
from swqa_core.campaign.results import CampaignDirectory
from swqa_core.campaign.spec import campaign_from_mapping
from swqa_core.sim.simulate import simulate

VARY = {
    "aircraft.mass": {"uniform": [-0.1, 0.1], "relative": True},
    "aircraft.inertia_y": {"uniform": [-0.1, 0.1], "relative": True},
    "aircraft.aero.CL1": {"uniform": [-0.1, 0.1], "relative": True},
    "aircraft.air_density": {"uniform": [-0.1, 0.1], "relative": True},
    "disturbance.amplitude": {"uniform": [-0.5, 0.5], "relative": True},
}


def spec(base, flights, chunk):
    return campaign_from_mapping({"name": f"bench_{base}", "base": base, "flights": flights,
                                  "seed": 7, "chunk": chunk, "vary": VARY})


def timed_campaign(s, workers=0):
    """(wall time [s], CPU time of this process [s], Table) of a fresh run of
    CampaignSpec ``s`` (in-process, the CPU time is what an idle core would take)."""
    directory = Path(tempfile.mkdtemp(prefix="swqa_bench_"))
    try:
        started, cpu = time.perf_counter(), time.process_time()
        out = run_campaign(s, directory / "run", workers=workers, progress=False)
        return time.perf_counter() - started, time.process_time() - cpu, out.table()
    finally:
        shutil.rmtree(directory, ignore_errors=True)


def single_loop(s, sample):
    """Wall time [s] of ``sample`` single offline runs of the campaign's first flights."""
    directory = Path(tempfile.mkdtemp(prefix="swqa_bench_"))
    try:
        out = CampaignDirectory(directory)
        out.create(s, s.base_scenario())
        _, base, plan = out.open()
        started = time.perf_counter()
        for k in range(sample):
            sc = base.with_values(plan.overrides(k))
            scenario_metrics(simulate(sc).record, sc)
        return time.perf_counter() - started
    finally:
        shutil.rmtree(directory, ignore_errors=True)


def peak_rss_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def load():
    return "load average %.2f %.2f %.2f" % os.getloadavg()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--flights", type=int, default=1000)
    parser.add_argument("--sample", type=int, default=20)
    parser.add_argument("--chunk", type=int, default=500)
    parser.add_argument("--big", type=int, default=10000)
    parser.add_argument("--skip-big", action="store_true")
    args = parser.parse_args()
    print(f"# {os.cpu_count()} cores, {load()}")
    for base, target in (("S2", 5.0), ("S2_real", 10.0)):
        s = spec(base, args.flights, args.chunk)
        walls = {}
        for workers in (0, 2):
            walls[workers], cpu, _ = timed_campaign(s, workers)
            how = f"LocalCluster({workers})" if workers else "in-process"
            own = f", {cpu:.2f} s CPU" if not workers else ""
            print(f"{base}: {args.flights} flights {how:16s} {walls[workers]:6.2f} s wall"
                  f"{own} ({walls[workers] / args.flights * 1e3:.2f} ms/flight; target <= "
                  f"{target:g} s)  [{load()}]")
        loop = single_loop(s, args.sample)
        estimate = loop / args.sample * args.flights
        print(f"{base}: loop of single offline runs: {loop:.2f} s for {args.sample} flights"
              f" -> {estimate:.1f} s for {args.flights} (extrapolated): the campaign is "
              f"{estimate / walls[0]:.1f}x (in-process) and {estimate / walls[2]:.1f}x "
              f"(LocalCluster(2)) faster")
    print(f"peak RSS of this process so far: {peak_rss_mib():.0f} MiB")
    if args.skip_big:
        return
    s = spec("S2", args.big, args.chunk * 2)
    inproc, cpu, _ = timed_campaign(s, 0)
    print(f"S2: {args.big} flights in-process:      {inproc:7.2f} s wall, {cpu:.2f} s CPU "
          f"(peak RSS {peak_rss_mib():.0f} MiB)  [{load()}]")
    cluster, _, _ = timed_campaign(s, 2)
    print(f"S2: {args.big} flights LocalCluster(2): {cluster:7.2f} s  speed-up "
          f"{inproc / cluster:.2f}x  [{load()}]")


if __name__ == "__main__":
    main()
