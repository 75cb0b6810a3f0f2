"""The scenario a bag was flown with, from the custom_data the recorder stored."""

import json

from swqa_core.scenario import load_scenario

__all__ = ["bag_scenario"]


def bag_scenario(contents, extra=None):
    """(name, overrides, Scenario) of a BagContents; ``extra`` overrides merged on top."""
    data = contents.custom_data
    name = data.get("swqa.scenario")
    if not name:
        raise ValueError(f"{contents.path}: no swqa.scenario in metadata.yaml custom_data")
    overrides = json.loads(data.get("swqa.scenario_overrides") or "{}")
    for section, values in (extra or {}).items():
        overrides.setdefault(section, {}).update(values)
    return name, overrides, load_scenario(name, overrides)
