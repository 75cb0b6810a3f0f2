"""SIL speed, all in one run: the middleware's lock-step limit, the graph's lock-step
real-time factor with and without the recorder, the start-up and shutdown cost of
swqa-run, the real-time mode's period, the plant's compute per control period (S2 and
S2_real), and the CDR codec against rosbags' serializer.

    python bench/sil.py [--repeats 3] [--dds-profile PATH|none]

The limit of a lock-step step is one middleware round trip (two processes, serialized
bytes, each side as the plant and the controller take them) plus the compute on the
critical path (the plant's advance, measure and encode, the controller's decode, step
and encode), measured here in one process. ``--dds-profile`` runs the graph with another
Fast DDS profile than config/fastdds.xml (``none``: Fast DDS's own defaults).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from swqa_core.cli.scenario import ros_params_yaml
from swqa_core.scenario import load_scenario
from swqa_graph.processes import NodeProcess, domain_lease, executable, ros_env

HERE = Path(__file__).resolve().parent
PERIOD = 5e-3          # [s] 200 Hz


def fly(scenario, *plant_args, dds_profile=None, sets=()):
    """Reference, controller, plant (no recorder) of ``scenario`` with ``sets``; the
    plant's summary. ``plant_args``: ROS arguments of the plant only."""
    with domain_lease() as domain, tempfile.TemporaryDirectory() as logs:
        env = ros_env(domain)
        if dds_profile:
            if dds_profile == "none":       # an empty profile file: Fast DDS's defaults
                dds_profile = str(Path(logs) / "none.xml")
                Path(dds_profile).write_text(
                    '<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"/>\n')
            env["FASTRTPS_DEFAULT_PROFILES_FILE"] = dds_profile
        params = Path(logs) / "scenario_params.yaml"
        params.write_text(ros_params_yaml(load_scenario(scenario, sets=sets)))
        common = ["--params-file", str(params)]
        nodes = [NodeProcess("reference", "swqa_reference", "reference_node", common, env,
                             logs),
                 NodeProcess("controller", "swqa_controller", "controller_node", common,
                             env, logs)]
        plant = NodeProcess("plant", "swqa_plant", "plant_node", common + list(plant_args),
                            env, logs)
        plant.wait(600)
        for node in nodes:
            node.stop()
        text = plant.output()
        plant.stop()
    line = [x for x in text.splitlines() if x.startswith("SWQA_PLANT_SUMMARY ")][-1]
    return json.loads(line.split(" ", 1)[1])


def swqa_run(scenario="S2"):
    """swqa-run as a user runs it: (its wall time [s], the plant's summary)."""
    with tempfile.TemporaryDirectory() as bags:
        out = Path(bags) / "summary.json"
        env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
        started = time.monotonic()
        subprocess.run([str(executable("swqa_bringup", "swqa-run")), scenario, "--bag", "b",
                        "--bags-dir", bags, "--json", str(out)], capture_output=True,
                       check=True, env=env, timeout=300)
        wall = time.monotonic() - started
        return wall, json.loads(out.read_text())["plant"]


def pingpong(*extra):
    out = subprocess.run([sys.executable, str(HERE / "pingpong.py"), "--rounds", "2000", *extra],
                         capture_output=True, text=True, timeout=120, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def critical_path_compute(scenario="S2", repeats=1000):
    """Median wall times [s] of one lock-step step's compute, done in this process: the
    plant decodes the command, advances one period, measures and encodes its states; the
    controller decodes the measured state, steps its law and encodes the command.
    Returns (the whole, the plant's advance + measure alone)."""
    from swqa_core.control.factory import make_controller
    from swqa_core.sim.plant import PlantSimulator, initial_state
    from swqa_graph.conversions import (command_cdr, decode_command, decode_measured_state,
                                        measured_state_cdr, msg_to_state, plant_state_cdr)
    sc = load_scenario(scenario)
    sim = sc.simulation
    path = sc.reference_path()
    plant = PlantSimulator(sc, initial_state(path.sample(0.0)))
    law = make_controller(sc)
    health = {"rejected": 0, "late": 0, "stale": False, "foreign": 0}
    command = command_cdr(law.step(0.0, plant.measure(0), path.sample(0.0)), 0, 0.0)
    whole, plant_only = [], []
    for n in range(min(repeats, sim.control_steps)):
        t, t1 = sim.tick_time(n), sim.tick_time(n + 1)
        ref = path.sample(t1)         # published ahead by the reference node: off the path
        start = time.perf_counter()
        cmd = decode_command(command)
        period = plant.advance(t, cmd.thrust, cmd.pitch_moment)
        measured = plant.measure(n + 1)
        mid = time.perf_counter()
        data = measured_state_cdr(n + 1, t1, measured, n + 1)
        plant_state_cdr(n + 1, t1, plant.state, plant.air_data(t1), plant.wind_at(t1), period,
                        plant.disturbance_at(t1), health)
        state = decode_measured_state(data)
        command = command_cdr(law.step(t1, msg_to_state(state), ref), n + 1, t1)
        whole.append(time.perf_counter() - start)
        plant_only.append(mid - start)
    return statistics.median(whole), statistics.median(plant_only)


def codec_against_rosbags(repeats=2000):
    """Median us to encode and decode a PlantState with swqa_graph.cdr and with rosbags."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    from swqa_bag.definitions import message_definition
    from swqa_graph.conversions import PLANT_STATE_CODEC
    from swqa_msgs.msg import PlantState
    store = get_typestore(Stores.ROS2_JAZZY)
    store.register(get_types_from_msg(message_definition("swqa_msgs/msg/PlantState"),
                                      "swqa_msgs/msg/PlantState"))
    msg = PlantState(sequence=7, t=0.035, x=1.0, z=-2.0, thrust=16.0)
    msg.header.frame_id = "earth"
    record = PLANT_STATE_CODEC.from_msg(msg)
    data = PLANT_STATE_CODEC.encode(record)
    theirs = store.deserialize_cdr(data, "swqa_msgs/msg/PlantState")
    assert store.serialize_cdr(theirs, "swqa_msgs/msg/PlantState") == data

    def per_call(fn):
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            fn()
            times.append(time.perf_counter() - start)
        return statistics.median(times) * 1e6

    return {"ours_encode": per_call(lambda: PLANT_STATE_CODEC.encode(record)),
            "ours_decode": per_call(lambda: PLANT_STATE_CODEC.decode(data)),
            "rosbags_encode": per_call(lambda: store.serialize_cdr(theirs, "swqa_msgs/msg/PlantState")),
            "rosbags_decode": per_call(lambda: store.deserialize_cdr(data, "swqa_msgs/msg/PlantState"))}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--dds-profile", help="Fast DDS profile file for the graph, or none")
    args = parser.parse_args()
    rt_msg, rt_raw, rt = pingpong(), pingpong("--raw"), pingpong("--attributed")
    print(f"middleware round trip (2 processes): median {rt_msg['median_ms']:.3f} ms with "
          f"rclpy messages, {rt_raw['median_ms']:.3f} ms with bytes, {rt['median_ms']:.3f} ms "
          f"(p99 {rt['p99_ms']:.3f}) with bytes taken as the plant takes them")
    compute, plant_s2 = critical_path_compute("S2")
    _, plant_real = critical_path_compute("S2_real")
    floor = rt["median_ms"] * 1e-3 + compute
    limit = PERIOD / floor
    print(f"critical-path compute of one step (S2): {compute * 1e3:.3f} ms -> with the round "
          f"trip {floor * 1e3:.3f} ms per step: lock-step limit at 200 Hz RTF {limit:.1f}")
    print(f"plant compute per control period (advance + measure): S2 {plant_s2 * 1e6:.1f} us, "
          f"S2_real {plant_real * 1e6:.1f} us ({plant_real / plant_s2:.2f} x)")
    if args.dds_profile:
        print(f"graph Fast DDS profile: {args.dds_profile}")
    for label, sets in (("200 Hz", ()), ("1 kHz", ("simulation.control_rate=1000",))):
        runs = [fly("S2", dds_profile=args.dds_profile, sets=sets) for _ in range(args.repeats)]
        rtf = statistics.median(r["realtime_factor"] for r in runs)
        wall = statistics.median(r["wall_time"] for r in runs)
        steps = runs[0]["periods"]
        print(f"lock-step S2 at {label}, no recorder: {steps} steps, wall {wall:.3f} s, RTF "
              f"{rtf:.2f} (median of {args.repeats}); {wall / steps * 1e3:.3f} ms per step = "
              f"{wall / steps / (rt['median_ms'] * 1e-3):.2f} round trips")
    runs = [swqa_run("S2") for _ in range(args.repeats)]
    rtf = statistics.median(p["realtime_factor"] for _, p in runs)
    overhead = statistics.median(wall - p["wall_time"] for wall, p in runs)
    total = statistics.median(wall for wall, _ in runs)
    print(f"swqa-run S2 (with the recorder): RTF {rtf:.2f} = {rtf / limit:.0%} of the limit "
          f"measured above (target >= 60 %); whole command {total:.2f} s, of which start-up "
          f"and shutdown {overhead:.2f} s (target <= 1.5 s) (medians of {args.repeats})")
    r = fly("S2", "-p", "mode:=realtime", dds_profile=args.dds_profile)
    print(f"real-time S2 at 200 Hz: wall {r['wall_time']:.3f} s, period p50 "
          f"{r['period_p50'] * 1e3:.3f} ms, p99 {r['period_p99'] * 1e3:.3f} ms, max "
          f"{r['period_max'] * 1e3:.3f} ms, late commands {r['late']}")
    c = codec_against_rosbags()
    print(f"PlantState CDR: swqa_graph.cdr encode {c['ours_encode']:.1f} us, decode "
          f"{c['ours_decode']:.1f} us; rosbags serialize {c['rosbags_encode']:.1f} us, "
          f"deserialize {c['rosbags_decode']:.1f} us")


if __name__ == "__main__":
    main()
