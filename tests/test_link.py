"""Link emulation (swqa_link): a lock-step link delay is the sensors' delay, a lossy link
loses what its seed says and the run reports it, the relay refuses bad parameters, it
reorders only when asked; docs/latency.md's offline blocks are current."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from std_msgs.msg import String
from swqa_msgs.msg import ControlCommand, MeasuredState, PlantState

from graph_helpers import params_file, subscribe, summary
from swqa_core.analysis.docblocks import stale_blocks
from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate
from swqa_graph import topics
from swqa_graph.conversions import measured_state_to_msg
from swqa_graph.exit_codes import ExitCode
from swqa_graph.processes import executable
from swqa_link.link import LockStepLink, RealtimeLink, lost_messages
from swqa_link.links import LINKS, link_failures, parse_links

ROOT = Path(__file__).resolve().parents[1]
LINK_STATE = LINKS["measured"].output


def relay(graph, *params):
    """A relay on the test's domain; ``params`` are NAME:=VALUE strings."""
    return graph.start("relay", "swqa_link", "link_relay", *sum((["-p", p] for p in params), []))


def report(process):
    return summary(process)


# -- the models, without ROS ---------------------------------------------------------------

def test_lockstep_link_carries_tick_n_minus_k_under_tick_n():
    link = LockStepLink(2, 0.0, 0, retag=lambda old, new: (new[0], old[1]))
    out = [link.receive((n, f"payload {n}"))[0] for n in range(5)]
    assert out == [(0, "payload 0"), (1, "payload 0"), (2, "payload 0"), (3, "payload 1"),
                   (4, "payload 2")]
    fifo = LockStepLink(2, 0.0, 0)                      # no ticks: k messages behind
    assert [fifo.receive(n) for n in range(4)] == [[], [], [0], [1]]
    assert fifo.counts.pending == 2


def test_loss_follows_the_seed_and_nests():
    link = LockStepLink(0, 0.05, 3, retag=lambda old, new: new)
    delivered = [n for n in range(1001) if link.receive(n)]
    lost = lost_messages(3, 0.05, 1001)
    assert sorted(set(range(1001)) - set(delivered)) == lost and link.counts.dropped == len(lost)
    assert set(lost_messages(3, 0.01, 1001)) < set(lost)   # a larger loss: the same and more


@pytest.mark.parametrize("reorder", [True, False])
def test_realtime_link_reorders_only_when_asked(reorder):
    link = RealtimeLink(0.005, 0.005, 0.0, reorder, seed=0)
    for n in range(200):
        link.receive(n, now=n * 0.001)
    out = link.release(now=1.0)
    assert sorted(out) == list(range(200))
    assert (out != sorted(out)) == reorder and (link.counts.reordered > 0) == reorder


def test_link_failures_only_for_what_was_not_asked():
    spec, lossy = parse_links(["measured:delay_ticks=1", "command:loss=0.1"], realtime=False)
    counts = {topics.MEASURED_STATE: 1001, topics.COMMAND: 1001}
    dropped = dict(connected=True, received=1001, delivered=990, dropped=11, reordered=0,
                   pending=0, malformed=0)
    assert link_failures(lossy, dropped, counts) == []
    assert link_failures(spec, dropped, counts) == [
        "link measured: 11 messages lost, no loss asked"]


@pytest.mark.parametrize("text,realtime,message", [
    ("measured:delay=0.01", False, "need --realtime; in lock-step the delay is delay_ticks"),
    ("measured:delay_ticks=2", True, "in real time the delay is delay=SECONDS"),
    ("state:delay_ticks=2", False, "link 'state': unknown; valid: measured, command"),
    ("measured:loss=5", False, "loss must be in [0, 1]"),
    ("measured:delay=0.01,jitter=0.02", True, "jitter must not exceed delay"),
    ("measured:reorder=maybe", True, "expected true or false"),
])
def test_link_syntax_errors_name_the_problem(text, realtime, message):
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        parse_links([text], realtime)


# -- through the graph ---------------------------------------------------------------------

@pytest.mark.parametrize("k", [1, 3])
def test_lockstep_link_delay_equals_the_sensor_delay(graph, probe, k):
    """Reference, controller (reading the link), relay and plant of S2 in lock-step fly
    what the offline simulator flies with sensors.delay_ticks = k."""
    states = subscribe(probe, PlantState, topics.PLANT_STATE)
    commands = subscribe(probe, ControlCommand, topics.COMMAND)
    common = ["--params-file", params_file(graph, "S2")]
    graph.start("reference", "swqa_reference", "reference_node", *common)
    graph.start("controller", "swqa_controller", "controller_node", *common,
                "-r", f"{topics.MEASURED_STATE}:={LINK_STATE}")
    link = relay(graph, f"input:={topics.MEASURED_STATE}", f"output:={LINK_STATE}",
                 f"delay_ticks:={k}")
    assert probe.spin_until(lambda: probe.count_publishers(topics.COMMAND) > 0, 60)
    plant = graph.start("plant", "swqa_plant", "plant_node", *common,
                        "-p", "expected_state_subscribers:=1")
    assert probe.spin_until(lambda: plant.poll() is not None, 120), plant.output()[-2000:]
    assert plant.poll() == 0, plant.output()[-2000:]
    assert probe.spin_until(lambda: len(commands) >= 1001 and len(states) >= 1001, 10)
    link.stop()
    sc = load_scenario("S2", overrides={"sensors.delay_ticks": k})
    offline = simulate(sc)
    assert [m.sequence for m in states] == list(range(1001))
    assert [m.sequence for m in commands] == list(range(1001))
    s = np.array([[m.x, m.z, m.x_dot, m.z_dot, m.pitch, m.pitch_rate] for m in states])
    c = np.array([[m.thrust, m.pitch_moment] for m in commands])
    assert np.max(np.abs(s - offline.record.state)) <= 1e-9
    assert np.max(np.abs(c - [[o.thrust, o.moment] for o in offline.outputs])) <= 1e-9
    assert summary(plant)["late"] == 0
    r = report(link)
    assert (r["received"], r["delivered"], r["dropped"]) == (1001, 1001, 0)
    assert r["type"] == "swqa_msgs/msg/MeasuredState"               # inferred


def test_runner_reports_a_lossy_link(tmp_path):
    """swqa-run with a lossy measured-state link in lock-step: the seed decides which
    states are lost; each is a period the plant's watchdog stepped late, and a command
    never sent. Reported, not a failure."""
    out = tmp_path / "summary.json"
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    proc = subprocess.run([str(executable("swqa_bringup", "swqa-run")), "S2", "--link",
                           "measured:loss=0.005,seed=7", "--bags-dir", str(tmp_path),
                           "--bag", "lossy", "--json", str(out)],
                          capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    result = json.loads(out.read_text())
    lost = lost_messages(7, 0.005, 1001)
    assert len(lost) == 2
    counts = result["links"]["measured"]
    assert (counts["received"], counts["delivered"], counts["dropped"]) == (1001, 999, 2)
    assert result["plant"]["late"] == 2
    assert result["counts"][topics.COMMAND] == result["counts"][LINK_STATE] == 999
    assert "received / delivered / dropped / reordered   1001 / 999 / 2 / 0" in proc.stdout


def test_runner_refuses_a_bad_link(tmp_path):
    proc = subprocess.run([str(executable("swqa_bringup", "swqa-run")), "S2", "--link",
                           "measured:delay=0.01", "--bags-dir", str(tmp_path)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == ExitCode.BAD_INPUT
    assert "in lock-step the delay is delay_ticks" in proc.stderr


@pytest.mark.parametrize("params,message", [
    (["input:=/a"], "output is required (a topic name)"),
    (["input:=/a", "output:=/a"], "input and output are the same topic /a"),
    (["input:=/a", "output:=/b", "loss:=1.5"], "loss = 1.5 (ROS parameter of swqa_link)"),
    (["input:=/a", "output:=/b", "delay_ticks:=-1"], "delay_ticks = -1 (ROS parameter"),
    (["input:=/a", "output:=/b", "mode:=fast"], "mode = 'fast' (ROS parameter of swqa_link): "
                                                "unknown; valid: lock_step, realtime"),
    (["input:=/a", "output:=/b", "mode:=realtime", "delay:=-1"], "delay = -1 (ROS parameter"),
    (["input:=/a", "output:=/b", "delay:=0.01"], "delay is a realtime parameter"),
    (["input:=/a", "output:=/b", "reorder:=true"], "reorder needs mode realtime"),
    (["input:=/a", "output:=/b", "mode:=realtime", "delay:=0.01", "jitter:=0.02"],
     "jitter (0.02 s) must not exceed delay"),
    (["input:=/a", "output:=/b", "type:=std_msgs/msg/Nope"], "type = 'std_msgs/msg/Nope'"),
    (["input:=/a", "output:=/b", "delay_tick:=1"], "unknown parameter delay_tick"),
])
def test_relay_refuses_bad_parameters(graph, params, message):
    node = relay(graph, *params)
    assert node.wait(30) == ExitCode.BAD_INPUT
    out = node.output()
    assert "error" in out and message in out and "Traceback" not in out, out[-1500:]


def _relay_probe_messages(graph, probe, msg_type, messages, *params):
    """Publish ``messages`` from the probe through a relay of ``params``; (the list what
    comes out is appended to, the relay's process)."""
    got = subscribe(probe, msg_type, "/probe/out")
    pub = probe.create_publisher(msg_type, "/probe/in", topics.DATA_QOS)
    link = relay(graph, "input:=/probe/in", "output:=/probe/out", *params)
    assert probe.spin_until(lambda: pub.get_subscription_count() > 0, 30), link.output()
    assert probe.spin_until(lambda: probe.count_publishers("/probe/out") > 0, 10)
    for message in messages:
        pub.publish(message)
    return got, link


@pytest.mark.parametrize("reorder", [True, False])
def test_relay_reorders_in_real_time_only_when_asked(graph, probe, reorder):
    """200 states in a burst through 5 +- 5 ms of jitter: with reorder the later ones
    overtake, as the relay counts; without, the link is FIFO, whatever the draws."""
    states = [measured_state_to_msg(n, n / 200, (0.0,) * 6, n) for n in range(200)]
    got, link = _relay_probe_messages(graph, probe, MeasuredState, states, "mode:=realtime",
                                      "delay:=0.005", "jitter:=0.005",
                                      f"reorder:={str(reorder).lower()}")
    assert probe.spin_until(lambda: len(got) >= 200, 30)
    link.stop()
    order = [m.sequence for m in got]
    overtaken = sum(n < max(order[:i], default=-1) for i, n in enumerate(order))
    r = report(link)
    assert sorted(order) == list(range(200)) and r["delivered"] == 200
    assert r["reordered"] == overtaken
    assert (overtaken > 0) == reorder, order


def test_relay_delays_a_type_without_ticks_by_message_count(graph, probe):
    got, link = _relay_probe_messages(graph, probe, String,
                                      [String(data=str(n)) for n in range(5)],
                                      "type:=std_msgs/msg/String", "delay_ticks:=2")
    assert probe.spin_until(lambda: len(got) >= 3, 30)
    link.stop()
    assert [m.data for m in got] == ["0", "1", "2"]
    r = report(link)
    assert (r["received"], r["delivered"], r["pending"]) == (5, 3, 2)


def test_latency_doc_is_current():
    """docs/latency.md's offline blocks are what swqa-latency computes now; its real-time
    block is a dated measurement (swqa-latency --realtime), not re-run here."""
    from swqa_bringup.latency_report import offline, offline_blocks
    doc = ROOT / "docs" / "latency.md"
    stale = stale_blocks(doc, offline_blocks(offline()))
    assert not stale, (f"stale blocks {stale} of {doc}: run swqa-latency --update-doc "
                       f"docs/latency.md --figures docs/figures")
    measured = doc.read_text().split("<!-- BEGIN latency_realtime -->\n", 1)[1]
    assert measured.startswith("Measured 20"), "the real-time block is not dated"
