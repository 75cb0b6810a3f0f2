"""A CDR codec for flat ROS 2 messages, compiled from the message definition.

Why: rclpy converts a message to its C struct field by field with type checks, which
costs 30-40 us per PlantState here, a tenth of the lock-step step (bench/sil.py). The
graph's own messages are fixed layouts (primitives, fixed arrays, nested messages and
unbounded strings), so the nodes publish and take serialized bytes (rclpy's
``publish(bytes)`` and ``raw=True`` subscriptions) packed with ``struct`` instead. On the
wire nothing changes: the same type, the same CDR bytes (padding aside, which readers
ignore) as rmw_fastrtps writes; tests/test_cdr.py checks both directions against
rclpy.serialization.

Encoding: the 4-byte encapsulation header ``00 01 00 00`` (plain CDR, little endian),
then the fields in declaration order, each primitive aligned to its own size (8 at most)
relative to the byte after the header; a string is a uint32 length (with the NUL), the
bytes and a NUL.

A decoded message is a ``Record``: a namedtuple of the leaf fields in declaration order,
nested names joined by ``_`` (``header_stamp_sec``, ``header_frame_id``, ``sequence``,
...); a fixed array is one tuple. Top-level primitive fields keep their names, so
``record.sequence`` reads like ``msg.sequence``.
"""

import importlib
import struct
from collections import namedtuple

__all__ = ["CdrCodec", "MalformedMessage"]

ENCAPSULATION = b"\x00\x01\x00\x00"

# rosidl basic type -> (struct code, size)
_BASIC = {
    "double": ("d", 8), "float": ("f", 4), "boolean": ("?", 1), "octet": ("B", 1),
    "char": ("B", 1), "int8": ("b", 1), "uint8": ("B", 1), "int16": ("h", 2),
    "uint16": ("H", 2), "int32": ("i", 4), "uint32": ("I", 4), "int64": ("q", 8),
    "uint64": ("Q", 8),
}
_UINT32 = struct.Struct("<I")


class MalformedMessage(ValueError):
    """Bytes that are not a plain little-endian CDR encoding of the expected type."""


def _leaves(msg_class, path=()):
    """(path, kind, code, size, count) for every leaf field of ``msg_class``, in order;
    path is the attribute names from the message down (``("header", "stamp", "sec")``),
    kind is "fixed" or "string"."""
    from rosidl_parser.definition import (Array, BasicType, NamespacedType,
                                          UnboundedString)
    for name, slot in zip(msg_class.get_fields_and_field_types(), msg_class.SLOT_TYPES):
        full = path + (name,)
        if isinstance(slot, BasicType):
            code, size = _BASIC[slot.typename]
            yield full, "fixed", code, size, 1
        elif isinstance(slot, Array) and isinstance(slot.value_type, BasicType):
            code, size = _BASIC[slot.value_type.typename]
            yield full, "fixed", code, size, slot.size
        elif isinstance(slot, UnboundedString):
            yield full, "string", None, 4, 1
        elif isinstance(slot, NamespacedType):
            module = importlib.import_module(".".join(slot.namespaces))
            yield from _leaves(getattr(module, slot.name), full)
        else:
            raise TypeError(f"{msg_class.__name__}.{name}: {type(slot).__name__} fields "
                            f"are not supported by CdrCodec")


class CdrCodec:
    """Encode/decode one message type; ``CdrCodec(PlantState)``.

    ``encode(record) -> bytes`` and ``decode(bytes) -> Record`` are exact for every
    value (float64 both ways). ``to_msg`` / ``from_msg`` convert to and from the rclpy
    message object, for code that wants one.
    """

    def __init__(self, msg_class):
        self.msg_class = msg_class
        leaves = list(_leaves(msg_class))
        self._paths = [leaf[0] for leaf in leaves]
        self.Record = namedtuple(msg_class.__name__ + "Record",
                                 ["_".join(path) for path in self._paths])
        self._arrays = {i for i, leaf in enumerate(leaves) if leaf[4] > 1}
        # Runs of fixed-size leaves between strings: ("fixed", [(index, code, size,
        # count), ...]) or ("string", index). Each run's struct depends on where it
        # starts modulo 8, so it is compiled once per alignment on first use.
        self._segments = []
        for index, (_, kind, code, size, count) in enumerate(leaves):
            if kind == "string":
                self._segments.append(("string", index))
            elif self._segments and self._segments[-1][0] == "fixed":
                self._segments[-1][1].append((index, code, size, count))
            else:
                self._segments.append(("fixed", [(index, code, size, count)]))
        self._compiled = {}

    def _struct(self, segment, offset):
        key = (id(segment), offset % 8)
        compiled = self._compiled.get(key)
        if compiled is None:
            fmt, pos = "<", offset % 8
            for _, code, size, count in segment:
                pad = -pos % size
                fmt += "x" * pad + f"{count}{code}"
                pos += pad + size * count
            compiled = self._compiled[key] = struct.Struct(fmt)
        return compiled

    # -- bytes ------------------------------------------------------------------------
    def encode(self, record):
        """The CDR bytes (with the encapsulation header) of ``record``."""
        parts = [ENCAPSULATION]
        offset = 0
        for kind, body in self._segments:
            if kind == "string":
                text = record[body].encode("utf-8") + b"\x00"
                pad = -offset % 4
                parts.append(b"\x00" * pad + _UINT32.pack(len(text)) + text)
                offset += pad + 4 + len(text)
            else:
                packer = self._struct(body, offset)
                values = []
                for index, _, _, count in body:
                    if count > 1:
                        values.extend(record[index])
                    else:
                        values.append(record[index])
                parts.append(packer.pack(*values))
                offset += packer.size
        return b"".join(parts)

    def decode(self, data):
        """The Record of CDR ``data``; MalformedMessage if it is not one."""
        return self.Record._make(self._decode(data, len(self._paths)))

    def field(self, data, name):
        """The value of the leaf ``name`` (a Record field name, e.g. ``sequence``) of CDR
        ``data``, decoding only as far as that field (the recorder's check of sequence
        numbers reads it from every message)."""
        index = self.Record._fields.index(name)
        return self._decode(data, index + 1)[index]

    def _decode(self, data, count):
        """The values of the first ``count`` leaves (the others None)."""
        if len(data) < 4 or data[:2] != b"\x00\x01":
            raise MalformedMessage(f"{self.msg_class.__name__}: not little-endian plain CDR")
        values = [None] * len(self._paths)
        offset = 0
        try:
            for kind, body in self._segments:
                if kind == "string":
                    if body >= count:
                        break
                    offset += -offset % 4
                    (length,) = _UINT32.unpack_from(data, 4 + offset)
                    start = 4 + offset + 4
                    raw = data[start:start + length]
                    if length < 1 or len(raw) != length or raw[-1] != 0:
                        raise MalformedMessage(f"{self.msg_class.__name__}: bad string "
                                               f"at byte {start}")
                    values[body] = raw[:-1].decode("utf-8")
                    offset += 4 + length
                else:
                    if body[0][0] >= count:
                        break
                    unpacker = self._struct(body, offset)
                    flat = unpacker.unpack_from(data, 4 + offset)
                    offset += unpacker.size
                    pos = 0
                    for index, _, _, n in body:
                        values[index] = flat[pos:pos + n] if n > 1 else flat[pos]
                        pos += n
        except (struct.error, UnicodeDecodeError) as exc:
            raise MalformedMessage(f"{self.msg_class.__name__}: {exc}") from None
        return values

    # -- rclpy message objects --------------------------------------------------------
    def to_msg(self, record):
        """The rclpy message of ``record``."""
        msg = self.msg_class()
        for path, value in zip(self._paths, record):
            setattr(self._parent(msg, path), path[-1],
                    list(value) if isinstance(value, tuple) else value)
        return msg

    def from_msg(self, msg):
        """The Record of an rclpy message."""
        values = []
        for index, path in enumerate(self._paths):
            value = getattr(self._parent(msg, path), path[-1])
            if index in self._arrays:
                value = tuple(value.tolist() if hasattr(value, "tolist") else value)
            values.append(value)
        return self.Record._make(values)

    @staticmethod
    def _parent(msg, path):
        """The (nested) message that holds the leaf at ``path``."""
        for name in path[:-1]:
            msg = getattr(msg, name)
        return msg
