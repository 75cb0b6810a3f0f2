"""What a node reports when it ends, as data: a JSON file at the path its ``report``
parameter names (swqa-run gives each node one in the run's log folder and reads them
back), written whole or not at all. ROS-free.

Progress while a node runs is not a result: the plant prints ``PROGRESS_TAG <t> <end>``
lines, which swqa-run shows and nothing else reads.
"""

import json
import os
from pathlib import Path

__all__ = ["write_report", "read_report", "progress_line", "parse_progress", "PROGRESS_TAG"]

PROGRESS_TAG = "SWQA_PROGRESS"


def write_report(path, report):
    """Write ``report`` (a JSON-able dict) to ``path`` atomically; nothing for ''."""
    if not path:
        return
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(report, indent=1))
    os.replace(tmp, path)


def read_report(path):
    """The report a node wrote to ``path``, or None when it wrote none (it died before,
    or never got that far)."""
    try:
        return json.loads(Path(path).read_text())
    except FileNotFoundError:
        return None
    except json.JSONDecodeError as exc:
        raise ValueError(f"report {path} is not JSON: {exc}") from None


def progress_line(t, end):
    """The progress line of sim time ``t`` of ``end`` [s]."""
    return f"{PROGRESS_TAG} {t:.3f} {end:.3f}"


def parse_progress(line):
    """(t, end) of a progress line, or None for any other line."""
    if not line.startswith(PROGRESS_TAG + " "):
        return None
    try:
        t, end = line.split()[1:3]
        return float(t), float(end)
    except ValueError:
        return None
