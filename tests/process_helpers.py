"""Helpers of the tests that start processes of their own and check none outlives them."""

from pathlib import Path


def survivors(token):
    """PIDs of live processes whose environment carries ``token``."""
    found = []
    for environ in Path("/proc").glob("[0-9]*/environ"):
        try:
            if token.encode() in environ.read_bytes():
                found.append(int(environ.parent.name))
        except OSError:
            continue
    return found
