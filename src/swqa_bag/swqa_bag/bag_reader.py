"""Read rosbag2 MCAP bags without ROS: the ``mcap`` library with mcap-ros2-support.

``read_bag(path)`` returns every message, decoded, grouped by topic; ``read_raw(path)``
the serialized messages in log-time order, for playing them back. Generic: nothing here
knows the SWQA graph's topics (swqa_bringup.bag_flight does).

Both read the file front to back (``McapScan``: the ``mcap`` StreamReader, chunk by
chunk) rather than through its summary, so that an intact file and a damaged one are
read the same way: a chunk counts once it has been read whole and its CRC matches. A
file without a summary (its recorder was killed) or truncated or damaged anywhere is
thus recovered up to its last complete chunk, and ``recovery`` says so and how much. A
bag nothing can be read from raises ``BagError``: one line naming the file and the
problem, never a traceback of the mcap library.
"""

import struct
from dataclasses import dataclass, field
from pathlib import Path

import yaml
import zstandard
from mcap.exceptions import EndOfFile, InvalidMagic, McapError, RecordLengthLimitExceeded
from mcap.records import Channel, Chunk, DataEnd, Header, Message, Metadata, Schema
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap_ros2.decoder import DecoderFactory

__all__ = ["BagError", "BagContents", "RawBag", "McapScan", "read_bag", "read_raw",
           "bag_file", "read_metadata_yaml", "rosbag2_record_metadata", "offered_qos"]

# What reading a damaged file raises: the mcap library's own errors (bad magic, a record
# longer than the file, an unknown channel), a record cut short (EndOfFile, or
# struct.error on a partial field), a CRC mismatch or undecodable text (ValueError), a
# corrupt lz4 or zstd chunk (RuntimeError, ZstdError) and a corrupt length field that
# asks for more memory than there is (MemoryError, OverflowError).
_DAMAGE = (McapError, struct.error, ValueError, RuntimeError, zstandard.ZstdError,
           MemoryError, OverflowError)
# What decoding a message (CDR against its ros2msg schema) raises on a bad one.
_UNDECODABLE = (McapError, struct.error, ValueError, IndexError, KeyError, TypeError,
                NotImplementedError)


class BagError(ValueError):
    """A bag that cannot be read: ``str()`` is one line, ``<file>: <problem>``."""

    def __init__(self, file, problem):
        self.file = Path(file)
        self.problem = " ".join(str(problem).split())   # one line, whatever the cause says
        super().__init__(f"{self.file}: {self.problem}")


def bag_file(path):
    """The .mcap file of a bag directory (or the file itself)."""
    path = Path(path)
    if path.is_file():
        return path
    if not path.exists():
        raise BagError(path, "no such file or directory")
    if not path.is_dir():
        raise BagError(path, "not a file or directory")
    files = sorted(path.glob("*.mcap"))
    if not files:
        raise BagError(path, "empty directory" if not any(path.iterdir())
                       else "no .mcap file in the directory")
    return files[0]


class McapScan:
    """One pass over an MCAP file in file order, keeping what was read whole.

    ``messages()`` yields ``(channel, message)`` of each complete chunk (all of a chunk or
    none of it) and stops quietly at the first record that is cut short or damaged; as it
    goes it fills in the schemas, channels, metadata records and per-channel counts and
    log-time ranges. After the pass, ``recovery`` is None for an intact file (read to its
    footer), else a sentence saying what was wrong and how much was recovered. A file
    nothing was recovered from raises ``BagError`` at the end of the pass, as does one
    that is not an MCAP file or cannot be opened.
    """

    def __init__(self, file):
        self.file = Path(file)
        self.header = None
        self.schemas = {}          # id -> mcap Schema
        self.channels = {}         # id -> mcap Channel
        self.metadata = []         # mcap Metadata records, in file order
        self.counts = {}           # channel id -> messages
        self.times = {}            # channel id -> [first, last] log time [ns]
        self.chunks = 0
        self.compression = ""      # of the first chunk: "", "lz4" or "zstd"
        self.largest_chunk = 0     # [bytes] uncompressed
        self.end = 0               # [bytes] where the last complete record ends
        self.size = 0
        self.problem = None        # why the pass stopped before the footer
        self.data_end = False      # the data section was read to its end (DataEnd)

    @property
    def message_count(self):
        return sum(self.counts.values())

    @property
    def recovery(self):
        """None for an intact file, else what was wrong and how much was recovered."""
        if self.problem is None:
            return None
        what = "all " if self.data_end else ""
        return (f"{self.problem}: recovered {what}{_plural(self.message_count, 'message')} "
                f"in {_plural(self.chunks, 'chunk')}, up to byte {self.end} of {self.size}")

    def read(self):
        """The whole pass, for its counts and records only; returns self."""
        for _ in self.messages():
            pass
        return self

    def messages(self):
        """``(channel, message)`` of each complete chunk, in file order (one pass)."""
        try:
            stream = open(self.file, "rb")
        except OSError as exc:
            raise BagError(self.file, f"cannot open: {exc.strerror or exc}") from None
        with stream:
            self.size = self._size(stream)
            records = StreamReader(stream, emit_chunks=True, record_size_limit=self.size).records
            self.header = self._header(records)
            self.end = stream.tell()
            while True:
                try:
                    record = next(records)
                    content = self._content(record)
                except StopIteration:       # the footer and closing magic: intact
                    self.end = self.size
                    break
                except _DAMAGE as exc:
                    self.problem = self._describe(exc, stream.tell() >= self.size)
                    break
                self.end = stream.tell()
                yield from self._take(record, content)
        if self.problem and self.message_count == 0 and not self.data_end:
            raise BagError(self.file, f"{self.problem}; no complete chunk, nothing to recover")

    def _size(self, stream):
        size = stream.seek(0, 2)
        stream.seek(0)
        if size == 0:
            raise BagError(self.file, "empty file")
        return size

    def _header(self, records):
        try:
            header = next(records)
        except InvalidMagic:
            raise BagError(self.file, "not an MCAP file") from None
        except (EndOfFile, struct.error):
            raise BagError(self.file, f"truncated inside the MCAP header ({self.size} bytes)"
                           if self.size > 8 else f"too short for an MCAP file ({self.size} bytes)"
                           ) from None
        except _DAMAGE as exc:
            raise BagError(self.file, f"MCAP header unreadable ({_name(exc)})") from None
        if not isinstance(header, Header):
            raise BagError(self.file, "MCAP file without a header record")
        return header

    def _content(self, record):
        """The records ``record`` holds (a chunk's, CRC checked), each channel's schema
        and each message's channel known: else the chunk is damaged (McapError)."""
        content = breakup_chunk(record, validate_crc=True) if isinstance(record, Chunk) else [record]
        schemas = {r.id for r in content if isinstance(r, Schema)} | set(self.schemas)
        channels = {r.id for r in content if isinstance(r, Channel)} | set(self.channels)
        for r in content:
            if isinstance(r, Channel) and r.schema_id and r.schema_id not in schemas:
                raise McapError(f"channel {r.topic} refers to unknown schema {r.schema_id}")
            if isinstance(r, Message) and r.channel_id not in channels:
                raise McapError(f"message of unknown channel {r.channel_id}")
        return content

    def _take(self, record, content):
        if isinstance(record, Chunk):
            self.chunks += 1
            if self.chunks == 1:
                self.compression = record.compression
            self.largest_chunk = max(self.largest_chunk, record.uncompressed_size)
        elif isinstance(record, DataEnd):
            self.data_end = True
        elif isinstance(record, Metadata):
            self.metadata.append(record)
        for r in content:
            if isinstance(r, Schema):
                self.schemas.setdefault(r.id, r)      # the summary repeats them
            elif isinstance(r, Channel):
                self.channels.setdefault(r.id, r)
            elif isinstance(r, Message):
                self.counts[r.channel_id] = self.counts.get(r.channel_id, 0) + 1
                span = self.times.setdefault(r.channel_id, [r.log_time, r.log_time])
                span[0], span[1] = min(span[0], r.log_time), max(span[1], r.log_time)
                yield self.channels[r.channel_id], r

    def _describe(self, exc, at_eof):
        """Why the pass stopped at ``self.end``: the file ends there (a killed writer), a
        record runs past the end of the file (truncated; a length field longer than the
        whole file counts as that too), or a record is damaged."""
        part = "summary" if self.data_end else "record"
        if self.end == self.size:
            return "summary missing" if self.data_end else "no summary (recorder killed?)"
        if isinstance(exc, RecordLengthLimitExceeded) or (
                at_eof and isinstance(exc, (EndOfFile, struct.error))):
            return f"truncated inside the {part} at byte {self.end}"
        return f"damaged {part} at byte {self.end} ({_name(exc)})"


def _plural(n, noun):
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def _name(exc):
    return f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__


@dataclass
class BagContents:
    path: Path
    metadata: dict                      # metadata.yaml, parsed (else from the rosbag2 record)
    messages: dict = field(default_factory=dict)   # topic -> [decoded message]
    log_times: dict = field(default_factory=dict)  # topic -> [ns]
    types: dict = field(default_factory=dict)      # topic -> type name
    channel_metadata: dict = field(default_factory=dict)
    schemas: dict = field(default_factory=dict)    # type -> definition text
    mcap_metadata: dict = field(default_factory=dict)  # name -> {key: value}
    recovered: bool = False   # true: the file was incomplete; read up to its last chunk
    recovery: str = None      # what was wrong and how much was recovered (None: intact)

    def count(self, topic):
        return len(self.messages.get(topic, []))

    @property
    def custom_data(self):
        info = self.metadata.get("rosbag2_bagfile_information", {})
        return info.get("custom_data") or {}


def read_bag(path, topics=None):
    """Decode every message of ``path`` (a bag directory or an .mcap file).

    Per topic in log-time order. Without metadata.yaml (a killed recorder leaves none)
    ``metadata`` comes from the file's ``rosbag2`` metadata record, if it has one.
    """
    path = Path(path)
    file = bag_file(path)
    scan = McapScan(file)
    decoders, factory, rows = {}, DecoderFactory(), []
    for channel, message in scan.messages():
        if topics is None or channel.topic in topics:
            rows.append((channel, message))
    out = BagContents(path=path, metadata={}, recovered=scan.recovery is not None,
                      recovery=scan.recovery)
    for record in scan.metadata:
        out.mcap_metadata[record.name] = dict(record.metadata)
    out.metadata = read_metadata_yaml(file.parent / "metadata.yaml") or rosbag2_record_metadata(
        out.mcap_metadata) or {}
    rows.sort(key=lambda row: row[1].log_time)      # stable: file order on equal times
    for channel, message in rows:
        topic = channel.topic
        schema = scan.schemas.get(channel.schema_id)
        if channel.id not in decoders:
            decoders[channel.id] = _decoder(file, factory, channel, schema)
        try:
            decoded = decoders[channel.id](message.data)
        except _UNDECODABLE as exc:
            raise BagError(file, f"{topic}: message at log time {message.log_time} "
                                 f"undecodable ({_name(exc)})") from None
        out.messages.setdefault(topic, []).append(decoded)
        out.log_times.setdefault(topic, []).append(message.log_time)
        out.types[topic] = schema.name
        out.channel_metadata[topic] = dict(channel.metadata)
        out.schemas[schema.name] = schema.data.decode()
    return out


def _decoder(file, factory, channel, schema):
    try:
        decoder = factory.decoder_for(channel.message_encoding, schema)
    except _UNDECODABLE as exc:
        raise BagError(file, f"{channel.topic}: schema unusable ({_name(exc)})") from None
    if decoder is None:
        raise BagError(file, f"{channel.topic}: no decoder for {channel.message_encoding!r} "
                             f"messages with schema {schema.name if schema else None!r}")
    return decoder


def read_metadata_yaml(meta_file):
    """metadata.yaml parsed, or None if there is none; BagError if it is not valid."""
    try:
        text = meta_file.read_text()
    except FileNotFoundError:
        return None
    except (OSError, UnicodeDecodeError) as exc:
        raise BagError(meta_file, f"unreadable ({_name(exc)})") from None
    try:
        meta = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise BagError(meta_file, f"not valid YAML ({exc})") from None
    if not isinstance(meta, dict) or not isinstance(meta.get("rosbag2_bagfile_information"), dict):
        raise BagError(meta_file, "not rosbag2 metadata (no rosbag2_bagfile_information)")
    return meta


def rosbag2_record_metadata(mcap_metadata):
    """The bag's metadata as metadata.yaml holds it, from the ``rosbag2`` MCAP metadata
    record's ``serialized_metadata`` (``mcap_metadata``: name -> {key: value}); None if
    there is no such record or it cannot be parsed."""
    text = mcap_metadata.get("rosbag2", {}).get("serialized_metadata")
    if not text:
        return None
    try:
        info = yaml.safe_load(text)
    except yaml.YAMLError:
        return None
    if isinstance(info, dict) and "rosbag2_bagfile_information" in info:
        info = info["rosbag2_bagfile_information"]
    return {"rosbag2_bagfile_information": info} if isinstance(info, dict) else None


@dataclass
class RawBag:
    """Serialized messages of a bag in log-time order: [(topic, log_time_ns, cdr bytes)]."""

    messages: list
    types: dict          # topic -> type name
    qos: dict            # topic -> offered QoS profiles (list of dicts)
    file: Path = None    # the .mcap file read
    recovery: str = None  # what was wrong and how much was recovered (None: intact)

    @property
    def recovered(self):
        return self.recovery is not None


def read_raw(path):
    """The bag's messages undecoded, for playing them back."""
    file = bag_file(path)
    scan = McapScan(file)
    messages, types, qos = [], {}, {}
    for channel, message in scan.messages():
        messages.append((channel.topic, message.log_time, message.data))
        if channel.topic not in types:
            schema = scan.schemas.get(channel.schema_id)
            types[channel.topic] = schema.name if schema else ""
            qos[channel.topic] = offered_qos(file, channel)
    messages.sort(key=lambda m: m[1])               # stable: file order on equal times
    return RawBag(messages, types, qos, file=file, recovery=scan.recovery)


def offered_qos(file, channel):
    """The offered QoS profiles (list of dicts) ``channel`` of ``file`` stores."""
    text = channel.metadata.get("offered_qos_profiles", "")
    try:
        profiles = yaml.safe_load(text) if text else []
    except yaml.YAMLError as exc:
        raise BagError(file, f"{channel.topic}: offered_qos_profiles not valid YAML ({exc})") from None
    return profiles if isinstance(profiles, list) else []
