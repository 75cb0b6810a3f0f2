"""swqa-run: fly a scenario through the ROS graph, record it, print the result.

    swqa-run S2 [--bag NAME] [--realtime] [--set section.key=value ...] [--domain N]
                [--controller PACKAGE:EXECUTABLE | --controller PATH]
                [--link measured|command:KEY=VALUE,... ...] [--composed [nodes|all]]
    swqa-run --from-campaign DIR --flight K [the same options]

Resolves the scenario once (or takes a campaign flight's resolved scenario: what the
campaign flew offline) and hands every node the same resolved parameters file;
starts the recorder, reference, controller and plant as separate processes from their
installed executables (what ``ros2 run`` starts; ``--composed``: the reference, the
controller and the plant in one process, graph_container), with loopback-only discovery, on a
ROS_DOMAIN_ID of the run's own (``--domain``, or an explicitly set ROS_DOMAIN_ID, is
honoured; otherwise a free one is leased, and printed, so you can watch the run live);
stops the nodes with SIGINT at the end; reads the bag back (mcap, no ROS), checks that
nothing was lost, and prints the outcome and the metrics. Exit status: the flight's
outcome when the run itself was sound (docs/outcomes.md): 0 success, 6 incomplete, 7
lost control (also when the plant's state diverged), 8 fell; 1 when the run failed (a
node failed, a message was lost, a foreign publisher commanded the plant: its numbers
cannot be trusted); 2 for invalid arguments and for a scenario whose design is refused
before flying; 130 (SIGINT, Ctrl-C) or 143 (SIGTERM) when it was interrupted: it then
stops the nodes as at the end of a flight (the bag keeps what was recorded, closed and
indexed), says so in one line, and judges nothing.

``--controller`` flies another controller in place of swqa_controller/controller_node
(swqa_controller:trim_controller, the open-loop baseline, is the template); it gets the
same parameters file, and ControllerStatus, which only our controller publishes, is then
not expected.

``--link`` puts a relay (swqa_link link_relay) with a delay, loss or reordering on the
measured state or the command, and remaps its reader to it; syntax and judging:
swqa_link.links (docs/latency.md).
"""

import argparse
import importlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

from swqa_core import jit
from swqa_core.errors import SwqaError
from swqa_core.scenario import load_scenario, nested, to_yaml
from swqa_bringup.interrupts import Interrupted, raise_on_signals, signal_of, signals_held
from swqa_graph import names
from swqa_graph.domains import DomainBusy, domain_lease
from swqa_graph.exit_codes import ExitCode
from swqa_graph.params_file import ros_params_yaml
from swqa_graph.processes import (NodeProcess, clean_shared_memory, executable,
                                  resolve_executable, ros_env, stop_together)
from swqa_graph.reports import parse_progress, read_report
from swqa_link.links import (explained_rejections, explained_topics, link_failures,
                             link_summary_lines, parse_links)

__all__ = ["main", "run_scenario", "RunResult", "explicit_domain"]

_POLL = 0.02       # [s] how often the runner looks at its nodes


class RunResult:
    def __init__(self, bag):
        self.bag = Path(bag)
        self.failures = []
        self.metrics = None
        self.counts = {}
        self.plant = None
        self.recorder = None
        self.exit_codes = {}
        self.domain = None
        self.links = {}         # link name -> the relay's report
        self.interrupted = None  # the signal that interrupted the run (signal.Signals)
        self.marks = [("start", time.monotonic())]     # (phase ended, monotonic [s])

    def mark(self, phase):
        """Note that ``phase`` ended now."""
        self.marks.append((phase, time.monotonic()))

    def phases(self):
        """Wall time [s] of each phase of run_scenario, in order: {phase: seconds}."""
        return {name: round(t - self.marks[i][1], 4)
                for i, (name, t) in enumerate(self.marks[1:])}


def explicit_domain(value=None):
    """The domain the user chose (``--domain``, else a set ROS_DOMAIN_ID), or None."""
    if value is not None:
        return value
    env = os.environ.get("ROS_DOMAIN_ID", "").strip()
    return int(env) if env else None


@dataclass
class _Node:
    """One node of a run: its label, package and executable (package None: a path), its
    ROS arguments, and where it writes its report (None: it writes none)."""

    label: str
    package: str
    exe: str
    args: list
    report: Path = None


@dataclass
class _Plan:
    """What a run starts: the node specs, which of them go into the composed process,
    and the topics the bag records."""

    nodes: dict
    composed: list
    recorded: list
    links: tuple
    log_dir: Path

    def waves(self, processes):
        """The processes in stop order, along the data's way: a relay delivers what it
        holds before its reader stops; the recorder last, once every writer has flushed
        what it sent."""
        def of(label):
            return processes.get(label)
        to_controller = [f"link_{s.link.name}" for s in self.links if s.link.reader == "controller"]
        to_plant = [f"link_{s.link.name}" for s in self.links if s.link.reader == "plant"]
        first = ["plant", *to_controller]
        second = ["reference", "controller", *to_plant]
        waves = [[of(n) for n in first], [of(n) for n in second], [of("recorder")]]
        unique, seen = [], set()
        for wave in waves:      # a composed process appears once, in its first wave
            kept = [p for p in wave if p is not None and id(p) not in seen]
            seen.update(id(p) for p in kept)
            if kept:
                unique.append(kept)
        return unique


def _plan(scenario, result, log_dir, controller, links, realtime, composed):
    """The run's node specs (phase 1: nothing started yet)."""
    log_dir = Path(log_dir or result.bag.parent / f".{result.bag.name}_logs")
    if log_dir.exists():
        shutil.rmtree(log_dir)
    log_dir.mkdir(parents=True)
    params = log_dir / "scenario_params.yaml"
    params.write_text(ros_params_yaml(scenario))
    common = ["--params-file", str(params)]
    ours = controller is None
    recorded = [t for t in names.GRAPH_TOPICS if ours or t != names.STATUS]
    recorded += [s.link.output for s in links]          # what the remapped readers read
    remaps = {"controller": [], "plant": []}
    for spec in links:
        remaps[spec.link.reader] += spec.remap()

    def report(label):
        return log_dir / f"{label}.report.json"

    nodes = {
        "recorder": _Node("recorder", "swqa_bag", "recorder", [
            "-p", f"bag:={result.bag}", "-p", f"topics:={json.dumps(recorded)}"],
            report("recorder")),
        "reference": _Node("reference", "swqa_reference", "reference_node", common),
        "controller": (_Node("controller", "swqa_controller", "controller_node",
                             common + remaps["controller"]) if ours else
                       _Node("controller", None, str(controller), common + remaps["controller"])),
        # The measured state's readers: the recorder and the controller, or the relay in
        # its place (which subscribes once the controller reads the link's topic).
        "plant": _Node("plant", "swqa_plant", "plant_node", common + remaps["plant"] + [
            "-p", f"mode:={'realtime' if realtime else 'lock_step'}",
            "-p", "expected_state_subscribers:=1", "-p", "expected_measured_subscribers:=2",
            "-p", "wait_for_recorder:=true"], report("plant")),
    }
    for s in links:
        label = f"link_{s.link.name}"
        nodes[label] = _Node(label, "swqa_link", "link_relay", s.relay_args(), report(label))
    for n in nodes.values():        # where each node that reports writes it
        if n.report is not None:
            n.args = n.args + ["-p", f"report:={n.report}"]
    inside = []
    if composed:
        inside = ["reference", "plant"] + (["controller"] if ours else [])
        if composed == "all":
            inside.append("recorder")
    return _Plan(nodes, inside, recorded, tuple(links), log_dir)


def _launch(plan, env, node_process, processes):
    """Start every node (phase 2) into ``processes``, {label: process} (the composed ones
    share one), as each starts: an interrupted launch stops those already started."""
    from swqa_bringup.container import spec_text
    if plan.composed:
        entries = []
        for label in plan.composed:
            n = plan.nodes[label]
            entries.append((f"{n.package}/{n.exe}", n.args))
        spec = plan.log_dir / "composed.json"
        spec.write_text(spec_text(entries))
        with signals_held():        # an interrupt waits until the process is in processes
            container = node_process("composed", None, None, env=env, log_dir=plan.log_dir,
                                     argv=[str(executable("swqa_bringup", "graph_container")),
                                           str(spec)])
            for label in plan.composed:
                processes[label] = container
    order = ["recorder", *(k for k in plan.nodes if k.startswith("link_")), "reference",
             "controller", "plant"]
    for label in order:
        if label in processes:
            continue
        n = plan.nodes[label]
        with signals_held():
            processes[label] = node_process(label, n.package, n.exe, n.args, env, plan.log_dir)


def _reports(plan):
    """{label: the node's report, or None}."""
    return {label: read_report(n.report) for label, n in plan.nodes.items() if n.report}


def run_scenario(scenario, bag_dir, realtime=False, timeout=300.0, progress=None,
                 log_dir=None, stop_grace=10.0, controller=None, domain=None, say=print,
                 links=(), node_process=NodeProcess, composed=None):
    """Fly the resolved ``scenario`` through the graph into ``bag_dir``; a RunResult.

    ``controller``: None for swqa_controller/controller_node, else the path of another
    controller executable (see resolve_executable). ``domain``: a ROS_DOMAIN_ID to use
    (None: lease a free one). ``say``: where the start-up lines go. ``links``: LinkSpecs
    (swqa_link.links.parse_links) of the relays to insert. ``node_process``: the class that
    starts each node (NodeProcess; a test may run them in network namespaces).
    ``composed``: "nodes" runs the reference, our controller and the plant in one process
    (graph_container), "all" the recorder too; None one process per node.

    Phases: plan the nodes, lease a domain, launch, supervise the flight, stop the
    processes in waves, collect their exit codes and reports, judge the bag. A
    KeyboardInterrupt (or ``Interrupted``: swqa-run's SIGINT and SIGTERM) while the nodes
    start or fly stops them in the same waves, then raises ``Interrupted`` with the result.
    """
    result = RunResult(bag_dir)
    plan = _plan(scenario, result, log_dir, controller, links, realtime, composed)
    with domain_lease(domain, report=say) as leased:
        result.domain = leased
        result.mark("lease")
        say(f"swqa-run: ROS_DOMAIN_ID={leased} (watch it live with this ROS_DOMAIN_ID and "
            f"ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST)")
        processes = {}
        try:
            _launch(plan, ros_env(leased), node_process, processes)
            result.mark("launch")
            _preload_judges()           # while the nodes start, not before
            _supervise(result, plan, processes, timeout, progress)
            result.mark("flight")
        except KeyboardInterrupt as exc:
            result.interrupted = signal_of(exc)
            say(f"swqa-run: {result.interrupted.name}: stopping the nodes (the bag keeps "
                f"what was recorded)")
        with signals_held(deliver=result.interrupted is None):
            _stop(result, plan, processes, stop_grace)
        result.mark("stop")
    _collect(result, plan, processes)
    if result.interrupted is not None:
        raise Interrupted(result.interrupted, result)
    if result.recorder is not None:
        _judge(result, plan, scenario)
    result.mark("judge")
    return result


def _stop(result, plan, processes, stop_grace):
    """Stop the processes in waves (phase 5); their exit codes in ``result``."""
    plant = processes.get("plant")
    # The plant ends by itself once it has flown (its report): a plant alone in its
    # process is given the time to flush and exit while the others stop, and signalled
    # only if it hangs.
    if plant is not None and plant is not processes.get("reference") and \
            plant.poll() is None and plan.nodes["plant"].report.exists():
        try:
            plant.proc.wait(stop_grace)
        except subprocess.TimeoutExpired:
            pass
    killed = False
    for wave in plan.waves(processes):
        for process, code in zip(wave, stop_together(wave, stop_grace)):
            killed |= code == -9
            result.exit_codes.setdefault(process.label, code)
    if killed:
        clean_shared_memory()


def _collect(result, plan, processes):
    """Exit codes and reports into ``result`` (phase 6)."""
    for process in {id(p): p for p in processes.values()}.values():
        code = result.exit_codes[process.label]
        if code != ExitCode.OK and not any(f.startswith(process.label) for f in result.failures):
            result.failures.append(f"{process.label} exited with code {code}:\n"
                                   + process.output()[-2000:])
    reports = _reports(plan)
    result.plant = reports["plant"]
    result.recorder = reports["recorder"]
    result.links = {s.link.name: reports[f"link_{s.link.name}"] for s in plan.links}
    if result.recorder is None:
        recorder = processes.get("recorder")      # none: an interrupt came before it started
        log = recorder.log_path if recorder is not None else plan.log_dir
        result.failures.append(f"the recorder gave no report (it did not end cleanly: see "
                               f"{log})")
    elif result.recorder.get("error"):
        result.failures.append(f"the recorder failed: {result.recorder['error']}")


def _judge(result, plan, scenario):
    """Read the bag back and judge it (phase 7): nothing lost, the metrics."""
    from swqa_bag.bag_reader import read_bag
    from swqa_bringup.bag_flight import flight_record, stored_scenario_text
    from swqa_bringup.run_checks import plant_failures, recorder_failures, tick_topic_failures
    from swqa_core.analysis.metrics import scenario_metrics
    links = plan.links
    explained = explained_topics(links)         # gaps a lossy link was asked to make
    plant_summary = result.plant and "periods" in result.plant and dict(
        result.plant, rejected=max(0, result.plant["rejected"]
                                   - explained_rejections(links, result.links)))
    result.failures += plant_failures(plant_summary or None)
    contents = read_bag(result.bag)
    result.counts = {t: contents.count(t) for t in contents.messages}
    recorder_report = dict(result.recorder, lost={
        t: n for t, n in result.recorder.get("lost", {}).items() if t not in explained})
    result.failures += recorder_failures(recorder_report, to_yaml(scenario),
                                         stored_scenario_text(contents))
    for spec in links:
        result.failures += link_failures(spec, result.links[spec.link.name], result.counts)
    sim = scenario.simulation
    ticks = [t for t in (*names.TICK_TOPICS, *(s.link.output for s in links))
             if t in plan.recorded and t not in explained]
    result.failures += tick_topic_failures(contents, ticks, sim.control_steps,
                                           sim.control_rate)
    with jit.interpreted():             # a few kernel calls: not worth numba's start-up
        try:
            record = flight_record(contents, scenario)
        except ValueError as exc:
            result.failures.append(str(exc))
            return
        result.metrics = scenario_metrics(record, scenario)


_JUDGES = ("swqa_bag.bag_reader", "swqa_bringup.bag_flight", "swqa_bringup.run_checks",
           "swqa_core.analysis.metrics", "swqa_core.analysis.summary")


def _preload_judges():
    """Import the modules that read and judge the bag once the nodes are starting: their
    import (mcap, the metrics) then overlaps the nodes' start-up (0.3 s of swqa-run's
    start-up and shutdown here); the functions below import from them as usual."""
    for module in _JUDGES:
        importlib.import_module(module)


def _supervise(result, plan, processes, timeout, progress):
    """Wait for the plant to finish (phase 4: its report, or its process's exit); stop
    early when another process dies or on timeout."""
    plant = processes["plant"]
    report = plan.nodes["plant"].report
    others = [p for p in {id(p): p for p in processes.values()}.values() if p is not plant]
    started = time.monotonic()
    shown = -1.0
    while plant.poll() is None and not report.exists():
        if time.monotonic() - started > timeout:
            result.failures.append(f"timeout: the plant did not finish in {timeout:g} s")
            return
        for process in others:
            if process.poll() is not None and process.label not in result.exit_codes:
                result.exit_codes[process.label] = process.poll()
                result.failures.append(f"{process.label} exited early with code "
                                       f"{process.poll()}:\n{process.output()[-2000:]}")
        if result.failures:
            return
        lines = [parse_progress(line) for line in plant.tail(400).splitlines()]
        lines = [p for p in lines if p is not None]
        if lines and progress is not None and lines[-1][0] != shown:
            shown = lines[-1][0]
            progress(*lines[-1])
        time.sleep(_POLL)


def summary_lines(scenario, result, links=()):
    from swqa_core.analysis.summary import format_metrics
    lines = [f"== {scenario.name} through the ROS graph (ROS_DOMAIN_ID {result.domain}): "
             f"bag {result.bag}"]
    if result.metrics:
        lines += format_metrics(result.metrics, scenario)
    if result.plant:
        p = result.plant
        lines.append(f"{'wall time':34s} {p['wall_time']:12.3f} s (sim {p['sim_time']:g} s, "
                     f"real-time factor {p['realtime_factor']:.2f})")
        lines.append(f"{'late / rejected / foreign commands':34s} {p['late']:>12d} / "
                     f"{p['rejected']} / {p['foreign']}")
        if "period_p50" in p:
            lines.append(f"{'control period p50 / p99':34s} {p['period_p50'] * 1e3:12.3f} / "
                         f"{p['period_p99'] * 1e3:.3f} ms")
    if result.recorder:
        lines.append("messages per topic (received / written / in bag):")
        for topic, c in result.recorder["topics"].items():
            lines.append(f"  {topic:34s} {c['received']:6d} / {c['written']:6d} / "
                         f"{result.counts.get(topic, 0):6d}")
    for spec in links:
        lines += link_summary_lines(spec, result.links.get(spec.link.name))
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-run", description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario", nargs="?",
                        help="scenario name under config/scenarios/ or YAML path")
    parser.add_argument("--from-campaign", metavar="DIR",
                        help="fly a flight of this campaign's results instead (with --flight)")
    parser.add_argument("--flight", type=int, metavar="K", help="the campaign's flight K")
    parser.add_argument("--bag", help="bag name under --bags-dir (default <scenario>_<time>)")
    parser.add_argument("--bags-dir", default="bags", help="where bags go (default: bags)")
    parser.add_argument("--realtime", action="store_true", help="pace the plant by the wall clock")
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a scenario key (repeatable; swqa-scenario keys)")
    parser.add_argument("--domain", type=int, help="ROS_DOMAIN_ID to fly on (default: a "
                        "free one, or ROS_DOMAIN_ID when set)")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing bag")
    parser.add_argument("--timeout", type=float, default=300.0, help="[s] give up after")
    parser.add_argument("--json", help="also write the summary as JSON to this path")
    parser.add_argument("--controller", metavar="PACKAGE:EXECUTABLE|PATH",
                        help="fly this controller instead of swqa_controller:controller_node")
    parser.add_argument("--composed", nargs="?", const="nodes", default=None,
                        choices=("nodes", "all"),
                        help="run the reference, the controller and the plant in one process "
                        "(graph_container); 'all': the recorder too")
    parser.add_argument("--link", action="append", default=[], metavar="NAME:KEY=VALUE,...",
                        help="relay the measured state or the command through a link "
                        "(repeatable): measured:delay_ticks=2 in lock-step, "
                        "measured:delay=0.01,jitter=0.002,loss=0.05 in real time [s]")
    args = parser.parse_args(argv)
    if (args.scenario is None) == (args.from_campaign is None) or \
            (args.from_campaign is not None) != (args.flight is not None):
        parser.error("give a scenario, or --from-campaign DIR --flight K")
    try:
        if args.from_campaign is not None:
            from swqa_core.campaign.results import campaign_flight_scenario
            scenario = campaign_flight_scenario(args.from_campaign, args.flight)
            if args.set:
                scenario = load_scenario(nested(scenario.flat()), sets=args.set)
        else:
            scenario = load_scenario(args.scenario, sets=args.set)
        controller = resolve_executable(args.controller) if args.controller else None
        domain = explicit_domain(args.domain)
        links = parse_links(args.link, args.realtime)
    except (SwqaError, FileNotFoundError, ValueError) as exc:
        print(f"swqa-run: {exc}", file=sys.stderr)
        return ExitCode.BAD_INPUT
    refusal = _design_refusal(scenario, controller)
    if refusal is not None:
        print(f"swqa-run: refused before flying: {refusal}", file=sys.stderr)
        return ExitCode.BAD_INPUT
    stem = Path(args.scenario).stem if args.scenario else scenario.name
    name = args.bag or f"{stem}_{datetime.now():%Y%m%d_%H%M%S}"
    bag_dir = Path(args.bags_dir) / name
    if bag_dir.exists():
        if not args.overwrite:
            print(f"swqa-run: {bag_dir} exists (use --overwrite)", file=sys.stderr)
            return ExitCode.BAD_INPUT
        shutil.rmtree(bag_dir)

    tty = sys.stdout.isatty()
    last = {"t": -1.0}

    def progress(t, total):
        if tty:
            print(f"\r  flying {scenario.name}: t = {t:5.2f} / {total:g} s", end="", flush=True)
        elif t - last["t"] >= 1.0 or t >= total:
            last["t"] = t
            print(f"  flying {scenario.name}: t = {t:5.2f} / {total:g} s", flush=True)

    print(f"swqa-run: {scenario.name} in {'real time' if args.realtime else 'lock-step'} "
          f"-> {bag_dir}" + (f", controller {controller}" if controller else ""), flush=True)
    raise_on_signals()          # SIGINT and SIGTERM: the nodes are stopped first
    try:
        result = run_scenario(scenario, bag_dir, args.realtime, args.timeout, progress,
                              controller=controller, domain=domain,
                              say=lambda text: print(("\n" if tty else "") + text,
                                                     flush=True),
                              links=links, composed=args.composed)
    except DomainBusy as exc:
        print(f"swqa-run: {exc}", file=sys.stderr)
        return ExitCode.BAD_INPUT
    except KeyboardInterrupt as exc:
        signum = signal_of(exc)
        if getattr(exc, "result", None) is None:
            print(f"swqa-run: {signum.name}: stopped, with no node running (before the "
                  f"flight or after its nodes had stopped)", file=sys.stderr)
            return 128 + signum
        return _interrupted_status(exc.result, args.json, scenario, bag_dir)
    if tty:
        print()
    print("\n".join(summary_lines(scenario, result, links)))
    if args.json:
        _write_summary(args.json, scenario, bag_dir, result, metrics=result.metrics,
                       counts=result.counts, links=result.links)
    return _exit_status(result)


def _write_summary(path, scenario, bag_dir, result, **fields):
    """--json: the run's summary, with ``fields`` (metrics and counts of a judged run, the
    signal of an interrupted one)."""
    Path(path).write_text(json.dumps({
        "scenario": scenario.name, "bag": str(bag_dir), "domain": result.domain, **fields,
        "plant": result.plant, "recorder": result.recorder, "phases": result.phases(),
        "failures": result.failures}, indent=2))


def _interrupted_status(result, json_path, scenario, bag_dir):
    """What an interrupted run prints and writes (one line: where it stopped, what the bag
    kept); its exit status, 128 + the signal."""
    recorder = result.recorder or {}
    kept = sum(c.get("written", 0) for c in recorder.get("topics", {}).values())
    states = recorder.get("topics", {}).get(names.PLANT_STATE, {}).get("written", 0)
    where = f" after {states} plant states" if states else ""
    print(f"swqa-run: interrupted ({result.interrupted.name}){where}; the nodes stopped; "
          f"the bag {bag_dir} keeps the {kept} messages recorded"
          + ("" if result.recorder else " (the recorder gave no report)"), file=sys.stderr)
    if json_path:
        _write_summary(json_path, scenario, bag_dir, result,
                       interrupted=result.interrupted.name)
    return 128 + result.interrupted


def _exit_status(result):
    """The run's exit status (module docstring), with its last line."""
    from swqa_core.analysis.outcome import OUTCOME_EXIT_CODES
    if result.plant and "diverged_at" in result.plant:
        print("outcome: lost_control (diverged: the plant's state became non-finite)")
        return OUTCOME_EXIT_CODES["lost_control"]
    if result.failures:
        print("FAILED: " + "\n        ".join(result.failures), file=sys.stderr)
        return ExitCode.FAILED
    outcome = result.metrics["outcome"]
    print("OK" if outcome == "success" else f"run OK; the flight's outcome: {outcome}")
    return OUTCOME_EXIT_CODES[outcome]


def _design_refusal(scenario, controller):
    """Why the scenario's lq design is refused before flying (the DesignError's text),
    or None; only for our controller node, which would refuse it at start-up. The
    kernels of the design (the trim's forces) run interpreted (jit.interpreted): this
    process never loads numba."""
    if controller is not None or scenario.controller.law != "lq":
        return None
    try:
        with jit.interpreted():
            scenario.controller_design()
    except SwqaError as exc:
        return str(exc)
    return None


if __name__ == "__main__":
    sys.exit(main())
