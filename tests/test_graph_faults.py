"""Bad parameters stop a node at start; bad commands are rejected, counted, never applied;
only the one controller matched at the start commands the plant."""

import math
import sys
from pathlib import Path

import pytest
from swqa_msgs.msg import ControlCommand, MeasuredState, PlantState, ReferenceState

from graph_helpers import params_file, start_graph, subscribe, summary, wait_for_output
from swqa_core.scenario import load_scenario
from swqa_graph import topics
from swqa_graph.conversions import measured_state_to_msg, reference_to_msg
from swqa_graph.exit_codes import ExitCode

HERE = Path(__file__).resolve().parent
SENTINEL = 123.456   # the foreign controller's thrust (tests/foreign_controller.py)


ORIGIN = "(ROS parameter of {})"


@pytest.mark.parametrize("package,exe,node,args,message", [
    ("swqa_plant", "plant_node", "swqa_plant", ["-p", "aircraft.mass:=-1.0"],
     "aircraft.mass = -1.0 {origin}: must be > 0"),
    ("swqa_plant", "plant_node", "swqa_plant", ["-p", "mode:=fast"],
     "mode = 'fast' {origin}: unknown; valid: lock_step, realtime"),
    ("swqa_plant", "plant_node", "swqa_plant", ["-p", "command_timeout:=0.0"],
     "command_timeout = 0.0 {origin}: must be > 0"),
    ("swqa_plant", "plant_node", "swqa_plant", ["-p", "simulation.control_rate:=300.0"],
     "simulation.plant_rate (1000) must be a whole multiple of simulation.control_rate (300)"),
    ("swqa_plant", "plant_node", "swqa_plant", ["-p", "path.t_N:=five"],
     "path.t_N = 'five' {origin}: must be a number"),
    ("swqa_plant", "plant_node", "swqa_plant", ["-p", "path.tN:=5.0"],
     "unknown parameter path.tN (did you mean path.t_N,"),
    ("swqa_reference", "reference_node", "swqa_reference", ["-p", "path.t_N:=0.0"],
     "path.t_N = 0.0 {origin}: must be > 0"),
    ("swqa_reference", "reference_node", "swqa_reference", ["-p", "mode:=lock_step"],
     "unknown parameter mode"),
    ("swqa_controller", "controller_node", "swqa_controller", ["-p", "filter.rho_x:=-4.25"],
     "filter.rho_x = -4.25 {origin}: must be > 0"),
    ("swqa_controller", "controller_node", "swqa_controller", ["-p", "design.Q0:=[1.0, 1.0]"],
     "design.Q0 = [1.0, 1.0] {origin}: must have 6 values"),
    ("swqa_controller", "controller_node", "swqa_controller",
     ["-p", "scenario:=no_such_scenario"], "scenario = 'no_such_scenario' {origin}"),
    ("swqa_controller", "controller_node", "swqa_controller",
     ["-p", "enforce_stability:=maybe"],
     "enforce_stability = 'maybe' {origin}: must be true or false"),
    ("swqa_bag", "recorder", "swqa_recorder", ["-p", "compression:=rar", "-p", "bag:=/tmp/x"],
     "compression = 'rar' {origin}: unknown; valid: none, lz4, zstd"),
    ("swqa_bag", "recorder", "swqa_recorder", ["-p", "batch_period:=2.0", "-p", "bag:=/tmp/x"],
     "batch_period = 2.0 {origin}: must be <= 1"),
    ("swqa_bag", "recorder", "swqa_recorder", ["-p", "chunk_size:=10"],
     "chunk_size = 10 {origin}: must be >= 1024"),
    ("swqa_bag", "recorder", "swqa_recorder", ["-p", "flush_period:=1.0"],
     "bag is required"),
    ("swqa_bag", "recorder", "swqa_recorder", ["-p", "bag:=/tmp/x", "-p", "path.t_N:=5.0"],
     "unknown parameter path.t_N"),
    ("swqa_bag", "player", "swqa_player", ["-p", "bag:=/tmp/x", "-p", "mode:=fast"],
     "mode = 'fast' {origin}: unknown; valid: timed, lock_step"),
    ("swqa_bag", "player", "swqa_player", ["-p", "bag:=/tmp/x", "-p", "rate:=0.0"],
     "rate = 0.0 {origin}: must be > 0"),
    ("swqa_bag", "player", "swqa_player", ["-p", "bag:=/tmp/x", "-p", "remap:=['/a']"],
     "remap: '/a' is not '/from:=/to' (remap from ROS parameter of swqa_player)"),
    ("swqa_link", "link_relay", "swqa_link", ["-p", "input:=/a", "-p", "output:=/b",
                                              "-p", "loss:=1.5"],
     "loss = 1.5 {origin}: must be <= 1"),
    ("swqa_link", "link_relay", "swqa_link", ["-p", "input:=/a", "-p", "output:=/b",
                                              "-p", "delay:=0.01"],
     "delay is a realtime parameter [s]; in lock_step the delay is delay_ticks (delay from "
     "ROS parameter of swqa_link"),
    ("swqa_link", "link_relay", "swqa_link", ["-p", "input:=/a", "-p", "output:=/b",
                                              "-p", "mode:=rt"],
     "mode = 'rt' {origin}: unknown; valid: lock_step, realtime"),
])
def test_invalid_parameter_stops_the_node(graph, package, exe, node, args, message):
    """Every node: exit 2 and one line naming the parameter, its value and its origin."""
    process = graph.start("node", package, exe, *args)
    assert process.wait(30) == ExitCode.BAD_INPUT
    out = process.output()
    lines = [line for line in out.splitlines() if "error" in line]
    assert len(lines) == 1 and "Traceback" not in out, out[-1500:]
    assert message.format(origin=ORIGIN.format(node)) in lines[0], lines[0]


def test_controller_refuses_a_design_that_violates_iv4(graph):
    node = graph.start("controller", "swqa_controller", "controller_node",
                       "-p", "scenario:=S1", "-p", "design.abar:=paper")
    assert node.wait(30) == ExitCode.BAD_INPUT
    assert "stability condition (IV.4) fails for k=1" in node.output()


def _plant_with_probe_controller(graph, probe, *args):
    """A plant of S1 whose only command publisher is the probe."""
    states = subscribe(probe, PlantState, topics.PLANT_STATE)
    pub = probe.create_publisher(ControlCommand, topics.COMMAND, topics.DATA_QOS)
    measured = subscribe(probe, MeasuredState, topics.MEASURED_STATE)
    plant = graph.start("plant", "swqa_plant", "plant_node", "--params-file",
                        params_file(graph, "S1"), "-p", "expected_state_subscribers:=1", *args)
    assert probe.spin_until(lambda: len(states) == 1 and len(measured) == 1, 30), \
        plant.output()[-1500:]
    return plant, states, pub


def test_plant_rejects_bad_commands(graph, probe):
    plant, states, pub = _plant_with_probe_controller(graph, probe, "-p", "command_timeout:=60.0")
    bad = [ControlCommand(sequence=0, thrust=math.nan),
           ControlCommand(sequence=0, thrust=15.7, pitch_moment=math.inf),
           ControlCommand(sequence=0, thrust=-math.inf),
           ControlCommand(sequence=7, thrust=15.7)]          # answers no current state
    for cmd in bad:
        pub.publish(cmd)
    pub.publish(b"\x00\x01\x00\x00\x05")                      # too short to be a command
    assert wait_for_output(plant, "refused:", 10, count=5), plant.output()[-2000:]
    probe.spin_until(lambda: len(states) > 1, 0.2)
    assert len(states) == 1                                   # nothing applied
    out = plant.output()
    for reason in ("command 0 is not finite (thrust=nan", "pitch_moment=inf",
                   "thrust=-inf", "command 7 answers no current state (expected 0)",
                   "malformed command"):
        assert reason in out, reason
    pub.publish(ControlCommand(sequence=0, thrust=15.7))      # valid: the plant advances
    assert probe.spin_until(lambda: len(states) == 2, 10)
    assert states[1].thrust == 15.7 and states[1].commands_rejected == 5
    assert not states[1].command_stale
    pub.publish(ControlCommand(sequence=0, thrust=15.7))      # already answered
    assert wait_for_output(plant, "refused:", 10, count=6)
    assert "6 rejected, 0 foreign so far" in plant.output()


def test_plant_fails_safe_when_the_controller_is_silent(graph, probe):
    plant, states, pub = _plant_with_probe_controller(graph, probe, "-p", "command_timeout:=0.3",
                                                      "-p", "failsafe:=hover")
    pub.publish(ControlCommand(sequence=0, thrust=15.7))
    assert probe.spin_until(lambda: len(states) >= 4, 10)     # 1 valid, then the watchdog
    assert states[1].thrust == 15.7 and not states[1].command_stale
    for m in states[2:4]:
        assert m.command_stale and m.thrust == pytest.approx(1.6 * 9.81)   # hover
    assert states[3].commands_late == 2
    assert all(math.isfinite(v) for m in states for v in (m.x, m.z, m.pitch, m.airspeed))


def test_params_file_configures_a_node(graph):
    root = Path(__file__).resolve().parents[1]
    node = graph.start("controller", "swqa_controller", "controller_node",
                       "--params-file", str(root / "config" / "ros_params.yaml"))
    assert wait_for_output(node, "Beard-Jones", 30), node.output()[-1500:]
    assert "scenario S2: lq: A-bar printed" in node.output() and "Beard-Jones on" in node.output()


def test_controller_rejects_bad_measured_states(graph, probe):
    commands = subscribe(probe, ControlCommand, topics.COMMAND)
    state_pub = probe.create_publisher(MeasuredState, topics.MEASURED_STATE, topics.DATA_QOS)
    ref_pub = probe.create_publisher(ReferenceState, topics.REFERENCE, topics.DATA_QOS)
    node = graph.start("controller", "swqa_controller", "controller_node", "-p", "scenario:=S1")
    assert probe.spin_until(lambda: state_pub.get_subscription_count() > 0
                            and ref_pub.get_subscription_count() > 0, 30)
    ref0 = load_scenario("S1").reference_path().sample(0.0)
    good = (ref0.X, ref0.Z, ref0.X_dot, ref0.Z_dot, ref0.theta, ref0.theta_rate)
    ref_pub.publish(reference_to_msg(ref0, 0))
    state_pub.publish(measured_state_to_msg(0, 0.0, (math.nan,) + good[1:], 0))
    state_pub.publish(measured_state_to_msg(0, 0.0123, good, 0))
    state_pub.publish(b"\x00\x01\x00\x00" + bytes(11))       # too short for a MeasuredState
    assert wait_for_output(node, "rejected:", 10, count=3), node.output()[-1500:]
    probe.spin_until(lambda: commands, 0.2)
    assert commands == []                                     # none was answered
    state_pub.publish(measured_state_to_msg(0, 0.0, good, 0))
    assert probe.spin_until(lambda: len(commands) == 1, 10)
    assert math.isfinite(commands[0].thrust)
    out = node.output()
    assert "measured state 0 is not finite" in out and "off the 200 Hz grid" in out
    assert "malformed measured state" in out and "3 so far" in out


def _foreign(graph):
    proc = graph.run("foreign", sys.executable, str(HERE / "foreign_controller.py"),
                     str(graph.domain))
    assert wait_for_output(proc, "foreign controller up", 30), proc.output()
    return proc


def test_plant_refuses_to_start_with_two_controllers(graph):
    """Two publishers of the command topic before the start: the plant refuses to start,
    naming both. (It waits for a recorder that never comes, so the refusal does not
    depend on how fast discovery shows it the second publisher.)"""
    _foreign(graph)
    plant = start_graph(graph, load_scenario("S1"), "-p", "wait_for_recorder:=true",
                        state_subscribers=0)
    assert plant.wait(60) == ExitCode.GRAPH_INCOMPLETE, plant.output()[-2000:]
    out = plant.output()
    assert "2 publishers of the command topic" in out
    assert "/foreign_controller" in out and "/swqa_controller" in out


def test_a_foreign_controller_is_ignored_and_fails_the_run(graph, probe):
    """A process that joins during the run and answers every state first, with the right
    sequence number: none of its commands is applied, each is counted, the run fails."""
    states = subscribe(probe, PlantState, topics.PLANT_STATE)
    commands = subscribe(probe, ControlCommand, topics.COMMAND)
    # Half speed: 10 s of wall time for the foreign process to discover the graph.
    plant = start_graph(graph, load_scenario("S1"), "-p", "mode:=realtime",
                        "-p", "realtime_factor:=0.5", probe=probe)
    assert wait_for_output(plant, "graph complete: starting", 30), plant.output()[-1500:]
    _foreign(graph)
    assert wait_for_output(plant, "a second publisher of", 10), plant.output()[-1500:]
    assert plant.wait(60) == ExitCode.FOREIGN_COMMANDS, plant.output()[-2000:]
    info = summary(plant)
    assert info["foreign"] > 0 and "/foreign_controller" in info["foreign_publishers"]
    probe.spin_until(lambda: len(states) >= 1001, 10)
    assert len(states) == 1001
    assert all(m.thrust != SENTINEL for m in states)          # none of its commands applied
    assert any(m.thrust == SENTINEL for m in commands)        # though it did answer
    assert 0 < states[-1].commands_foreign <= info["foreign"]   # counted as they came
