"""Where the shared ``config/`` directory is: the source tree, or an override."""

import os
from pathlib import Path

__all__ = ["config_dir", "resolve_scenario_path"]


def config_dir():
    """The project's ``config/`` directory.

    ``SWQA_CONFIG_DIR`` wins; otherwise the ``config/`` folder of the source checkout that
    this package lives in (``src/swqa_core/swqa_core`` -> repository root), or the one
    installed in ``share/swqa_core/config`` next to an installed package.
    """
    env = os.environ.get("SWQA_CONFIG_DIR")
    if env:
        return Path(env)
    here = Path(__file__).resolve()
    for parent in here.parents:
        candidate = parent / "config"
        if (candidate / "scenarios" / "S1.yaml").is_file():
            return candidate
        candidate = parent / "share" / "swqa_core" / "config"
        if (candidate / "scenarios" / "S1.yaml").is_file():
            return candidate
    raise FileNotFoundError("no config/scenarios/S1.yaml found; set SWQA_CONFIG_DIR")


def resolve_scenario_path(name_or_path):
    """A scenario given as a path, or as a name under ``config/scenarios/`` (``S2``)."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") and path.exists():
        return path
    candidate = config_dir() / "scenarios" / f"{name_or_path}.yaml"
    if candidate.is_file():
        return candidate
    if path.exists():
        return path
    raise FileNotFoundError(
        f"no scenario {name_or_path!r}: not a file and not in {config_dir() / 'scenarios'}")
