"""swqa-replay-check: replay a bag's references and measured states into a fresh
controller and compare its commands with the recorded ones.

    swqa-replay-check bags/<name> [--set section.key=value ...] [--tolerance 1e-9]
                      [--scenario NAME|PATH]

The controller is configured from the resolved scenario stored in the bag (plus
``--set``; never today's config/), the bag player feeds it /swqa/reference and
/swqa/plant/measured_state in lock-step, and every command it answers is compared field
by field with the command recorded for the same sequence number. Identical for an
unchanged controller: exit 0. Otherwise a report of the largest difference per field and
the first time it exceeds the tolerance, exit 1. A bad bag, or one of the old layout
without ``--scenario``: exit 2 with one line naming it.
"""

import argparse
import json
import os
import sys
import tempfile
import time

from pathlib import Path

from swqa_bag.bag_reader import read_bag
from swqa_bringup.bag_flight import bag_scenario
from swqa_bringup.interrupts import raise_on_signals, signal_of, signals_held
from swqa_graph.params_file import ros_params_yaml
from swqa_core.errors import SwqaError
from swqa_graph import topics
from swqa_graph.exit_codes import ExitCode
from swqa_graph.processes import NodeProcess, domain_lease, ros_env

__all__ = ["main", "compare_commands", "command_values", "COMMAND_FIELDS"]

COMMAND_FIELDS = ("thrust", "pitch_moment")


def command_values(cmd):
    """{field: value} of a ControlCommand: the totals, and each named part's thrust and
    pitch moment (``trim_thrust``, ``feedback_pitch_moment``, ...)."""
    values = {name: getattr(cmd, name) for name in COMMAND_FIELDS}
    for i, part in enumerate(p for p in cmd.part_names.split(",") if p):
        values[f"{part}_thrust"] = cmd.part_thrust[i]
        values[f"{part}_pitch_moment"] = cmd.part_pitch_moment[i]
    return values


def compare_commands(recorded, replayed, times, tolerance):
    """Per field (command_values): largest |difference| and the first time [s] it exceeds
    ``tolerance``; a field that only one side has counts as an infinite difference.

    ``recorded``/``replayed`` map sequence -> command; ``times`` sequence -> t [s].
    """
    report = {"missing": sorted(set(recorded) - set(replayed)),
              "extra": sorted(set(replayed) - set(recorded)), "fields": {}}
    for seq in sorted(set(recorded) & set(replayed)):
        ours, theirs = command_values(replayed[seq]), command_values(recorded[seq])
        for name in list(theirs) + [n for n in ours if n not in theirs]:
            diff = (abs(ours[name] - theirs[name]) if name in ours and name in theirs
                    else float("inf"))
            field = report["fields"].setdefault(name, {"max_abs_diff": 0.0,
                                                       "first_exceeds_at": None})
            field["max_abs_diff"] = max(field["max_abs_diff"], diff)
            if diff > tolerance and field["first_exceeds_at"] is None:
                field["first_exceeds_at"] = times.get(seq)
    report["ok"] = (not report["missing"] and not report["extra"]
                    and all(f["first_exceeds_at"] is None for f in report["fields"].values()))
    return report


def replay(bag, sets=(), scenario=None, timeout=120.0):
    """Run the controller against the bag; return (recorded, replayed, times)."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from swqa_msgs.msg import ControlCommand

    contents = read_bag(bag, topics=[topics.COMMAND, topics.MEASURED_STATE])
    resolved = bag_scenario(contents, sets, scenario)
    recorded = {m.sequence: m for m in contents.messages.get(topics.COMMAND, [])}
    times = {m.sequence: m.t for m in contents.messages.get(topics.MEASURED_STATE, [])}
    if not times:
        raise ValueError(f"bag {bag} has no {topics.MEASURED_STATE} to replay")
    replayed = {}
    with domain_lease() as domain, tempfile.TemporaryDirectory() as logs:
        params = Path(logs) / "scenario_params.yaml"
        params.write_text(ros_params_yaml(resolved))
        env = ros_env(domain)
        os.environ.update({k: env[k] for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE",
                                                 "FASTRTPS_DEFAULT_PROFILES_FILE") if k in env})
        rclpy.init()
        node = Node("swqa_replay_check")
        node.create_subscription(ControlCommand, topics.COMMAND,
                                 lambda m: replayed.setdefault(m.sequence, m), topics.DATA_QOS)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        controller = player = None
        try:
            with signals_held():        # an interrupt waits until the process is ours to stop
                controller = NodeProcess("controller", "swqa_controller", "controller_node",
                                         ["--params-file", str(params)], env, logs)
            end = time.monotonic() + timeout
            while node.count_publishers(topics.COMMAND) < 1 and time.monotonic() < end:
                if controller.poll() is not None:
                    raise RuntimeError("controller failed:\n" + controller.output()[-2000:])
                executor.spin_once(timeout_sec=0.05)
            with signals_held():
                player = NodeProcess("player", "swqa_bag", "player", [
                    "-p", f"bag:={bag}", "-p", "mode:=lock_step",
                    "-p", f"topics:=['{topics.REFERENCE}', '{topics.MEASURED_STATE}']"],
                    env, logs)
            while time.monotonic() < end and len(replayed) < len(recorded):
                executor.spin_once(timeout_sec=0.05)
                if player.poll() not in (None, 0):
                    raise RuntimeError("player failed:\n" + player.output()[-2000:])
                if player.poll() == 0 and controller.poll() is not None:
                    break
            settle = time.monotonic() + 0.5
            while time.monotonic() < settle:
                executor.spin_once(timeout_sec=0.05)
        finally:
            with signals_held():
                for proc in (player, controller):
                    if proc is not None:
                        proc.stop()
                node.destroy_node()
                rclpy.try_shutdown()
    return recorded, replayed, times


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-replay-check", description=__doc__.split("\n\n")[0])
    parser.add_argument("bag")
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="change the replayed controller (repeatable)")
    parser.add_argument("--scenario", help="read the bag against this scenario instead of the "
                        "one it stores (bags of the old layout)")
    parser.add_argument("--tolerance", type=float, default=1e-9)
    parser.add_argument("--json", help="also write the report to this file")
    args = parser.parse_args(argv)
    raise_on_signals()          # SIGINT and SIGTERM: replay's finally stops its nodes first
    try:
        recorded, replayed, times = replay(args.bag, args.set, args.scenario)
    except (SwqaError, ValueError, OSError, RuntimeError) as exc:
        print(f"swqa-replay-check: {exc}", file=sys.stderr)
        return ExitCode.BAD_INPUT
    except KeyboardInterrupt as exc:
        signum = signal_of(exc)
        print(f"swqa-replay-check: interrupted ({signum.name}); its nodes stopped",
              file=sys.stderr)
        return 128 + signum
    report = compare_commands(recorded, replayed, times, args.tolerance)
    print(f"replayed {len(replayed)} of {len(recorded)} recorded commands of {args.bag}"
          f" (tolerance {args.tolerance:g})")
    print(f"{'field':24s} {'max |diff|':>12s}  first above tolerance")
    for name, f in report["fields"].items():
        at = "-" if f["first_exceeds_at"] is None else f"t = {f['first_exceeds_at']:.3f} s"
        print(f"{name:24s} {f['max_abs_diff']:12.3e}  {at}")
    if report["missing"]:
        print(f"not answered: {len(report['missing'])} (first {report['missing'][:5]})")
    if args.json:
        with open(args.json, "w") as out:
            json.dump(report, out, indent=2)
    print("IDENTICAL" if report["ok"] else "DIFFERENT")
    return 0 if report["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
