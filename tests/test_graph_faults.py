"""Bad parameters stop a node at start; bad commands are rejected, counted, never applied."""

import math
import time
from pathlib import Path

import pytest
from swqa_msgs.msg import ControlCommand, PlantState

from graph_helpers import subscribe
from swqa_graph import topics


@pytest.mark.parametrize("package,exe,args,name", [
    ("swqa_plant", "plant_node", ["-p", "aircraft.mass:=-1.0"], "mass"),
    ("swqa_plant", "plant_node", ["-p", "mode:=fast"], "mode"),
    ("swqa_plant", "plant_node", ["-p", "simulation.control_rate:=300.0"], "control_rate"),
    ("swqa_reference", "reference_node", ["-p", "path.t_N:=0.0"], "path.t_N"),
    ("swqa_controller", "controller_node", ["-p", "filter.rho_x:=-4.25"], "filter.rho_x"),
    ("swqa_controller", "controller_node", ["-p", "design.Q0:=[1.0, 1.0]"], "design.Q0"),
    ("swqa_controller", "controller_node", ["-p", "scenario:=no_such_scenario"], "scenario"),
    ("swqa_bag", "recorder", ["-p", "compression:=rar", "-p", "bag:=/tmp/x"], "compression"),
])
def test_invalid_parameter_stops_the_node(graph, package, exe, args, name):
    node = graph.start("node", package, exe, *args)
    assert node.wait(30) != 0
    out = node.output()
    assert "error" in out and name in out, out[-1500:]


def test_controller_refuses_a_design_that_violates_iv4(graph):
    node = graph.start("controller", "swqa_controller", "controller_node",
                       "-p", "scenario:=S1", "-p", "design.abar:=paper",
                       "-p", "design.check_model:=paper")
    assert node.wait(30) == 2
    assert "stability condition (IV.4) fails for k=1" in node.output()


def test_plant_rejects_bad_commands_and_fails_safe(graph, probe):
    states = subscribe(probe, PlantState, topics.PLANT_STATE)
    pub = probe.create_publisher(ControlCommand, topics.COMMAND, topics.DATA_QOS)
    graph.start("plant", "swqa_plant", "plant_node", "-p", "scenario:=S1",
                "-p", "command_timeout:=0.5", "-p", "failsafe:=hover")
    assert probe.spin_until(lambda: len(states) == 1, 30)

    def send(seq, thrust, moment=0.0):
        pub.publish(ControlCommand(sequence=seq, thrust=thrust, pitch_moment=moment))
        probe.spin_until(lambda: False, 0.1)

    send(0, math.nan)
    send(0, 15.7, math.inf)
    send(0, -math.inf)
    send(7, 15.7)                      # answers no current state
    pub.publish(b"\x00\x01\x00\x00\x05")  # serialized bytes too short to be a command
    probe.spin_until(lambda: False, 0.1)
    assert len(states) == 1            # nothing applied
    send(0, 15.7)                      # valid: the plant advances
    assert probe.spin_until(lambda: len(states) == 2, 5)
    send(0, 15.7)                      # already answered
    assert probe.spin_until(lambda: len(states) >= 3, 5)   # then the timeout (0.5 s)
    first_stale = next(m for m in states if m.command_stale)
    assert first_stale.commands_rejected == 6
    assert first_stale.commands_late >= 1
    assert first_stale.thrust == pytest.approx(1.6 * 9.81)    # hover failsafe
    assert all(math.isfinite(v) for m in states for v in (m.x, m.z, m.pitch, m.airspeed))
    assert states[1].thrust == 15.7 and not states[1].command_stale


def test_params_file_configures_a_node(graph):
    root = Path(__file__).resolve().parents[1]
    node = graph.start("controller", "swqa_controller", "controller_node",
                       "--params-file", str(root / "config" / "ros_params.yaml"))
    end = time.monotonic() + 30
    while "Beard-Jones" not in node.output() and time.monotonic() < end:
        time.sleep(0.1)
    assert "scenario S2: A-bar printed" in node.output() and "Beard-Jones on" in node.output()


def test_controller_rejects_bad_plant_states(graph, probe):
    from swqa_msgs.msg import ReferenceState
    from swqa_core.scenario import load_scenario
    from swqa_graph.conversions import reference_to_msg
    commands = subscribe(probe, ControlCommand, topics.COMMAND)
    state_pub = probe.create_publisher(PlantState, topics.PLANT_STATE, topics.DATA_QOS)
    ref_pub = probe.create_publisher(ReferenceState, topics.REFERENCE, topics.DATA_QOS)
    node = graph.start("controller", "swqa_controller", "controller_node", "-p", "scenario:=S1")
    assert probe.spin_until(lambda: state_pub.get_subscription_count() > 0
                            and ref_pub.get_subscription_count() > 0, 30)
    ref0 = load_scenario("S1").reference_path().sample(0.0)
    ref_pub.publish(reference_to_msg(ref0, 0))
    state_pub.publish(PlantState(sequence=0, t=0.0, x=math.nan, z=ref0.Z, pitch=ref0.theta))
    state_pub.publish(PlantState(sequence=0, t=0.0123, x=ref0.X, z=ref0.Z, pitch=ref0.theta))
    state_pub.publish(b"\x00\x01\x00\x00" + bytes(11))   # too short for a PlantState
    probe.spin_until(lambda: False, 1.0)
    assert commands == []                                  # neither was answered
    state_pub.publish(PlantState(sequence=0, t=0.0, x=ref0.X, z=ref0.Z, x_dot=ref0.X_dot,
                                 z_dot=ref0.Z_dot, pitch=ref0.theta, pitch_rate=ref0.theta_rate))
    assert probe.spin_until(lambda: len(commands) == 1, 10)
    assert math.isfinite(commands[0].thrust)
    out = node.output()
    assert "plant state 0 is not finite" in out and "off the 200 Hz grid" in out
    assert "malformed plant state" in out and "3 so far" in out
