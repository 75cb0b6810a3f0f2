"""Read rosbag2 MCAP bags without ROS: the ``mcap`` library with mcap-ros2-support.

``read_bag(path)`` returns every message, decoded, grouped by topic; ``read_raw(path)``
the serialized messages in log-time order, for playing them back. Generic: nothing here
knows the SWQA graph's topics (swqa_bringup.bag_flight does).
"""

import struct
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from mcap.exceptions import EndOfFile, McapError
from mcap.reader import NonSeekingReader, make_reader
from mcap_ros2.decoder import DecoderFactory

__all__ = ["BagContents", "RawBag", "read_bag", "read_raw", "bag_file"]


@dataclass
class BagContents:
    path: Path
    metadata: dict                      # metadata.yaml, parsed (empty if absent)
    messages: dict = field(default_factory=dict)   # topic -> [decoded message]
    log_times: dict = field(default_factory=dict)  # topic -> [ns]
    types: dict = field(default_factory=dict)      # topic -> type name
    channel_metadata: dict = field(default_factory=dict)
    schemas: dict = field(default_factory=dict)    # type -> definition text
    mcap_metadata: dict = field(default_factory=dict)  # name -> {key: value}
    recovered: bool = False   # true: the file had no summary; read up to its last chunk

    def count(self, topic):
        return len(self.messages.get(topic, []))

    @property
    def custom_data(self):
        info = self.metadata.get("rosbag2_bagfile_information", {})
        return info.get("custom_data") or {}


def bag_file(path):
    """The .mcap file of a bag directory (or the file itself)."""
    path = Path(path)
    if path.is_file():
        return path
    files = sorted(path.glob("*.mcap"))
    if not files:
        raise FileNotFoundError(f"no .mcap file in {path}")
    return files[0]


def read_bag(path, topics=None):
    """Decode every message of ``path`` (a bag directory or an .mcap file)."""
    path = Path(path)
    meta_file = (path if path.is_dir() else path.parent) / "metadata.yaml"
    metadata = yaml.safe_load(meta_file.read_text()) if meta_file.exists() else {}
    out = BagContents(path=path, metadata=metadata or {})
    with open(bag_file(path), "rb") as stream:
        try:
            reader = make_reader(stream, decoder_factories=[DecoderFactory()])
            reader.get_summary()
            _collect(out, reader.iter_decoded_messages(topics=topics, log_time_order=True))
            for record in reader.iter_metadata():
                out.mcap_metadata[record.name] = dict(record.metadata)
        except (EndOfFile, McapError, struct.error):
            # No summary (the writer was killed): read the records in file order, up to
            # the last complete chunk.
            stream.seek(0)
            out.recovered = True
            out.messages.clear()
            reader = NonSeekingReader(stream, decoder_factories=[DecoderFactory()])
            try:
                _collect(out, reader.iter_decoded_messages(topics=topics, log_time_order=False))
            except (EndOfFile, McapError, struct.error):
                pass
    return out


@dataclass
class RawBag:
    """Serialized messages of a bag in log-time order: [(topic, log_time_ns, cdr bytes)]."""

    messages: list
    types: dict          # topic -> type name
    qos: dict            # topic -> offered QoS profiles (list of dicts)


def read_raw(path):
    """The bag's messages undecoded, for playing them back."""
    messages, types, qos = [], {}, {}
    with open(bag_file(path), "rb") as stream:
        reader = make_reader(stream)
        for schema, channel, message in reader.iter_messages(log_time_order=True):
            messages.append((channel.topic, message.log_time, message.data))
            types[channel.topic] = schema.name
            if channel.topic not in qos:
                text = channel.metadata.get("offered_qos_profiles", "")
                qos[channel.topic] = yaml.safe_load(text) if text else []
    return RawBag(messages, types, qos)


def _collect(out, iterator):
    for schema, channel, message, decoded in iterator:
        topic = channel.topic
        out.messages.setdefault(topic, []).append(decoded)
        out.log_times.setdefault(topic, []).append(message.log_time)
        out.types[topic] = schema.name
        out.channel_metadata[topic] = dict(channel.metadata)
        out.schemas[schema.name] = schema.data.decode()
