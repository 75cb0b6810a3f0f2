"""swqa-run: fly a scenario through the ROS graph, record it, print the result.

    swqa-run S2 [--bag NAME] [--realtime] [--set section.key=value ...]
                [--controller PACKAGE:EXECUTABLE | --controller PATH]

Starts the recorder, reference, controller and plant as separate processes from their
installed executables (what ``ros2 run`` starts), on a ROS_DOMAIN_ID of this run's own
with loopback-only discovery; shows the sim time flown; stops the nodes with SIGINT at
the end; reads the bag back (mcap, no ROS) and prints the metrics. Exit status: 0 on
success; 1 when a node failed, a message was lost, a topic is missing, or the aircraft
fell; 2 for invalid arguments.

``--controller`` flies another controller in place of swqa_controller/controller_node
(swqa_controller:trim_controller, the open-loop baseline, is the template); it gets the
same parameters, and ControllerStatus, which only our controller publishes, is then not
recorded.
"""

import argparse
import json
import re
import shutil
import sys
import time
from datetime import datetime
from pathlib import Path


from swqa_bag.bag_reader import flight_record, read_bag
from swqa_core.errors import ParameterError
from swqa_core.metrics import flight_metrics
from swqa_core.scenario import load_scenario, parse_overrides
from swqa_core.summary import format_metrics
from swqa_graph import topics
from swqa_graph.processes import (NodeProcess, clean_shared_memory, domain_lease,
                                  executable, resolve_executable, ros_env)

__all__ = ["main", "run_scenario", "parse_overrides", "ros_parameter_args"]


def ros_parameter_args(overrides):
    """``-p section.key:=value`` arguments of a {section: {key: value}} mapping."""
    args = []
    for section, values in overrides.items():
        for key, value in values.items():
            args += ["-p", f"{section}.{key}:={json.dumps(value)}"]
    return args


def _last_line(text, tag):
    for line in reversed(text.splitlines()):
        if line.startswith(tag + " "):
            return json.loads(line[len(tag) + 1:])
    return None


class RunResult:
    def __init__(self):
        self.failures = []
        self.metrics = None
        self.counts = {}
        self.plant = None
        self.recorder = None
        self.bag = None
        self.exit_codes = {}


def run_scenario(scenario_name, bag_dir, overrides=None, realtime=False, timeout=300.0,
                 progress=None, log_dir=None, stop_grace=10.0, controller=None):
    """Fly ``scenario_name`` through the graph into ``bag_dir``; return a RunResult.

    ``controller``: None for swqa_controller/controller_node, else the path of another
    controller executable (see resolve_executable)."""
    overrides = overrides or {}
    scenario = load_scenario(scenario_name, overrides)
    result = RunResult()
    result.bag = Path(bag_dir)
    log_dir = Path(log_dir or result.bag.parent / f".{result.bag.name}_logs")
    if log_dir.exists():
        shutil.rmtree(log_dir)
    common = ["-p", f"scenario:={scenario_name}", *ros_parameter_args(overrides)]
    recorded = [t for t in topics.GRAPH_TOPICS if controller is None or t != topics.STATUS]
    controller = controller or executable("swqa_controller", "controller_node")
    with domain_lease() as domain:
        env = ros_env(domain)
        recorder = NodeProcess("recorder", "swqa_bag", "recorder", [
            "-p", f"bag:={result.bag}", "-p", f"scenario:={scenario_name}",
            "-p", f"topics:={json.dumps(recorded)}",
            "-p", f"scenario_overrides:={json.dumps(json.dumps(overrides))}"], env, log_dir)
        others = [
            NodeProcess("reference", "swqa_reference", "reference_node",
                        common + ["-p", "use_sim_time:=true"], env, log_dir),
            NodeProcess("controller", None, str(controller),
                        common + ["-p", "use_sim_time:=true"], env, log_dir),
        ]
        plant = NodeProcess("plant", "swqa_plant", "plant_node", common + [
            "-p", f"mode:={'realtime' if realtime else 'lock_step'}",
            "-p", "expected_state_subscribers:=2", "-p", "wait_for_recorder:=true"],
            env, log_dir)
        nodes = [recorder, *others, plant]
        started = time.monotonic()
        shown = -1.0
        try:
            while plant.poll() is None:
                if time.monotonic() - started > timeout:
                    result.failures.append(f"timeout: the plant did not finish in {timeout:g} s")
                    break
                for node in nodes[:-1]:
                    if node.poll() is not None and node.label not in result.exit_codes:
                        result.exit_codes[node.label] = node.poll()
                        result.failures.append(f"{node.label} exited early with code "
                                               f"{node.poll()}:\n{node.output()[-2000:]}")
                if result.failures:
                    break
                match = re.findall(r"SWQA_PROGRESS ([0-9.]+) ([0-9.]+)", plant.output()[-400:])
                if match and progress is not None and float(match[-1][0]) != shown:
                    shown = float(match[-1][0])
                    progress(shown, float(match[-1][1]))
                time.sleep(0.1)
        finally:
            killed = False
            for node in [plant, *others, recorder]:
                code = node.stop(stop_grace)
                killed |= code == -9
                result.exit_codes.setdefault(node.label, code)
            if killed:
                clean_shared_memory()
    for node in nodes:
        if result.exit_codes[node.label] not in (0,):
            msg = f"{node.label} exited with code {result.exit_codes[node.label]}"
            if not any(f.startswith(node.label) for f in result.failures):
                result.failures.append(msg + ":\n" + node.output()[-2000:])
    result.plant = _last_line(plant.output(), "SWQA_PLANT_SUMMARY")
    result.recorder = _last_line(recorder.output(), "SWQA_RECORDER_REPORT")
    if result.recorder is None:
        result.failures.append("the recorder gave no report")
        return result
    if result.recorder["lost"]:
        result.failures.append(f"{result.recorder['lost']} plant states lost by the recorder")
    if result.recorder["missing"]:
        result.failures.append(f"topics never seen: {', '.join(result.recorder['missing'])}")
    contents = read_bag(result.bag)
    result.counts = {t: contents.count(t) for t in contents.messages}
    try:
        record = flight_record(contents, scenario.limits)
    except ValueError as exc:
        result.failures.append(str(exc))
        return result
    result.metrics = flight_metrics(record, scenario.model(), scenario.path.t_N,
                                    scenario.no_fall)
    if not result.metrics["no_fall"]:
        result.failures.append("the aircraft fell (no-fall criterion violated)")
    if result.plant and result.plant.get("rejected"):
        result.failures.append(f"the plant rejected {result.plant['rejected']} commands")
    return result


def summary_lines(scenario_name, result):
    lines = [f"== {scenario_name} through the ROS graph: bag {result.bag}"]
    if result.metrics:
        lines += format_metrics(result.metrics, scenario_name)
    if result.plant:
        p = result.plant
        lines.append(f"{'wall time':34s} {p['wall_time']:12.3f} s (sim {p['sim_time']:g} s, "
                     f"real-time factor {p['realtime_factor']:.2f})")
        lines.append(f"{'late / rejected commands':34s} {p['late']:>12d} / {p['rejected']}")
        if "period_p50" in p:
            lines.append(f"{'control period p50 / p99':34s} {p['period_p50'] * 1e3:12.3f} / "
                         f"{p['period_p99'] * 1e3:.3f} ms")
    if result.recorder:
        lines.append("messages per topic (received / written / in bag):")
        for topic, c in result.recorder["topics"].items():
            lines.append(f"  {topic:34s} {c['received']:6d} / {c['written']:6d} / "
                         f"{result.counts.get(topic, 0):6d}")
        lines.append(f"  lost plant states: {result.recorder['lost']}")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-run", description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario", help="scenario name under config/scenarios/ or YAML path")
    parser.add_argument("--bag", help="bag name under --bags-dir (default <scenario>_<time>)")
    parser.add_argument("--bags-dir", default="bags", help="where bags go (default: bags)")
    parser.add_argument("--realtime", action="store_true", help="pace the plant by the wall clock")
    parser.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE",
                        help="override a scenario parameter (repeatable)")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing bag")
    parser.add_argument("--timeout", type=float, default=300.0, help="[s] give up after")
    parser.add_argument("--json", help="also write the summary as JSON to this path")
    parser.add_argument("--controller", metavar="PACKAGE:EXECUTABLE|PATH",
                        help="fly this controller instead of swqa_controller:controller_node")
    args = parser.parse_args(argv)
    try:
        overrides = parse_overrides(args.set)
        load_scenario(args.scenario, overrides)
        controller = resolve_executable(args.controller) if args.controller else None
    except (ParameterError, FileNotFoundError) as exc:
        print(f"swqa-run: {exc}", file=sys.stderr)
        return 2
    name = args.bag or f"{Path(args.scenario).stem}_{datetime.now():%Y%m%d_%H%M%S}"
    bag_dir = Path(args.bags_dir) / name
    if bag_dir.exists():
        if not args.overwrite:
            print(f"swqa-run: {bag_dir} exists (use --overwrite)", file=sys.stderr)
            return 2
        shutil.rmtree(bag_dir)

    tty = sys.stdout.isatty()
    last = {"t": -1.0}

    def progress(t, total):
        if tty:
            print(f"\r  flying {args.scenario}: t = {t:5.2f} / {total:g} s", end="", flush=True)
        elif t - last["t"] >= 1.0 or t >= total:
            last["t"] = t
            print(f"  flying {args.scenario}: t = {t:5.2f} / {total:g} s", flush=True)

    print(f"swqa-run: {args.scenario} in {'real time' if args.realtime else 'lock-step'} "
          f"-> {bag_dir}" + (f", controller {controller}" if controller else ""), flush=True)
    result = run_scenario(args.scenario, bag_dir, overrides, args.realtime, args.timeout,
                          progress, controller=controller)
    if tty:
        print()
    print("\n".join(summary_lines(Path(args.scenario).stem, result)))
    if args.json:
        Path(args.json).write_text(json.dumps({
            "scenario": args.scenario, "bag": str(bag_dir), "metrics": result.metrics,
            "plant": result.plant, "recorder": result.recorder, "counts": result.counts,
            "failures": result.failures}, indent=2))
    if result.failures:
        print("FAILED: " + "\n        ".join(result.failures), file=sys.stderr)
        return 1
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
