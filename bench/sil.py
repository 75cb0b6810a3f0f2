"""SIL speed: lock-step wall time and real-time factor of S2 at 200 Hz and 1 kHz control,
the real-time mode's achieved control period (p50/p99), and, in the same run, the
middleware's lock-step limit: a two-process ping-pong round trip with the same executor.

    python bench/sil.py [--repeats 3]
"""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from swqa_graph.processes import NodeProcess, domain_lease, ros_env

HERE = Path(__file__).resolve().parent


def fly(scenario, *extra):
    """Reference, controller, plant (no recorder); return the plant's summary."""
    with domain_lease() as domain, tempfile.TemporaryDirectory() as logs:
        env = ros_env(domain)
        common = ["-p", f"scenario:={scenario}", *extra]
        nodes = [NodeProcess("reference", "swqa_reference", "reference_node",
                             common + ["-p", "use_sim_time:=true"], env, logs),
                 NodeProcess("controller", "swqa_controller", "controller_node",
                             common + ["-p", "use_sim_time:=true"], env, logs)]
        plant = NodeProcess("plant", "swqa_plant", "plant_node", common, env, logs)
        plant.wait(600)
        for node in nodes:
            node.stop()
        text = plant.output()
        plant.stop()
    line = [x for x in text.splitlines() if x.startswith("SWQA_PLANT_SUMMARY ")][-1]
    return json.loads(line.split(" ", 1)[1])


def pingpong():
    out = subprocess.run([sys.executable, str(HERE / "pingpong.py"), "--rounds", "2000"],
                         capture_output=True, text=True, timeout=120, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    rt = pingpong()
    print(f"middleware round trip (2 processes, events executor): median "
          f"{rt['median_ms']:.3f} ms, p99 {rt['p99_ms']:.3f} ms")
    limit = 5e-3 / (rt["median_ms"] * 1e-3)
    print(f"  -> lock-step limit at 200 Hz if a step cost one round trip: RTF {limit:.1f}")
    for label, extra in (("200 Hz", []), ("1 kHz", ["-p", "simulation.control_rate:=1000.0"])):
        runs = [fly("S2", *extra) for _ in range(args.repeats)]
        rtf = statistics.median(r["realtime_factor"] for r in runs)
        wall = statistics.median(r["wall_time"] for r in runs)
        steps = runs[0]["periods"]
        print(f"lock-step S2 at {label}: {steps} steps, wall {wall:.3f} s, real-time factor "
              f"{rtf:.2f} (median of {args.repeats}); {wall / steps * 1e3:.3f} ms per step "
              f"= {wall / steps / (rt['median_ms'] * 1e-3):.2f} round trips")
    r = fly("S2", "-p", "mode:=realtime")
    print(f"real-time S2 at 200 Hz: wall {r['wall_time']:.3f} s, period p50 "
          f"{r['period_p50'] * 1e3:.3f} ms, p99 {r['period_p99'] * 1e3:.3f} ms, max "
          f"{r['period_max'] * 1e3:.3f} ms, late commands {r['late']}")


if __name__ == "__main__":
    main()
