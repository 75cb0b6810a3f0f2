"""SIL speed: lock-step wall time and real-time factor of S2 at 200 Hz and 1 kHz control,
the real-time mode's achieved control period (p50/p99), and, in the same run, the
middleware's lock-step limit: a two-process ping-pong round trip with the same executor.

    python bench/sil.py [--repeats 3] [--dds-profile PATH|none]

``--dds-profile`` runs the graph with another Fast DDS profile file than
config/fastdds.xml (``none``: Fast DDS's own defaults), to measure what its short
reliability timers cost.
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


def fly(scenario, *extra, dds_profile=None):
    """Reference, controller, plant (no recorder); return the plant's summary."""
    with domain_lease() as domain, tempfile.TemporaryDirectory() as logs:
        env = ros_env(domain)
        if dds_profile:
            if dds_profile == "none":       # an empty profile file: Fast DDS's defaults
                dds_profile = str(Path(logs) / "none.xml")
                Path(dds_profile).write_text(
                    '<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"/>\n')
            env["FASTRTPS_DEFAULT_PROFILES_FILE"] = dds_profile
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


def pingpong(*extra):
    out = subprocess.run([sys.executable, str(HERE / "pingpong.py"), "--rounds", "2000", *extra],
                         capture_output=True, text=True, timeout=120, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def critical_path_compute(scenario="S2", repeats=2000):
    """Median wall time [s] of the work one lock-step step cannot overlap, done in this
    process: the plant decodes the command, advances one period and encodes its state;
    the controller decodes the state, steps the control law and encodes the command."""
    import time
    from swqa_core.scenario import load_scenario
    from swqa_core.sim.plant import PlantSimulator, initial_state
    from swqa_graph.conversions import (command_cdr, decode_command, decode_plant_state,
                                        msg_to_state, plant_state_cdr)
    sc = load_scenario(scenario)
    model, sim = sc.model(), sc.simulation
    path = sc.reference_path(model)
    plant = PlantSimulator(model, sc.disturbance(), sc.limits, sim.plant_rate,
                           sim.control_rate, initial_state(path.sample(0.0)))
    law = sc.controller_design().control_law(1.0 / sim.control_rate)
    health = {"rejected": 0, "late": 0, "stale": False, "limited": False}
    command = command_cdr(law.step(0.0, plant.state, path.sample(0.0)), 0, 0.0)
    times = []
    for n in range(min(repeats, sim.control_steps)):
        t, t1 = sim.tick_time(n), sim.tick_time(n + 1)
        ref = path.sample(t1)         # published ahead by the reference node: off the path
        start = time.perf_counter()
        cmd = decode_command(command)
        applied = plant.advance(t, cmd.thrust, cmd.pitch_moment)[:2]
        data = plant_state_cdr(n + 1, t1, plant.state, model.air_data(plant.state), applied,
                               (0.0, 0.0), health)
        state = decode_plant_state(data)
        command = command_cdr(law.step(t1, msg_to_state(state), ref), n + 1, t1)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--dds-profile", help="Fast DDS profile file for the graph, or none")
    args = parser.parse_args()
    rt_msg = pingpong()
    rt = pingpong("--raw")
    print(f"middleware round trip (2 processes, events executor): median "
          f"{rt_msg['median_ms']:.3f} ms, p99 {rt_msg['p99_ms']:.3f} ms with rclpy messages; "
          f"median {rt['median_ms']:.3f} ms, p99 {rt['p99_ms']:.3f} ms with serialized bytes "
          f"(as the nodes send)")
    limit = 5e-3 / (rt["median_ms"] * 1e-3)
    print(f"  -> lock-step limit at 200 Hz if a step cost one bytes round trip and no "
          f"compute: RTF {limit:.1f}")
    compute = critical_path_compute()
    floor = rt["median_ms"] * 1e-3 + compute
    print(f"critical-path compute of one step (plant RK4 + controller + codec, one process): "
          f"{compute * 1e3:.3f} ms\n  -> with the bytes round trip: {floor * 1e3:.3f} ms per "
          f"step, lock-step limit at 200 Hz RTF {5e-3 / floor:.1f}")
    if args.dds_profile:
        print(f"graph Fast DDS profile: {args.dds_profile}")
    for label, extra in (("200 Hz", []), ("1 kHz", ["-p", "simulation.control_rate:=1000.0"])):
        runs = [fly("S2", *extra, dds_profile=args.dds_profile) for _ in range(args.repeats)]
        rtf = statistics.median(r["realtime_factor"] for r in runs)
        wall = statistics.median(r["wall_time"] for r in runs)
        steps = runs[0]["periods"]
        print(f"lock-step S2 at {label}: {steps} steps, wall {wall:.3f} s, real-time factor "
              f"{rtf:.2f} (median of {args.repeats}); {wall / steps * 1e3:.3f} ms per step "
              f"= {wall / steps / (rt['median_ms'] * 1e-3):.2f} round trips")
    r = fly("S2", "-p", "mode:=realtime", dds_profile=args.dds_profile)
    print(f"real-time S2 at 200 Hz: wall {r['wall_time']:.3f} s, period p50 "
          f"{r['period_p50'] * 1e3:.3f} ms, p99 {r['period_p99'] * 1e3:.3f} ms, max "
          f"{r['period_max'] * 1e3:.3f} ms, late commands {r['late']}")


if __name__ == "__main__":
    main()
