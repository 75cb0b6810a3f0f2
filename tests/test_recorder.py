"""The recorder: rosbag2-compatible MCAP read back by two independent readers; stopping
by SIGINT loses nothing received; SIGKILL leaves a file readable to its last chunk."""

import dataclasses
import json
import os
import signal
import subprocess

import numpy as np
import pytest
import yaml
from rosgraph_msgs.msg import Clock
from swqa_msgs.msg import ControlCommand, PlantState, ReferenceState

from graph_helpers import start_graph, subscribe, summary, wait_for_output
from swqa_bag.bag_reader import read_bag
from swqa_core.scenario import load_scenario
from swqa_graph import topics
from swqa_graph.processes import executable


@pytest.fixture(scope="module")
def s2_bag(tmp_path_factory):
    bags = tmp_path_factory.mktemp("bags")
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    proc = subprocess.run([str(executable("swqa_bringup", "swqa-run")), "S2", "--bag", "s2",
                           "--bags-dir", str(bags)], capture_output=True, text=True, timeout=300,
                          env=env)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return bags / "s2"


def _rosbags_read(path):
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    store = get_typestore(Stores.ROS2_JAZZY)
    out = {}
    with Reader(path) as reader:
        for conn in reader.connections:
            store.register(get_types_from_msg(conn.msgdef.data, conn.msgtype))
        for conn, stamp, raw in reader.messages():
            out.setdefault(conn.topic, []).append((stamp, store.deserialize_cdr(raw, conn.msgtype)))
    return out


def _fields(msg):
    """Field names of a rosbags message (a dataclass); no header, no constants."""
    return [f.name for f in dataclasses.fields(msg)
            if f.name != "header" and not f.name.startswith("_") and not f.name.isupper()]


def test_two_readers_agree(s2_bag):
    ours = read_bag(s2_bag)
    theirs = _rosbags_read(s2_bag)
    assert set(ours.messages) == set(theirs) == set(topics.GRAPH_TOPICS)
    for topic, msgs in ours.messages.items():
        assert len(msgs) == len(theirs[topic]) == (3 if topic == topics.SCENARIO else 1001)
        assert ours.log_times[topic] == [stamp for stamp, _ in theirs[topic]]
        for a, (_, b) in zip(msgs[::50], theirs[topic][::50]):
            for name in _fields(b):
                va, vb = getattr(a, name), getattr(b, name)
                if hasattr(vb, "sec"):
                    va, vb = (va.sec, va.nanosec), (vb.sec, vb.nanosec)
                va, vb = np.asarray(va), np.asarray(vb)
                same = (np.array_equal(va, vb, equal_nan=True) if va.dtype.kind == "f"
                        else np.array_equal(va, vb))
                assert same, (topic, name)


def test_bag_layout_is_rosbag2(s2_bag):
    meta = yaml.safe_load((s2_bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["storage_identifier"] == "mcap" and meta["version"] == 9
    assert meta["relative_file_paths"] == ["s2_0.mcap"]
    assert meta["message_count"] == 6 * 1001 + 3     # six tick topics, three scenarios
    contents = read_bag(s2_bag)
    for entry in meta["topics_with_message_count"]:
        tm = entry["topic_metadata"]
        assert entry["message_count"] == contents.count(tm["name"])
        assert tm["serialization_format"] == "cdr" and tm["type_description_hash"].startswith("RIHS01_")
        channel = contents.channel_metadata[tm["name"]]
        assert channel["topic_type_hash"] == tm["type_description_hash"]
        assert yaml.safe_load(channel["offered_qos_profiles"])[0]["reliability"] == "reliable"
    assert meta["custom_data"]["swqa.version"].startswith("0.1.0")
    assert "serialized_metadata" in contents.mcap_metadata["rosbag2"]
    schema = contents.schemas["swqa_msgs/msg/PlantState"]
    assert "=" * 80 + "\nMSG: std_msgs/Header" in schema and "MSG: builtin_interfaces/Time" in schema
    from swqa_core.scenario import load_scenario, to_yaml
    stored = meta["custom_data"]["swqa.resolved_scenario"]
    assert stored == to_yaml(load_scenario("S2"))            # the whole resolved scenario
    assert contents.mcap_metadata["swqa"]["swqa.resolved_scenario"] == stored
    assert [m.data for m in contents.messages[topics.SCENARIO]] == [stored] * 3


def test_type_hashes_match_ros(s2_bag):
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    contents = read_bag(s2_bag)
    store = get_typestore(Stores.ROS2_JAZZY)
    for topic, type_name in contents.types.items():
        store.register(get_types_from_msg(contents.schemas[type_name], type_name))
        assert store.hash_rihs01(type_name) == contents.channel_metadata[topic]["topic_type_hash"]


def _recorded_graph(graph, probe, bag, scenario="S2", recorder_args=()):
    received = {t: subscribe(probe, cls, t) for t, cls in (
        (topics.PLANT_STATE, PlantState), (topics.REFERENCE, ReferenceState),
        (topics.COMMAND, ControlCommand))}
    clock = []
    probe.create_subscription(Clock, topics.CLOCK, clock.append, topics.CLOCK_QOS)
    recorder = graph.start("recorder", "swqa_bag", "recorder", "-p", f"bag:={bag}",
                           "-p", "flush_period:=0.2", *recorder_args)
    plant = start_graph(graph, scenario, "-p", "mode:=realtime", "-p", "wait_for_recorder:=true",
                        state_subscribers=2, probe=probe)
    return recorder, plant, received


def test_sigint_mid_run_keeps_everything_received(graph, probe, tmp_path):
    """Every message the probe had before the recorder's SIGINT is in the bag: it was
    sent before the signal, however late the recorder's receive thread takes it in. The
    drain ends at a message sent after the stop (the plant flies on), or after drain_idle
    without any: a second here, not the default 50 ms, only so that a pause in delivery on
    a loaded host cannot end it first."""
    bag = tmp_path / "cut"
    recorder, plant, received = _recorded_graph(graph, probe, bag,
                                                recorder_args=("-p", "drain_idle:=1.0"))
    states = received[topics.PLANT_STATE]
    assert probe.spin_until(lambda: len(states) >= 500, 30)
    before = {t: [m.sequence for m in msgs] for t, msgs in received.items()}
    recorder.send(signal.SIGINT)
    assert recorder.wait(20) == 0
    report = summary(recorder)
    contents = read_bag(bag)
    assert not contents.recovered
    for topic, seqs in before.items():
        in_bag = {m.sequence for m in contents.messages[topic]}
        assert set(seqs) <= in_bag, topic
        assert contents.count(topic) == report["topics"][topic]["written"]
    assert contents.count(topics.PLANT_STATE) < 1001          # really cut mid-run
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    counts = {e["topic_metadata"]["name"]: e["message_count"] for e in meta["topics_with_message_count"]}
    assert counts == {t: contents.count(t) for t in counts}
    assert meta["message_count"] == sum(counts.values())
    assert report["lost"] == {}


def test_a_message_sent_before_the_stop_belongs_to_the_bag_however_late_it_arrives():
    from swqa_bag.recorder_node import sent_after_stop
    stop = 1_000_000_000
    assert not sent_after_stop(stop - 5, stop + 300_000_000, stop)   # late receive thread
    assert not sent_after_stop(stop + 300_000_000, stop - 5, stop)   # a sender's clock ahead
    assert sent_after_stop(stop + 1, stop + 2, stop)
    assert not sent_after_stop(stop, stop, stop)


def test_sigkill_leaves_a_readable_file(graph, probe, tmp_path):
    bag = tmp_path / "killed"
    recorder, plant, received = _recorded_graph(graph, probe, bag)
    states = received[topics.PLANT_STATE]
    assert probe.spin_until(lambda: len(states) >= 400, 30)
    seen = len(states)
    recorder.send(signal.SIGKILL)
    recorder.wait(10)
    graph.killed = True
    contents = read_bag(bag)
    assert contents.recovered
    seqs = [m.sequence for m in contents.messages[topics.PLANT_STATE]]
    assert seqs == list(range(len(seqs)))                     # a clean prefix, no holes
    # Everything up to the last complete chunk: at most one flush period (0.2 s = 40
    # states) plus one chunk's worth behind what the probe had seen.
    assert seen - 120 <= len(seqs) <= seen + 40
    assert not (bag / "metadata.yaml").exists()


def test_topic_that_never_appears(graph, tmp_path):
    bag = tmp_path / "empty"
    recorder = graph.start("recorder", "swqa_bag", "recorder", "-p", f"bag:={bag}",
                           "-p", "topics:=['/swqa/never']")
    assert wait_for_output(recorder, "recording /swqa/never", 30), recorder.output()
    assert recorder.poll() is None
    recorder.send(signal.SIGINT)
    assert recorder.wait(20) == 0
    out = recorder.output()
    assert "/swqa/never: no publisher ever appeared" in out
    report = summary(recorder)
    assert report["missing"] == ["/swqa/never"]
    assert read_bag(bag).messages == {}


@pytest.fixture
def small_disk(tmp_path):
    """A 400 kB file system of the test's own (tmpfs; the bag of S2 is about 800 kB),
    unmounted at the end; the test is skipped where mounting is not allowed."""
    disk = tmp_path / "disk"
    disk.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=400k", "tmpfs", str(disk)],
                             capture_output=True, text=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.strip()}")
    yield disk
    subprocess.run(["umount", "-l", str(disk)], check=True)


def test_a_full_disk_is_reported_and_the_bag_keeps_what_was_written(graph, probe, small_disk):
    """The disk fills during the flight: the recorder says so once, records no further,
    exits 1 at the stop with the error in its report, and what reached the disk reads
    back; the flight itself goes on."""
    bag = small_disk / "full"
    recorder = graph.start("recorder", "swqa_bag", "recorder", "-p", f"bag:={bag}",
                           "-p", "flush_period:=0.05")
    plant = start_graph(graph, load_scenario("S2"), "-p", "wait_for_recorder:=true",
                        state_subscribers=1, probe=probe)
    assert plant.wait(120) == 0, plant.output()[-1500:]
    assert wait_for_output(recorder, "cannot write", 30), recorder.output()[-1500:]
    recorder.send(signal.SIGINT)
    assert recorder.wait(30) == 1, recorder.output()[-1500:]
    out = recorder.output()
    errors = [line for line in out.splitlines() if "ERROR" in line and "cannot write" in line]
    assert len(errors) == 1 and "Traceback" not in out
    report = summary(recorder)
    assert "No space left on device" in report["error"]
    states = report["topics"][topics.PLANT_STATE]
    assert 0 < states["written"] < states["received"] == 1001
    # at most one write failed (none when a flush met the full disk first): its chunk
    # may have partly reached the disk
    assert sum(t["failed"] for t in report["topics"].values()) <= 1
    contents = read_bag(bag)          # the file as it was when the disk filled: recovered
    assert contents.recovered and \
        0 < contents.count(topics.PLANT_STATE) <= states["written"] + states["failed"]
