"""Reindex a bag, like ``ros2 bag reindex``: rebuild its .mcap summary and metadata.yaml.

A recorder killed with SIGKILL leaves an .mcap file without a summary (no chunk
indexes, no statistics, no footer) and no metadata.yaml: rosbag2 and the ``rosbags``
reader cannot open the bag. ``reindex(bag)`` reads what can be recovered (``McapScan``:
everything up to the last complete chunk) and writes it as a complete MCAP file next to
the old one: the same header, schemas, channels with their metadata, messages with their
log and publish times and sequence numbers, and metadata records, the ``rosbag2`` record
regenerated. The new file is read back, then renamed over the old one, which is kept as
``<name>.damaged``; metadata.yaml (rosbag2 version 9) is written last.

ROS-free: the schema text and type hashes come from the file itself, not from the
installed message packages.
"""

import os
import shutil
from pathlib import Path

from mcap.writer import Writer

from .bag_reader import (BagError, McapScan, bag_file, offered_qos, read_metadata_yaml,
                         rosbag2_record_metadata)
from .bag_writer import COMPRESSIONS, rosbag2_metadata, serialized_metadata, write_metadata_yaml

__all__ = ["reindex", "scan_metadata"]


def scan_metadata(scan, custom_data=None):
    """The rosbag2 metadata (version 9) of what ``scan`` (a finished McapScan) read."""
    topics = {}
    for cid, channel in sorted(scan.channels.items()):
        schema = scan.schemas.get(channel.schema_id)
        topics[channel.topic] = {"type": schema.name if schema else "",
                                 "qos": offered_qos(scan.file, channel),
                                 "hash": channel.metadata.get("topic_type_hash", ""),
                                 "count": scan.counts.get(cid, 0)}
    spans = list(scan.times.values())
    first = min(s[0] for s in spans) if spans else None
    last = max(s[1] for s in spans) if spans else None
    return rosbag2_metadata(scan.file.name, topics, first, last, custom_data)


def reindex(bag):
    """Make ``bag`` (a bag directory or its .mcap file) readable by every reader.

    An intact file is left alone (metadata.yaml is written if it is missing or
    invalid). Otherwise the file is rewritten with what was recovered and the old one
    kept as ``<name>.damaged``. Returns a report: ``file``, ``state`` ("intact" or
    "rewritten"), ``recovery`` (None or what was wrong and how much was recovered),
    ``messages``, ``topics`` (topic -> messages), ``backup`` (the kept file, or None),
    ``metadata_yaml`` ("kept" or "written") and ``summary``, one line saying all that.
    Raises BagError for a bag nothing can be recovered from, or that cannot be written.
    """
    file = bag_file(bag)
    scan = McapScan(file).read()
    old_meta = _valid_metadata_yaml(file.parent)
    # custom_data to keep: metadata.yaml's, else the old rosbag2 record's, if any
    meta = old_meta or rosbag2_record_metadata({m.name: m.metadata for m in scan.metadata}) or {}
    custom_data = meta.get("rosbag2_bagfile_information", {}).get("custom_data")
    report = {"file": str(file), "state": "intact", "recovery": scan.recovery,
              "messages": scan.message_count,
              "topics": {c.topic: scan.counts.get(cid, 0) for cid, c in sorted(scan.channels.items())},
              "backup": None, "metadata_yaml": "kept"}
    try:
        if scan.recovery is not None:
            backup = _rewrite(scan, custom_data)
            report.update(state="rewritten", backup=str(backup))
        if scan.recovery is not None or old_meta is None:
            write_metadata_yaml(file.parent, scan_metadata(scan, custom_data))
            report["metadata_yaml"] = "written"
    except OSError as exc:
        raise BagError(exc.filename or file, f"cannot write: {exc.strerror or exc}") from None
    if scan.recovery is None:
        report["summary"] = f"{file}: intact, nothing to reindex" + (
            "; metadata.yaml written" if report["metadata_yaml"] == "written" else "")
    else:
        report["summary"] = (f"{file}: {scan.recovery}; rewritten with a summary, the old "
                             f"file kept as {backup.name}; metadata.yaml written")
    return report


def _valid_metadata_yaml(bag_dir):
    """metadata.yaml parsed; None if it is missing or invalid (then it is rewritten)."""
    try:
        return read_metadata_yaml(bag_dir / "metadata.yaml")
    except BagError:
        return None


def _rewrite(scan, custom_data):
    """Write what ``scan`` recovered as a complete MCAP file, check that it reads back
    whole, and put it in place of ``scan.file``; the path the old file is kept at."""
    file = scan.file
    tmp = file.with_name(f".{file.name}.reindex")
    try:
        with open(tmp, "wb") as stream:
            _write(scan, stream, custom_data)
            stream.flush()
            os.fsync(stream.fileno())
        check = McapScan(tmp).read()
        if check.recovery is not None or check.message_count != scan.message_count:
            raise BagError(tmp, f"rewritten file does not read back: {check.recovery or ''} "
                                f"{check.message_count} of {scan.message_count} messages")
        backup = _free_name(file.with_name(file.name + ".damaged"))
        try:
            os.link(file, backup)       # keep the old file without a moment without one
        except OSError:
            shutil.copy2(file, backup)
        os.replace(tmp, file)
    finally:
        tmp.unlink(missing_ok=True)
    return backup


def _write(scan, stream, custom_data):
    # Chunks about as large as the old file's (at least 1 KiB), with its compression.
    writer = Writer(stream, chunk_size=max(scan.largest_chunk, 1024),
                    compression=COMPRESSIONS[scan.compression or "none"])
    writer.start(profile=scan.header.profile, library=scan.header.library)
    schema_ids = {sid: writer.register_schema(name=s.name, encoding=s.encoding, data=s.data)
                  for sid, s in sorted(scan.schemas.items())}
    channel_ids = {cid: writer.register_channel(
                       topic=c.topic, message_encoding=c.message_encoding,
                       schema_id=schema_ids.get(c.schema_id, 0), metadata=dict(c.metadata))
                   for cid, c in sorted(scan.channels.items())}
    for record in scan.metadata:
        if record.name != "rosbag2":
            writer.add_metadata(record.name, dict(record.metadata))
    # A second pass over the old file: the same prefix of it, message by message.
    for channel, message in McapScan(scan.file).messages():
        writer.add_message(channel_id=channel_ids[channel.id], log_time=message.log_time,
                           data=message.data, publish_time=message.publish_time,
                           sequence=message.sequence)
    writer.add_metadata("rosbag2", serialized_metadata(scan_metadata(scan, custom_data)))
    writer.finish()


def _free_name(path):
    """``path``, or ``path.1``, ``path.2``, ... : the first that does not exist."""
    candidate, n = Path(path), 0
    while candidate.exists():
        n += 1
        candidate = Path(f"{path}.{n}")
    return candidate
