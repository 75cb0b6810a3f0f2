"""Scenarios: the typed, resolved description of one flight (schema in swqa_core.schema)."""

from .config_paths import config_dir, resolve_scenario_path
from .loader import Scenario, load_scenario, nested, parse_set, scenario_keys, to_yaml

__all__ = ["Scenario", "load_scenario", "parse_set", "scenario_keys", "to_yaml", "nested",
           "config_dir", "resolve_scenario_path"]
