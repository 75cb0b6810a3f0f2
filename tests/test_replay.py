"""The bag player, the replay-into-controller check and the report: on the golden S2 bag,
and on bags whose scenario file was edited after they were recorded."""

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String
from swqa_msgs.msg import (ControlCommand, ControllerStatus, MeasuredState, PlantState,
                           ReferenceState)

from swqa_bag.bag_reader import read_raw
from swqa_bringup.report import PANELS
from swqa_graph import topics
from swqa_graph.processes import executable

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "bags" / "golden" / "S2"
TYPES = {topics.REFERENCE: ReferenceState, topics.PLANT_STATE: PlantState,
         topics.MEASURED_STATE: MeasuredState, topics.COMMAND: ControlCommand,
         topics.STATUS: ControllerStatus, topics.CLOCK: Clock, topics.SCENARIO: String}


def test_golden_bag_is_small_and_complete():
    size = sum(p.stat().st_size for p in GOLDEN.iterdir())
    assert size < 2 * 1024 * 1024
    raw = read_raw(GOLDEN)
    assert set(raw.types) == set(topics.GRAPH_TOPICS) and len(raw.messages) == 6 * 1001 + 3


def _play(graph, probe, *args):
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    got = {t: [] for t in TYPES}
    arrivals = {t: [] for t in TYPES}
    import time
    for topic, cls in TYPES.items():
        def on(data, t=topic):
            got[t].append(bytes(data))
            arrivals[t].append(time.monotonic())
        # A history deeper than the bag: a busy test process must never lose a sample.
        qos = QoSProfile(depth=2000, reliability=ReliabilityPolicy.RELIABLE)
        probe.create_subscription(cls, topic, on, qos, raw=True)
    player = graph.start("player", "swqa_bag", "player", "-p", f"bag:={GOLDEN}", "-p", "clock:=true",
                         "-p", "min_subscribers:=1", *args)
    assert probe.spin_until(lambda: player.poll() is not None, 120), player.output()[-1500:]
    assert player.poll() == 0, player.output()[-1500:]
    probe.spin_until(lambda: False, 0.5)
    return got, arrivals


def test_lock_step_stream_equals_the_bag(graph, probe):
    got, _ = _play(graph, probe, "-p", "mode:=lock_step")
    raw = read_raw(GOLDEN)
    for topic in TYPES:
        expected = [bytes(d) for t, _, d in raw.messages if t == topic]
        assert got[topic] == expected, topic


def test_timed_playback_follows_the_recorded_schedule(graph, probe):
    """Rate 2.0: every message in order, none sent before its recorded time over the rate
    (the player measures each send against its schedule), and the playback lasts the
    recorded span over the rate. How late the sends are depends on the machine's load: a
    benchmark figure (bench/record.py), not a test."""
    got, arrivals = _play(graph, probe, "-p", "mode:=timed", "-p", "rate:=2.0")
    raw = read_raw(GOLDEN)
    recorded = [lt for t, lt, _ in raw.messages if t == topics.PLANT_STATE]
    assert got[topics.PLANT_STATE] == [bytes(d) for t, _, d in raw.messages
                                       if t == topics.PLANT_STATE]
    report = graph.nodes[-1].report()
    assert report["lateness_min"] >= 0.0                       # never early
    span = (raw.messages[-1][1] - raw.messages[0][1]) * 1e-9
    assert report["wall_time"] >= span / 2.0 - 1e-3
    played = arrivals[topics.PLANT_STATE]
    assert len(played) == len(recorded) == 1001


def _tool(name, *args):
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    return subprocess.run([str(executable("swqa_bringup", name)), *map(str, args)],
                          capture_output=True, text=True, timeout=300, env=env)


def _check(*args, bag=GOLDEN):
    return _tool("swqa-replay-check", bag, *args)


def test_replay_check_passes_on_the_golden_bag():
    proc = _check()
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "replayed 1001 of 1001" in proc.stdout and "IDENTICAL" in proc.stdout


def test_replay_check_fails_when_a_gain_is_perturbed(tmp_path):
    out = tmp_path / "report.json"
    proc = _check("--set", "design.R=[0.06, 1.0]", "--json", str(out))
    assert proc.returncode == 1 and "DIFFERENT" in proc.stdout
    report = json.loads(out.read_text())
    assert report["fields"]["thrust"]["max_abs_diff"] > 1e-3
    assert report["fields"]["thrust"]["first_exceeds_at"] == pytest.approx(0.005)
    assert report["fields"]["trim_thrust"]["first_exceeds_at"] is None


def test_report_writes_every_panel_and_the_runner_metrics(tmp_path):
    bags = tmp_path / "bags"
    summaries = {}
    for name in ("S1", "S3"):
        out = tmp_path / f"{name}.json"
        proc = _tool("swqa-run", name, "--bag", name, "--bags-dir", bags, "--json", out)
        assert proc.returncode == 0, proc.stderr[-2000:]
        summaries[name] = json.loads(out.read_text())["metrics"]
    figs = tmp_path / "figs"
    proc = _tool("swqa-report", bags / "S1", bags / "S3", "--out", figs)
    assert proc.returncode == 0, proc.stderr
    for panel in PANELS:
        png = figs / f"{panel}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    table = json.loads((figs / "metrics.json").read_text())
    assert table == summaries
    text = (figs / "metrics.md").read_text()
    assert f"| iae_y | {summaries['S1']['iae_y']:.6g} | {summaries['S3']['iae_y']:.6g} |" in text


def test_doc_figures_are_of_todays_flights():
    """docs/figures (make figures: S1, S2, S3 through the graph, then swqa-report): the
    metrics swqa-report wrote beside the figures, from the bags they are drawn from, are
    today's offline flights' to 1e-9 (else run make figures)."""
    from metric_checks import metric_differences
    from swqa_core.analysis.metrics import scenario_metrics
    from swqa_core.scenario import load_scenario
    from swqa_core.sim.simulate import simulate
    stored = json.loads((ROOT / "docs" / "figures" / "metrics.json").read_text())
    assert list(stored) == ["S1", "S2", "S3"]
    for name, metrics in stored.items():
        sc = load_scenario(name)
        offline = scenario_metrics(simulate(sc).record, sc)
        assert metric_differences(metrics, offline, 1e-9) == [], (
            f"docs/figures is not of today's {name}: run make figures")


def test_player_selects_and_remaps_topics(graph, probe):
    got = []
    probe.create_subscription(PlantState, "/replayed/state", got.append, topics.DATA_QOS)
    other = []
    probe.create_subscription(ReferenceState, topics.REFERENCE, other.append, topics.DATA_QOS)
    player = graph.start("player", "swqa_bag", "player", "-p", f"bag:={GOLDEN}",
                         "-p", "mode:=timed", "-p", "rate:=4.0",
                         "-p", f"topics:=['{topics.PLANT_STATE}']",
                         "-p", f"remap:=['{topics.PLANT_STATE}:=/replayed/state']")
    assert probe.spin_until(lambda: player.poll() is not None, 60)
    probe.spin_until(lambda: len(got) >= 1001, 5)
    assert [m.sequence for m in got] == list(range(1001)) and other == []


def test_player_rejects_a_topic_not_in_the_bag(graph):
    player = graph.start("player", "swqa_bag", "player", "-p", f"bag:={GOLDEN}",
                         "-p", "topics:=['/nope']")
    assert player.wait(30) == 2 and "/nope" in player.output()


def test_a_bag_keeps_its_scenario_when_the_file_changes(tmp_path):
    """Record a bag of a scenario file, then edit the file: replay-check is still
    IDENTICAL and the report unchanged, because both read the bag's own scenario."""
    scenario = tmp_path / "mine.yaml"
    scenario.write_text("base: S2\nfilter: {rho_x: 4.0}\n")
    bags = tmp_path / "bags"
    flown = tmp_path / "flown.json"
    proc = _tool("swqa-run", scenario, "--bag", "mine", "--bags-dir", bags, "--json", flown)
    assert proc.returncode == 0, proc.stderr[-2000:]
    scenario.write_text("base: S2\nfilter: {rho_x: 6.0}\naircraft: {mass: 1.7}\n")
    proc = _check(bag=bags / "mine")
    assert proc.returncode == 0 and "IDENTICAL" in proc.stdout, proc.stdout + proc.stderr
    after = _tool("swqa-report", bags / "mine", "--out", tmp_path / "after")
    assert after.returncode == 0, after.stderr
    # the report judges the bag as the run did (the run's own metrics of the same bag)
    table = json.loads((tmp_path / "after" / "metrics.json").read_text())
    assert list(table.values()) == [json.loads(flown.read_text())["metrics"]]


def test_a_bag_of_the_old_layout_is_refused_or_read_against_a_named_scenario(tmp_path):
    """The first layout stored only the scenario's name and overrides."""
    from swqa_bag.bag_writer import BagWriter
    old = tmp_path / "old"
    raw = read_raw(GOLDEN)
    writer = BagWriter(old)
    for topic, type_name in raw.types.items():
        if topic != topics.SCENARIO:
            writer.add_topic(topic, type_name, raw.qos[topic])
    for topic, log_time, data in raw.messages:
        if topic != topics.SCENARIO:
            writer.write(topic, data, log_time)
    writer.custom_data = {"swqa.scenario": "S2", "swqa.scenario_overrides": "{}"}
    writer.close()
    for tool, extra in (("swqa-report", ["--out", tmp_path / "figs"]), ("swqa-replay-check", [])):
        proc = _tool(tool, old, *extra)
        assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
        assert "names scenario 'S2'" in proc.stderr and "--scenario" in proc.stderr
    proc = _check("--scenario", "S2", bag=old)
    assert proc.returncode == 0 and "IDENTICAL" in proc.stdout, proc.stdout + proc.stderr


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_an_interrupted_replay_check_stops_its_nodes(tmp_path, sig):
    """Interrupted once its controller and player run, swqa-replay-check stops them (they
    run in sessions of their own: the signal reaches only the tool), says so in one line
    and exits 128 + the signal."""
    from process_helpers import survivors
    token = f"SWQA_TEST_REPLAY={tmp_path}"
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    env["SWQA_TEST_REPLAY"] = str(tmp_path)         # its nodes inherit it
    proc = subprocess.Popen([str(executable("swqa_bringup", "swqa-replay-check")), str(GOLDEN)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    end = time.monotonic() + 120
    while len(survivors(token)) < 3 and proc.poll() is None and time.monotonic() < end:
        time.sleep(0.02)                 # the tool, its controller and its player
    assert proc.poll() is None, proc.communicate()[0]
    proc.send_signal(sig)
    output = proc.communicate(timeout=60)[0]
    assert proc.returncode == 128 + sig, output
    assert "Traceback" not in output and f"interrupted ({sig.name}); its nodes stopped" in output
    assert survivors(token) == []
