"""The node graph in lock-step equals the offline simulation of the same scenario, also
with the real aircraft or only the controller's design model changed."""

from pathlib import Path

import numpy as np
import pytest
from swqa_msgs.msg import ControlCommand, ControllerStatus, MeasuredState, PlantState

from graph_helpers import params_file, start_graph, subscribe, summary
from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate
from swqa_graph import topics


def fly(graph, probe, scenario):
    states = subscribe(probe, PlantState, topics.PLANT_STATE)
    commands = subscribe(probe, ControlCommand, topics.COMMAND)
    statuses = subscribe(probe, ControllerStatus, topics.STATUS)
    plant = start_graph(graph, scenario, probe=probe)
    n = scenario.simulation.control_steps
    assert probe.spin_until(lambda: plant.poll() is not None, 120), plant.output()[-2000:]
    assert plant.poll() == 0, plant.output()[-2000:]
    # The plant exits once every reader acknowledged its last state: it is in the probe's
    # queue, and taken here (with every command and status) before the graph stops.
    probe.spin_until(lambda: len(states) >= n + 1 and len(commands) >= n + 1
                     and len(statuses) >= n + 1, 10)
    graph.stop_all()
    return states, commands, statuses, plant


def as_arrays(states, commands):
    commands = sorted(commands, key=lambda m: m.sequence)
    s = np.array([[m.x, m.z, m.x_dot, m.z_dot, m.pitch, m.pitch_rate] for m in states])
    c = np.array([[m.thrust, m.pitch_moment, m.part_thrust[2]] for m in commands])
    return s, c


@pytest.mark.parametrize("name,changes", [
    ("S1", {}), ("S2", {}),
    ("S1", {"aircraft.mass": 1.76}),          # a heavier aircraft, designed for as it is
    ("S2", {"design.aircraft.mass": 1.44}),   # the controller believes it is 10 % lighter
])
def test_lockstep_equals_offline(graph, probe, name, changes):
    sc = load_scenario(name, overrides=changes)
    states, commands, statuses, plant = fly(graph, probe, sc)
    offline = simulate(sc)
    n = sc.simulation.control_steps
    assert [m.sequence for m in states] == list(range(n + 1)), "states"
    assert sorted(m.sequence for m in commands) == list(range(n + 1)), "commands"  # once each
    s, c = as_arrays(states, commands)
    info = summary(plant)
    assert info["late"] == 0 and info["rejected"] == 0, info     # no failsafe step
    assert np.max(np.abs(s - offline.record.state)) <= 1e-9
    expected = np.array([[o.thrust, o.moment, o.rejection[0]] for o in offline.outputs])
    assert np.max(np.abs(c - expected)) <= 1e-9
    assert sorted(m.sequence for m in statuses) == list(range(n + 1)), "statuses"
    statuses = sorted(statuses, key=lambda m: m.sequence)
    x = np.array([m.incremental_state for m in statuses])
    assert np.max(np.abs(x - np.array([o.x for o in offline.outputs]))) <= 1e-9
    assert info["periods"] == n
    # Its writers keep the whole flight: a full keep-last history costs each publish.
    assert (f"states and /clock reliable, transient_local, keep_last depth {n + 1}"
            in plant.output()), plant.output()[-1500:]
    if changes:       # the change reached the flight: it is not the plain scenario's
        plain = simulate(load_scenario(name)).record.state
        assert np.max(np.abs(plain - offline.record.state)) > 1e-3


def test_the_reference_node_publishes_the_offline_path_without_numba(graph, probe):
    """Its path's kernels run interpreted (the node's docstring): every tick's reference
    equals the offline path's sample, and its process maps no numba (llvmlite's LLVM)."""
    from swqa_msgs.msg import ReferenceState

    from swqa_graph.conversions import msg_to_reference
    sc = load_scenario("S2_real")
    got = subscribe(probe, ReferenceState, topics.REFERENCE)
    reference = graph.start("reference", "swqa_reference", "reference_node",
                            "--params-file", params_file(graph, sc))
    ticks = sc.simulation.control_steps + 1
    assert probe.spin_until(lambda: len(got) >= ticks or reference.poll() is not None,
                            60), reference.output()[-2000:]
    maps = Path(f"/proc/{reference.proc.pid}/maps").read_text()
    assert "llvmlite" not in maps and "numba" not in maps
    path = sc.reference_path()
    expected = [path.sample(sc.simulation.tick_time(n)) for n in range(ticks)]
    assert [m.sequence for m in got] == list(range(ticks))
    assert [msg_to_reference(m) for m in got] == expected     # every field, bit for bit


def test_tick_writers_keep_the_flight_up_to_a_cap():
    assert topics.tick_qos(9001).depth == 9001
    assert topics.tick_qos(10).depth == topics.HISTORY_DEPTH
    assert topics.tick_qos(10 ** 7).depth == topics.TICK_HISTORY_MAX
    assert topics.flight_qos(10 ** 7).depth == 10 ** 7      # the reference: every tick


def test_two_runs_are_identical(graph, probe):
    first = fly(graph, probe, load_scenario("S2"))
    s1, c1 = as_arrays(first[0], first[1])
    first[0].clear()
    first[1].clear()
    graph.nodes.clear()
    second = fly(graph, probe, load_scenario("S2"))
    s2, c2 = as_arrays(second[0], second[1])
    assert [m.sequence for m in second[0]] == list(range(1001)), second[3].output()[-1500:]
    assert s1.shape == s2.shape == (1001, 6)
    assert c1.shape == c2.shape == (1001, 3)
    assert np.array_equal(s1, s2)
    assert np.array_equal(c1, c2), np.argwhere(c1 != c2)[:5]


@pytest.mark.parametrize("name", ["S2_stall", "S2_gust", "S2_turbulence", "S2_actuators",
                                  "S2_sensors", "S2_real"])
def test_plant_models_fly_the_offline_numbers(graph, probe, name):
    """Each plant model through the graph, noise and turbulence included: lock-step equals
    the offline run to 1e-9, and the bag's topics hold the true and the measured state."""
    measured = subscribe(probe, MeasuredState, topics.MEASURED_STATE)
    sc = load_scenario(name)
    states, commands, _, plant = fly(graph, probe, sc)
    offline = simulate(sc)
    s, c = as_arrays(states, commands)
    assert summary(plant)["rejected"] == 0
    assert np.max(np.abs(s - offline.record.state)) <= 1e-9
    assert np.max(np.abs(c[:, :2] - np.array([[o.thrust, o.moment] for o in offline.outputs]))) <= 1e-9
    probe.spin_until(lambda: len(measured) >= 1001, 10)
    m = np.array([[x.x, x.z, x.x_dot, x.z_dot, x.pitch, x.pitch_rate]
                  for x in sorted(measured, key=lambda x: x.sequence)])
    assert np.max(np.abs(m - offline.measured)) <= 1e-9
    if not sc.sensors.ideal:                        # the controller did not read the truth
        assert np.max(np.abs(m - offline.record.state)) > 1e-4
    held = np.array([x.thrust for x in states[1:]])
    assert np.max(np.abs(held - np.array([p.thrust for p in offline.periods]))) <= 1e-9
    # State 0 follows no period: its input fields say so (NaN), none reads as 0 N.
    first = states[0]
    assert first.sequence == 0
    assert all(np.isnan(getattr(first, f)) for f in (
        "thrust", "pitch_moment", "commanded_thrust", "commanded_pitch_moment",
        "actual_thrust", "actual_pitch_moment")), first
    if offline.record.actual_thrust is not None:    # the body's thrust, from t_1 on
        actual = np.array([x.actual_thrust for x in states[1:]])
        assert np.max(np.abs(actual - offline.record.actual_thrust[1:])) <= 1e-9


def test_a_baseline_reports_its_abort(graph, probe):
    """PX4's quad-chute: a transition that times out goes back to hover, in the status.
    (Every law and preset against offline: tests/test_baselines.py.)"""
    sc = load_scenario("S1", overrides={"controller.law": "px4",
                                        "controller.px4.VT_TRANS_TIMEOUT": 1.0})
    _, _, statuses, _ = fly(graph, probe, sc)
    phases = [m.phase for m in sorted(statuses, key=lambda m: m.sequence)]
    assert phases[-1] == "abort" and "transition" in phases
    assert any(m.event for m in statuses if m.phase == "abort")
