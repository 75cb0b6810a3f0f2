"""Bad bags get a clear message: a truncated or damaged .mcap is recovered up to its last
complete chunk (and says how much), anything else is one line naming the file and the
problem; a bag whose recorder was killed is reindexed and then ``rosbags`` reads it."""

import os
import random
import re
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from mcap.records import Chunk, DataEnd, Header, Message, MessageIndex
from mcap.stream_reader import StreamReader, breakup_chunk
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import ReaderError
from std_msgs.msg import Float64, String

from graph_helpers import summary
from swqa_bag.bag_reader import BagError, McapScan, bag_file, read_bag, read_raw
from swqa_bag.bag_writer import BagWriter, qos_profile_dict
from swqa_bag.reindex import reindex
from swqa_graph.processes import executable

TESTS = Path(__file__).resolve().parent
T0 = 1_700_000_000_000_000_000
CUSTOM = {"swqa.scenario": "T1"}


def _rows(n=400):
    """(topic, log time, publish time, sequence, cdr, value) of each message written."""
    rows = []
    for i in range(n):
        t = T0 + i * 10_000_000
        if i % 3 == 0:
            topic, value, msg = "/text", f"message {i} " + "x" * (i % 17), String
        else:
            topic, value, msg = "/value", i * 0.5, Float64
        rows.append((topic, t, t - 1000 - i, i, serialize_message(msg(data=value)), value))
    return rows


ROWS = _rows()


def write_bag(bag_dir, compression="lz4", kill_after=None):
    """The test bag: 1 KiB chunks, two topics, a ``swqa`` metadata record. With
    ``kill_after``: flush after that many messages, write a few more (still in the open
    chunk) and die by SIGKILL, as a killed recorder does (run it in a subprocess)."""
    writer = BagWriter(bag_dir, chunk_size=1024, compression=compression)
    writer.add_topic("/text", "std_msgs/msg/String", [qos_profile_dict(QoSProfile(depth=10))])
    writer.add_topic("/value", "std_msgs/msg/Float64", [qos_profile_dict(
        QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT))])
    writer.custom_data.update(CUSTOM)
    writer.add_metadata("swqa", {**CUSTOM, "note": "kept by reindex"})
    for i, (topic, log, pub, seq, data, _) in enumerate(ROWS):
        if i == kill_after:
            writer.flush()
        if kill_after is not None and i == kill_after + 3:
            os.kill(os.getpid(), signal.SIGKILL)
        writer.write(topic, data, log, pub, seq)
    writer.close()
    return Path(bag_dir)


def killed_bag(bag_dir, kill_after=250):
    code = (f"import sys; sys.path.insert(0, {str(TESTS)!r}); import test_bag_recovery as t; "
            f"t.write_bag({str(bag_dir)!r}, kill_after={kill_after})")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.returncode == -signal.SIGKILL, proc.stderr[-2000:]
    return Path(bag_dir)


def _layout(file):
    """(record type, start, end, messages) of each record of ``file``, in file order."""
    rows, start = [], 8                       # after the magic
    with open(file, "rb") as stream:
        for record in StreamReader(stream, emit_chunks=True).records:
            n = (sum(1 for r in breakup_chunk(record) if isinstance(r, Message))
                 if isinstance(record, Chunk) else 0)
            rows.append((type(record), start, stream.tell(), n))
            start = stream.tell()
    return rows


@pytest.fixture(scope="module", params=["lz4", "zstd", "none"])
def intact(request, tmp_path_factory):
    bag = write_bag(tmp_path_factory.mktemp("intact") / f"bag_{request.param}", request.param)
    file = bag_file(bag)
    return file, file.read_bytes(), _layout(file)


def _chunks(layout):
    return [r for r in layout if r[0] is Chunk]


def _cut(layout, size, case):
    """Truncation offset of ``case``; and the messages a reader can recover there (None:
    nothing, BagError)."""
    chunks = _chunks(layout)
    header = next(r for r in layout if r[0] is Header)
    index_after_4 = next(r for r in layout if r[0] is MessageIndex and r[1] > chunks[3][1])
    data_end = next(r for r in layout if r[0] is DataEnd)

    def upto(k):                                  # messages of the first k chunks
        return sum(c[3] for c in chunks[:k])

    return {
        "in the magic": (5, None),
        "in the header": (header[1] + 10, None),
        "after the header": (header[2], None),
        "in the first chunk": ((chunks[0][1] + chunks[0][2]) // 2, None),
        "after the first chunk": (chunks[0][2], upto(1)),
        "between chunks": (chunks[2][1], upto(2)),
        "in a later chunk": ((chunks[5][1] + chunks[5][2]) // 2, upto(5)),
        "in a message index": ((index_after_4[1] + index_after_4[2]) // 2, upto(4)),
        "in the summary": (data_end[2] + 30, len(ROWS)),
        "in the closing magic": (size - 4, len(ROWS)),
    }[case]


def _says_recovered(n):
    """How ``recovery`` puts it that ``n`` messages were recovered."""
    return f"recovered {'all ' if n == len(ROWS) else ''}{n} message{'s' * (n != 1)} in "


def _expect_prefix(bag, n):
    """read_raw and read_bag of ``bag`` give exactly the first ``n`` messages written."""
    raw = read_raw(bag)
    assert raw.messages == [(t, log, data) for t, log, _, _, data, _ in ROWS[:n]]
    assert raw.recovered and _says_recovered(n) in raw.recovery
    contents = read_bag(bag)
    assert contents.recovered and contents.recovery == raw.recovery
    for topic in ("/text", "/value"):
        want = [r for r in ROWS[:n] if r[0] == topic]
        assert [m.data for m in contents.messages.get(topic, [])] == [r[5] for r in want]
        assert contents.log_times.get(topic, []) == [r[1] for r in want]
    if n > 1:   # the types and QoS come from the channels the recovered chunks hold
        assert raw.types == {"/text": "std_msgs/msg/String", "/value": "std_msgs/msg/Float64"}
        assert raw.qos["/value"][0]["reliability"] == "best_effort"
    return raw


@pytest.mark.parametrize("case", [
    "in the magic", "in the header", "after the header", "in the first chunk",
    "after the first chunk", "between chunks", "in a later chunk", "in a message index",
    "in the summary", "in the closing magic"])
def test_truncated_bag_recovers_a_clean_prefix(intact, tmp_path, case):
    _, data, layout = intact
    offset, n = _cut(layout, len(data), case)
    bag = tmp_path / "cut"
    bag.mkdir()
    (bag / "cut_0.mcap").write_bytes(data[:offset])
    if n is None:
        for read in (read_raw, read_bag):
            with pytest.raises(BagError) as err:
                read(bag)
            assert str(err.value).startswith(f"{bag / 'cut_0.mcap'}: ") and "\n" not in str(err.value)
        return
    raw = _expect_prefix(bag, n)
    assert raw.recovery.endswith(f" of {offset}")
    if case in ("after the first chunk", "between chunks"):
        assert raw.recovery.startswith("no summary (recorder killed?)")
    elif case == "in a later chunk":
        assert raw.recovery.startswith(f"truncated inside the record at byte {_chunks(layout)[5][1]}")


def test_every_truncation_is_a_prefix_or_a_one_line_error(intact, tmp_path):
    """A sweep over the whole file: never anything but a clean prefix or BagError."""
    _, data, _ = intact
    file = tmp_path / "cut_0.mcap"
    for offset in range(0, len(data), 37):
        file.write_bytes(data[:offset])
        try:
            raw = read_raw(file)
        except BagError as exc:
            assert "\n" not in str(exc)
            continue
        n = len(raw.messages)
        assert raw.messages == [(t, log, d) for t, log, _, _, d, _ in ROWS[:n]], offset
        # "all" only once the data section was read to its end
        assert re.search(rf"recovered (all )?{n} messages? in ", raw.recovery), offset


def test_damaged_chunk_ends_the_recovery(intact, tmp_path):
    _, data, layout = intact
    fourth = _chunks(layout)[3]
    damaged = bytearray(data)
    damaged[(fourth[1] + fourth[2]) // 2] ^= 0xFF
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "bad_0.mcap").write_bytes(damaged)
    raw = _expect_prefix(tmp_path / "bad", sum(c[3] for c in _chunks(layout)[:3]))
    assert raw.recovery.startswith(f"damaged record at byte {fourth[1]} (")


def test_intact_bag_is_not_recovered(intact):
    file, _, _ = intact
    raw, contents = read_raw(file.parent), read_bag(file.parent)
    assert raw.recovery is None and not raw.recovered
    assert contents.recovery is None and not contents.recovered
    assert len(raw.messages) == len(ROWS) and contents.custom_data == CUSTOM
    assert contents.mcap_metadata["swqa"]["note"] == "kept by reindex"


@pytest.mark.parametrize("make,problem", [
    (lambda d: (d / "g_0.mcap").write_bytes(b"this is not a bag\n" * 40), "g_0.mcap: not an MCAP file"),
    (lambda d: (d / "e_0.mcap").write_bytes(b""), "e_0.mcap: empty file"),
    (lambda d: None, ": empty directory"),
    (lambda d: (d / "notes.txt").write_text("x"), ": no .mcap file in the directory"),
    (lambda d: d.rmdir(), ": no such file or directory"),
], ids=["garbage", "empty file", "empty directory", "no mcap", "missing"])
def test_bad_input_is_one_line_naming_the_file(tmp_path, make, problem):
    bag = tmp_path / "bag"
    bag.mkdir()
    make(bag)
    for call in (read_bag, read_raw, reindex):
        with pytest.raises(BagError) as err:
            call(bag)
        assert str(err.value).startswith(str(bag)) and str(err.value).endswith(problem)
        assert "\n" not in str(err.value)


def test_metadata_yaml_missing_or_invalid(intact, tmp_path):
    file, data, _ = intact
    bag = tmp_path / "nometa"
    bag.mkdir()
    (bag / "nometa_0.mcap").write_bytes(data)
    contents = read_bag(bag)                  # custom_data from the rosbag2 record
    assert contents.recovery is None and contents.custom_data == CUSTOM
    assert contents.metadata["rosbag2_bagfile_information"]["message_count"] == len(ROWS)
    (bag / "metadata.yaml").write_text("rosbag2_bagfile_information: [unclosed\n")
    with pytest.raises(BagError) as err:
        read_bag(bag)
    assert str(err.value).startswith(f"{bag / 'metadata.yaml'}: not valid YAML") and "\n" not in str(err.value)


def _rosbags(bag):
    """[(topic, log time, data value)] of ``bag`` as the rosbags reader sees it."""
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore
    store = get_typestore(Stores.ROS2_JAZZY)
    with Reader(bag) as reader:
        return [(conn.topic, stamp, store.deserialize_cdr(raw, conn.msgtype).data)
                for conn, stamp, raw in reader.messages()]


@pytest.mark.parametrize("how", ["killed", "truncated"])
def test_reindexed_bag_is_read_by_rosbags(tmp_path, how):
    bag = tmp_path / how
    if how == "killed":
        killed_bag(bag, kill_after=250)
        n, custom = 250, {}                   # no metadata.yaml, no rosbag2 record: no custom_data
        assert not (bag / "metadata.yaml").exists()
        with pytest.raises((ReaderError, FileNotFoundError)):     # no metadata.yaml
            _rosbags(bag)
    else:
        write_bag(bag)
        file = bag_file(bag)
        layout = _layout(file)
        cut = (_chunks(layout)[7][1] + _chunks(layout)[7][2]) // 2
        file.write_bytes(file.read_bytes()[:cut])    # metadata.yaml still says 400
        n, custom = sum(c[3] for c in _chunks(layout)[:7]), CUSTOM
    file = bag_file(bag)
    old = file.read_bytes()
    assert read_raw(bag).recovery.startswith(
        "no summary (recorder killed?)" if how == "killed" else "truncated inside the record")

    report = reindex(bag)
    assert report["state"] == "rewritten" and report["messages"] == n
    assert Path(report["backup"]) == file.with_name(file.name + ".damaged")
    assert Path(report["backup"]).read_bytes() == old and "kept as" in report["summary"]
    assert sorted(p.name for p in bag.iterdir()) == sorted(
        [file.name, file.name + ".damaged", "metadata.yaml"])

    assert _rosbags(bag) == [(t, log, value) for t, log, _, _, _, value in ROWS[:n]]
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["version"] == 9 and meta["message_count"] == n
    assert meta["custom_data"] == (custom or None)
    with open(file, "rb") as stream:         # a complete file: summary, same records
        reader = make_reader(stream)
        assert reader.get_summary().statistics.message_count == n
        got = [(c.topic, m.log_time, m.publish_time, m.sequence, m.data)
               for _, c, m in reader.iter_messages(log_time_order=False)]
        records = {r.name: r.metadata for r in reader.iter_metadata()}
    assert got == [r[:5] for r in ROWS[:n]]
    assert records["swqa"] == {**CUSTOM, "note": "kept by reindex"}
    assert yaml.safe_load(records["rosbag2"]["serialized_metadata"])["message_count"] == n
    contents = read_bag(bag)
    assert contents.recovery is None and contents.custom_data == custom
    assert contents.channel_metadata["/text"]["topic_type_hash"].startswith("RIHS01_")

    again = reindex(bag)                      # now intact: nothing to do
    assert again["state"] == "intact" and again["metadata_yaml"] == "kept"
    assert "nothing to reindex" in again["summary"]


def test_reindex_of_an_intact_bag_writes_only_a_missing_metadata_yaml(intact, tmp_path):
    _, data, _ = intact
    bag = tmp_path / "ok"
    bag.mkdir()
    (bag / "ok_0.mcap").write_bytes(data)
    report = reindex(bag)
    assert report["state"] == "intact" and report["metadata_yaml"] == "written"
    assert (bag / "ok_0.mcap").read_bytes() == data and not (bag / "ok_0.mcap.damaged").exists()
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["message_count"] == len(ROWS) and meta["custom_data"] == CUSTOM
    assert reindex(bag)["metadata_yaml"] == "kept"


def _swqa_bag(*args, env=None):
    return subprocess.run([str(executable("swqa_bag", "swqa-bag")), *map(str, args)],
                          capture_output=True, text=True, timeout=60, env=env)


def test_command_on_a_garbage_file_is_one_line(tmp_path):
    garbage = tmp_path / "g_0.mcap"
    garbage.write_bytes(random.Random(7).randbytes(3000))
    for command in ("info", "reindex"):
        proc = _swqa_bag(command, garbage)
        assert proc.returncode == 2, proc.stderr
        assert proc.stderr == f"swqa-bag: {garbage}: not an MCAP file\n" and proc.stdout == ""
    proc = _swqa_bag("info", tmp_path / "missing")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr


def test_command_reindexes_a_killed_bag_without_ros(tmp_path):
    bag = killed_bag(tmp_path / "killed", kill_after=100)
    proc = _swqa_bag("info", bag)
    assert proc.returncode == 0, proc.stderr
    assert "recovered: no summary (recorder killed?): recovered 100 messages" in proc.stdout
    assert "metadata.yaml: missing" in proc.stdout
    # reindex with rclpy and ament unimportable: the file alone is enough
    code = ("import sys; sys.modules['rclpy'] = sys.modules['ament_index_python'] = None; "
            "from swqa_bag.cli import main; sys.exit(main(sys.argv[1:]))")
    proc = subprocess.run([sys.executable, "-c", code, "reindex", str(bag)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "rewritten with a summary" in proc.stdout and "killed_0.mcap.damaged" in proc.stdout
    proc = _swqa_bag("info", bag)
    assert proc.returncode == 0 and "state:         intact" in proc.stdout
    assert "metadata.yaml: present" in proc.stdout and "messages:      100 " in proc.stdout


def test_player_stops_with_one_line_on_a_garbage_bag(graph, tmp_path):
    bag = tmp_path / "garbage"
    bag.mkdir()
    (bag / "garbage_0.mcap").write_bytes(b"\x89MCAP0\r\n" + bytes(range(256)) * 8)   # magic, then junk
    player = graph.start("player", "swqa_bag", "player", "-p", f"bag:={bag}")
    assert player.wait(30) == 2
    out = player.output()
    lines = [line for line in out.splitlines() if "garbage_0.mcap" in line]
    assert len(lines) == 1 and "error" in lines[0] and "Traceback" not in out, out[-1500:]


def test_player_plays_what_a_truncated_bag_holds(graph, tmp_path):
    bag = write_bag(tmp_path / "cut")
    file = bag_file(bag)
    layout = _layout(file)
    cut = (_chunks(layout)[5][1] + _chunks(layout)[5][2]) // 2
    file.write_bytes(file.read_bytes()[:cut])
    n = McapScan(file).read().message_count
    player = graph.start("player", "swqa_bag", "player", "-p", f"bag:={bag}",
                         "-p", "min_subscribers:=0", "-p", "rate:=50.0")
    assert player.wait(30) == 0, player.output()[-1500:]
    out = player.output()
    assert f"recovered {n} messages" in out and "playing what was recovered" in out
    sent = summary(player)["sent"]
    assert sent == {t: sum(1 for r in ROWS[:n] if r[0] == t) for t in ("/text", "/value")}
