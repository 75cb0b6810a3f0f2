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
    assert len(states) == 1            # nothing applied
    send(0, 15.7)                      # valid: the plant advances
    assert probe.spin_until(lambda: len(states) == 2, 5)
    send(0, 15.7)                      # already answered
    assert probe.spin_until(lambda: len(states) >= 3, 5)   # then the timeout (0.5 s)
    first_stale = next(m for m in states if m.command_stale)
    assert first_stale.commands_rejected == 5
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
