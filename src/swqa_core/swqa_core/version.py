"""The project's version as bags and campaign results record it."""

import subprocess
from functools import lru_cache
from pathlib import Path

__all__ = ["project_version", "PACKAGE_VERSION"]

PACKAGE_VERSION = "0.1.0"


@lru_cache(maxsize=None)
def project_version():
    """``git describe --always --dirty --tags`` of the checkout this package lives in, or
    ``PACKAGE_VERSION`` outside a git checkout (an installed package)."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(["git", "-C", str(here), "describe", "--always", "--dirty",
                              "--tags"], capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.TimeoutExpired):
        return PACKAGE_VERSION
    text = out.stdout.strip()
    return f"{PACKAGE_VERSION}+git.{text}" if out.returncode == 0 and text else PACKAGE_VERSION
