"""Where the shared ``config/`` directory is: the source tree, or an override."""

import os
from pathlib import Path

__all__ = ["config_dir", "resolve_config_path", "resolve_scenario_path"]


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


def resolve_config_path(kind, name_or_path):
    """A file of ``config/<kind>/`` given as a path, or by its name (``S2``).

    A path to an existing ``.yaml`` file wins; then ``config/<kind>/<name>.yaml``; then any
    other existing path. FileNotFoundError names the kind and where it looked.
    """
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") and path.is_file():
        return path
    candidate = config_dir() / kind / f"{name_or_path}.yaml"
    if candidate.is_file():
        return candidate
    if path.is_file():
        return path
    raise FileNotFoundError(f"no {kind[:-1]} {name_or_path!r}: not a file and not in "
                            f"{config_dir() / kind}")


def resolve_scenario_path(name_or_path):
    """A scenario given as a path, or as a name under ``config/scenarios/`` (``S2``)."""
    return resolve_config_path("scenarios", name_or_path)
