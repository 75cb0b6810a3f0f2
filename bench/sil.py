"""SIL speed, all in one run: the middleware's lock-step limit, the graph's lock-step
real-time factor with and without the recorder, swqa-run's RTF and start-up and shutdown
cost with one process per node and composed (side by side, interleaved), the real-time
mode's period, the plant's compute per control period (S2 and S2_real), and the CDR codec
against rosbags' serializer.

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
import threading
import time
from pathlib import Path

from swqa_graph.params_file import ros_params_yaml
from swqa_core.scenario import load_scenario
from swqa_graph.processes import NodeProcess, domain_lease, executable, proc_stat, ros_env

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
        plant.stop()
        return plant.report()


def swqa_run(scenario="S2", composed=None):
    """swqa-run as a user runs it (``composed``: None, "nodes" or "all", its --composed):
    (its wall time [s], the plant's summary, the wall time of each phase of run_scenario
    [s])."""
    with tempfile.TemporaryDirectory() as bags:
        out = Path(bags) / "summary.json"
        env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
        started = time.monotonic()
        extra = ["--composed", composed] if composed else []
        subprocess.run([str(executable("swqa_bringup", "swqa-run")), scenario, "--bag", "b",
                        "--bags-dir", bags, "--json", str(out), *extra], capture_output=True,
                       check=True, env=env, timeout=300)
        wall = time.monotonic() - started
        summary = json.loads(out.read_text())
        return wall, summary["plant"], summary["phases"]


class _SampledNode(NodeProcess):
    """A NodeProcess whose CPU time (user + system, [s]) a thread samples from /proc until
    it exits: ``cpu`` = {"main": its main thread (Python, and the middleware's publish and
    take it calls), "middleware": its other threads (Fast DDS's shared-memory and UDP
    listeners, its event thread)}, as of the last sample (at most one
    sampling interval before the exit)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.cpu = {"main": 0.0, "middleware": 0.0}
        threading.Thread(target=self._sample, daemon=True).start()

    def _sample(self):
        tick = os.sysconf("SC_CLK_TCK")
        tasks = Path(f"/proc/{self.proc.pid}/task")
        while self.proc.returncode is None:
            cpu = {"main": 0.0, "middleware": 0.0}
            try:
                for task in tasks.iterdir():
                    fields = proc_stat(task / "stat")
                    if fields[0] == "Z":    # exited, not yet reaped: the last sample stays
                        return
                    part = "main" if task.name == str(self.proc.pid) else "middleware"
                    cpu[part] += (int(fields[11]) + int(fields[12])) / tick
            except (FileNotFoundError, ProcessLookupError):
                return
            self.cpu = cpu
            time.sleep(0.005)


def cpu_per_tick(scenario="S2", durations=(5.0, 45.0)):
    """Each process's CPU time per lock-step tick [s] in swqa-run's graph (with the
    recorder), split into its main thread and the middleware's threads: the difference of
    two flights of ``durations`` over the difference of their ticks, so that start-up and
    shutdown cancel. Returns ({label: {"main": s, "middleware": s}}, ticks, the longer
    flight's RTF)."""
    from swqa_bringup.runner import run_scenario
    cpu, ticks, rtf = [], [], None
    for duration in durations:
        sc = load_scenario(scenario, sets=(f"simulation.duration={duration}",))
        nodes = []

        def start(*args, **kwargs):
            nodes.append(_SampledNode(*args, **kwargs))
            return nodes[-1]

        with tempfile.TemporaryDirectory() as bags:
            result = run_scenario(sc, Path(bags) / "b", node_process=start, say=lambda _: None)
        if result.failures:
            raise RuntimeError("\n".join(result.failures))
        cpu.append({n.label: n.cpu for n in nodes})
        ticks.append(sc.simulation.control_steps)
        rtf = result.plant["realtime_factor"]
    span = ticks[1] - ticks[0]
    return ({label: {part: (cpu[1][label][part] - cpu[0][label][part]) / span
                     for part in cpu[0][label]} for label in cpu[0]}, span, rtf)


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
          f"(p99 {rt['p99_ms']:.3f}) with bytes taken as the plant takes them; one reliable "
          f"publish call {rt['publish_us']:.0f} us to a reader in another process, "
          f"{rt['publish_unread_us']:.0f} us to none")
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
    modes = {None: "one process per node", "nodes": "--composed (reference, controller, "
             "plant in one process; the recorder apart)", "all": "--composed all (the "
             "recorder in that process too)"}
    by_mode = {}
    for _ in range(args.repeats):           # interleaved: the same load for each mode
        for mode in modes:
            by_mode.setdefault(mode, []).append(swqa_run("S2", mode))
    for mode, label in modes.items():
        these = by_mode[mode]
        rtf = statistics.median(p["realtime_factor"] for _, p, _ in these)
        overhead = statistics.median(wall - p["wall_time"] for wall, p, _ in these)
        total = statistics.median(wall for wall, _, _ in these)
        target = "" if mode is None else (
            f" (targets: >= 60 % {'met' if rtf / limit >= 0.6 else 'NOT met'}, <= 1.0 s "
            f"{'met' if overhead <= 1.0 else 'NOT met'})")
        print(f"swqa-run S2, {label}, with the recorder: RTF {rtf:.2f} = {rtf / limit:.0%} of "
              f"the limit measured above; whole command {total:.2f} s, of which start-up "
              f"and shutdown {overhead:.2f} s (medians of {args.repeats}){target}")
    runs = by_mode[None]
    parts = {"its own start and exit (interpreter, imports, scenario, summary)":
             [wall - sum(ph.values()) for wall, _, ph in runs],
             "the domain lease": [ph["lease"] for _, _, ph in runs],
             "starting the node processes": [ph["launch"] for _, _, ph in runs],
             "the nodes' start-up to the first tick and the plant's summary after the last":
             [ph["flight"] - p["wall_time"] for _, p, ph in runs],
             "stopping the nodes": [ph["stop"] for _, _, ph in runs],
             "reading and judging the bag": [ph["judge"] for _, _, ph in runs]}
    plant = {k: statistics.median(p["start_up"][k] for _, p, _ in runs)
             for k in ("imports", "node", "graph")}
    print("swqa-run's start-up and shutdown, by phase (medians): " + ", ".join(
        f"{name} {statistics.median(values):.2f} s" for name, values in parts.items())
        + f"; of the nodes' start-up, the plant's process spent {plant['imports']:.2f} s "
        f"from its exec to its node (interpreter, imports, rclpy init), {plant['node']:.2f} s "
        f"building its node, {plant['graph']:.2f} s waiting for the other nodes and "
        f"discovery")
    per_tick, span, rtf_long = cpu_per_tick("S2")
    loop = sum(sum(parts.values()) for label, parts in per_tick.items() if label != "reference")
    print(f"CPU per lock-step tick in swqa-run's graph (S2, 45 s minus 5 s of flight, {span} "
          "ticks; main thread + middleware threads): " + ", ".join(
              f"{label} {p['main'] * 1e3:.3f} + {p['middleware'] * 1e3:.3f} ms"
              for label, p in per_tick.items())
          + f" (the reference's is its start-up publishing); recorder, controller and plant "
          f"{loop * 1e3:.3f} ms on {os.cpu_count()} cores: a sustained RTF <= "
          f"{PERIOD * os.cpu_count() / loop:.2f} (the 45 s flight: RTF {rtf_long:.2f})")
    r = fly("S2", "-p", "mode:=realtime", dds_profile=args.dds_profile)
    print(f"real-time S2 at 200 Hz: wall {r['wall_time']:.3f} s, period p50 "
          f"{r['period_p50'] * 1e3:.3f} ms, p99 {r['period_p99'] * 1e3:.3f} ms, max "
          f"{r['period_max'] * 1e3:.3f} ms; each period began after its time by p50 "
          f"{r['schedule_lag_p50'] * 1e3:.3f} ms, max {r['schedule_lag_max'] * 1e3:.3f} ms "
          f"(load average {os.getloadavg()[0]:.2f}); late commands {r['late']}")
    c = codec_against_rosbags()
    print(f"PlantState CDR: swqa_graph.cdr encode {c['ours_encode']:.1f} us, decode "
          f"{c['ours_decode']:.1f} us; rosbags serialize {c['rosbags_encode']:.1f} us, "
          f"deserialize {c['rosbags_decode']:.1f} us")


if __name__ == "__main__":
    main()
