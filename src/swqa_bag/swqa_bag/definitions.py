"""Message definitions and type hashes of installed ROS 2 types, read from the ament index
(``share/<pkg>/msg/<Type>.msg`` and ``.json``), the way rosbag2 stores them in MCAP:
the type's .msg text, then each dependency as a block that starts with a line of 80 '='
and a line ``MSG: pkg/Type``."""

import json
import re
from functools import lru_cache
from pathlib import Path

__all__ = ["message_definition", "type_hash", "split_type", "dependencies"]

_PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16",
               "uint16", "int32", "uint32", "int64", "uint64", "string", "wstring"}
_SEPARATOR = "=" * 80


def split_type(type_name):
    """``pkg/msg/Type`` (or ``pkg/Type``) -> (pkg, Type)."""
    parts = type_name.split("/")
    if len(parts) == 3 and parts[1] == "msg":
        return parts[0], parts[2]
    if len(parts) == 2:
        return parts[0], parts[1]
    raise ValueError(f"not a message type name: {type_name!r}")


def _share(package):
    from ament_index_python.packages import get_package_share_directory
    return Path(get_package_share_directory(package))


@lru_cache(maxsize=None)
def _msg_text(package, name):
    return (_share(package) / "msg" / f"{name}.msg").read_text()


_CONSTANT = re.compile(r"^\S+\s+[A-Za-z_][A-Za-z0-9_]*\s*=")


def _field_types(package, text):
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line or _CONSTANT.match(line):
            continue
        base = re.sub(r"<=\d+$", "", re.sub(r"\[.*\]$", "", line.split()[0]))
        if base in _PRIMITIVES:
            continue
        if base == "Header":
            out.append(("std_msgs", "Header"))
        elif "/" in base:
            out.append(split_type(base))
        else:
            out.append((package, base))
    return out


def dependencies(type_name):
    """Nested message types of ``type_name``, depth first, each once: [(pkg, Type), ...]."""
    seen = []

    def visit(package, name):
        for dep in _field_types(package, _msg_text(package, name)):
            if dep not in seen:
                seen.append(dep)
                visit(*dep)

    visit(*split_type(type_name))
    return seen


@lru_cache(maxsize=None)
def message_definition(type_name):
    """The full ros2msg definition text of ``type_name``, dependencies concatenated."""
    package, name = split_type(type_name)
    parts = [_msg_text(package, name).rstrip("\n")]
    for dep_pkg, dep_name in dependencies(type_name):
        parts.append(f"{_SEPARATOR}\nMSG: {dep_pkg}/{dep_name}\n"
                     + _msg_text(dep_pkg, dep_name).rstrip("\n"))
    return "\n".join(parts) + "\n"


@lru_cache(maxsize=None)
def type_hash(type_name):
    """RIHS01 type hash of ``type_name`` from its generated type description."""
    package, name = split_type(type_name)
    data = json.loads((_share(package) / "msg" / f"{name}.json").read_text())
    full = f"{package}/msg/{name}"
    for entry in data.get("type_hashes", []):
        if entry.get("type_name") == full:
            return entry["hash_string"]
    raise KeyError(f"no type hash for {full}")
