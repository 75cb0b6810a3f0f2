"""A rosbag2 bag directory with MCAP storage, written with the ``mcap`` library.

Layout: ``<dir>/metadata.yaml`` and ``<dir>/<name>_0.mcap``. The MCAP file has profile
``ros2``; one schema per type (encoding ``ros2msg``, the full definition text); one channel
per topic (message encoding ``cdr``, metadata ``offered_qos_profiles`` as a YAML string and
``topic_type_hash``); log time = receive time, publish time = send time; at close, a
metadata record ``rosbag2`` holding ``serialized_metadata`` (the bag's metadata YAML).

Durability: each chunk goes to the OS as soon as it is finalized (the stream is flushed
after every message, a no-op while the chunk is still being built in memory), at
``chunk_size`` bytes or by ``flush()`` (the recorder calls it every ``flush_period``). A process killed with SIGKILL thus leaves a file that readers recover
up to its last complete chunk; only the open chunk is lost.
"""

import os
from pathlib import Path

import yaml
from mcap.well_known import MessageEncoding, Profile, SchemaEncoding
from mcap.writer import CompressionType, Writer

from .definitions import message_definition, type_hash

__all__ = ["BagWriter", "qos_profile_dict", "rosbag2_metadata", "serialized_metadata",
           "write_metadata_yaml", "COMPRESSIONS"]

COMPRESSIONS = {"none": CompressionType.NONE, "lz4": CompressionType.LZ4,
                "zstd": CompressionType.ZSTD}
_INFINITE = {"sec": 9223372036, "nsec": 854775807}


def qos_profile_dict(qos):
    """An rclpy QoSProfile as the mapping rosbag2 (metadata version 9) stores."""
    def duration(d):
        ns = d.nanoseconds
        if ns >= 9223372036854775807 or ns == 0:
            return dict(_INFINITE)
        return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}
    return {
        "history": qos.history.name.lower(),
        "depth": int(qos.depth),
        "reliability": qos.reliability.name.lower(),
        "durability": qos.durability.name.lower(),
        "deadline": duration(qos.deadline),
        "lifespan": duration(qos.lifespan),
        "liveliness": qos.liveliness.name.lower(),
        "liveliness_lease_duration": duration(qos.liveliness_lease_duration),
        "avoid_ros_namespace_conventions": bool(qos.avoid_ros_namespace_conventions),
    }


def rosbag2_metadata(file_name, topics, first_ns, last_ns, custom_data=None):
    """The rosbag2 metadata (version 9) of a one-file bag, as metadata.yaml holds it.

    ``topics``: topic -> {"type", "qos" (list of qos_profile_dict), "hash", "count"};
    ``first_ns``/``last_ns``: the first and last log times (None: no message).
    """
    start = first_ns or 0
    duration = (last_ns - first_ns) if first_ns is not None else 0
    count = sum(e["count"] for e in topics.values())
    return {"rosbag2_bagfile_information": {
        "version": 9,
        "storage_identifier": "mcap",
        "relative_file_paths": [file_name],
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": count,
        "topics_with_message_count": [
            {"topic_metadata": {"name": topic, "type": e["type"],
                                "serialization_format": "cdr",
                                "offered_qos_profiles": e["qos"],
                                "type_description_hash": e["hash"]},
             "message_count": e["count"]}
            for topic, e in topics.items()],
        "compression_format": "",
        "compression_mode": "",
        "files": [{"path": file_name,
                   "starting_time": {"nanoseconds_since_epoch": start},
                   "duration": {"nanoseconds": duration},
                   "message_count": count}],
        "custom_data": dict(custom_data or {}) or None,
        "ros_distro": "jazzy",
    }}


def serialized_metadata(meta):
    """The ``rosbag2`` MCAP metadata record's content for ``meta`` (rosbag2_metadata)."""
    return {"serialized_metadata": yaml.safe_dump(meta["rosbag2_bagfile_information"],
                                                  sort_keys=False)}


def write_metadata_yaml(bag_dir, meta):
    """Write ``<bag_dir>/metadata.yaml`` (``meta``: rosbag2_metadata) in one step: a
    temporary file renamed over it, so a reader never sees half of it."""
    path = Path(bag_dir) / "metadata.yaml"
    tmp = path.with_name(".metadata.yaml.tmp")
    tmp.write_text(yaml.safe_dump(meta, sort_keys=False))
    os.replace(tmp, path)
    return path


class BagWriter:
    """Write serialized (CDR) messages of several topics into one rosbag2 MCAP bag."""

    def __init__(self, bag_dir, chunk_size=64 * 1024, compression="lz4"):
        self.bag_dir = Path(bag_dir)
        if self.bag_dir.exists() and any(self.bag_dir.iterdir()):
            raise FileExistsError(f"bag directory {self.bag_dir} exists and is not empty")
        self.bag_dir.mkdir(parents=True, exist_ok=True)
        self.file_name = f"{self.bag_dir.name}_0.mcap"
        self._stream = open(self.bag_dir / self.file_name, "wb")
        self._writer = Writer(self._stream, chunk_size=chunk_size,
                              compression=COMPRESSIONS[compression])
        self._writer.start(profile=Profile.ROS2, library="swqa_bag")
        self.compression = compression
        self._schemas = {}
        self.topics = {}      # topic -> dict(channel, type, qos, hash, count)
        self.first_ns = None
        self.last_ns = None
        self.closed = False
        self.custom_data = {}

    def add_topic(self, topic, type_name, offered_qos=()):
        """Register ``topic`` of ``type_name``; ``offered_qos`` a list of qos_profile_dict."""
        if topic in self.topics:
            return
        if type_name not in self._schemas:
            self._schemas[type_name] = self._writer.register_schema(
                name=type_name, encoding=SchemaEncoding.ROS2,
                data=message_definition(type_name).encode())
        qos_yaml = yaml.safe_dump(list(offered_qos), sort_keys=False).strip() if offered_qos else ""
        digest = type_hash(type_name)
        channel = self._writer.register_channel(
            topic=topic, message_encoding=MessageEncoding.CDR,
            schema_id=self._schemas[type_name],
            metadata={"offered_qos_profiles": qos_yaml, "topic_type_hash": digest})
        self.topics[topic] = {"channel": channel, "type": type_name, "qos": list(offered_qos),
                              "hash": digest, "count": 0}

    def write(self, topic, data, log_time_ns, publish_time_ns=None, sequence=0):
        """Append one message. ``count`` counts the writes that returned; a write that
        raises OSError (a full disk) is counted in ``failed``: its chunk may have partly
        reached the disk, so a recovered file can hold that message too."""
        entry = self.topics[topic]
        try:
            self._writer.add_message(channel_id=entry["channel"], log_time=log_time_ns,
                                     data=data, publish_time=publish_time_ns or log_time_ns,
                                     sequence=sequence)
            self._stream.flush()
        except OSError:
            entry["failed"] = entry.get("failed", 0) + 1
            raise
        entry["count"] += 1
        if self.first_ns is None or log_time_ns < self.first_ns:
            self.first_ns = log_time_ns
        if self.last_ns is None or log_time_ns > self.last_ns:
            self.last_ns = log_time_ns

    def add_metadata(self, name, data):
        """An MCAP metadata record ``name`` holding the str -> str mapping ``data``."""
        self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})

    def flush(self):
        """Finalize the open chunk and hand it to the OS."""
        self._writer.flush()
        self._stream.flush()

    def metadata(self):
        """The rosbag2 metadata (version 9) of what was written so far."""
        return rosbag2_metadata(self.file_name, self.topics, self.first_ns, self.last_ns,
                                self.custom_data)

    def close(self):
        """Write the summary, the rosbag2 metadata record and metadata.yaml."""
        if self.closed:
            return
        meta = self.metadata()
        self._writer.add_metadata("rosbag2", serialized_metadata(meta))
        self._writer.finish()
        self._stream.close()
        write_metadata_yaml(self.bag_dir, meta)
        self.closed = True
