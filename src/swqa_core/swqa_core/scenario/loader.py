"""Scenarios: YAML files under ``config/scenarios/`` -> one resolved, typed ``Scenario``.

A scenario file holds sections of keys (``path: {t_N: 5.0}``); every key it leaves out
takes its schema default (``swqa-scenario keys`` lists them), and a key of
``design.aircraft`` takes the resolved value of the same key of ``aircraft`` (the
controller's design model is the real aircraft unless a scenario says otherwise), and a
key with presets takes the value of its section's ``preset`` (``controller.px4.preset:
path``; a key the scenario sets wins over the preset; a resolved scenario sets every key,
so changing its preset alone changes no other key). A file
may start from another scenario with ``base: S2`` (a name or a path) and change a few
keys. Overrides (``--set section.key=value``, ROS parameters, a campaign's varied keys)
are applied on top, before the defaults are filled in.

The result is *resolved*: every key has its final value, and ``to_yaml`` writes it as a
scenario file that needs nothing else (no base, no config/). Bags, nodes, replays and
campaigns carry that form. Each value remembers where it came from (``sources``: a file
and line, a ``--set`` argument, a ROS parameter, or the default), and every error names
the key and that origin.
"""

import functools
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from ..criteria import OutcomeConfig, TrackingCriterion
from ..control.factory import ControllerConfig
from ..design.controller_design import DesignConfig, FilterConfig, design_controller
from ..design.mission import MissionPath
from ..design.reference import PathConfig, ReferencePath
from ..errors import DesignError, ParameterError
from ..model.actuators import ActuatorConfig
from ..model.aero import AeroConfig
from ..model.disturbance import DisturbanceConfig
from ..model.dynamics import LongitudinalModel
from ..model.params import AircraftParams
from ..model.sensors import SensorConfig
from ..model.wind import WindConfig
from ..schema import (build, coerce, flatten, rebuild, from_default, keys, param, preset_value,
                      section, suggest)
from ..sim.config import SimulationConfig
from .config_paths import resolve_scenario_path

__all__ = ["Scenario", "load_scenario", "parse_set", "scenario_keys", "to_yaml", "nested"]

# Sections of the first layout (bags before the schema): what they became.
_RENAMED = {"limits": "actuators", "aircraft_overrides": "aircraft"}
# Keys that were renamed since: read under their new name (bags and files store the old).
_MOVED = {"no_fall.altitude_tolerance": "tracking.altitude_tolerance",
          "no_fall.sink_rate_tolerance": "tracking.sink_rate_tolerance"}


@dataclass(frozen=True)
class Scenario:
    """A resolved scenario: one typed object per section (see ``swqa-scenario keys``)."""

    name: str = param("unnamed", "", "scenario name, shown in summaries and bags")
    description: str = param("", "", "one line on what the scenario flies")
    aircraft: AircraftParams = section(AircraftParams, "the real aircraft: what the plant flies")
    aero: AeroConfig = section(AeroConfig, "the plant's aerodynamic coefficients: paper or "
                               "stall (docs/models.md)")
    path: PathConfig = section(PathConfig, "the reference path, take-off (V.1) or "
                               "back-transition, and its trim")
    design: DesignConfig = section(DesignConfig, "the LQ design (IV.2)-(IV.5)")
    filter: FilterConfig = section(FilterConfig, "the Beard-Jones filter (IV.7)")
    controller: ControllerConfig = section(ControllerConfig, "the control law flown: lq, trim, "
                                           "px4, ardupilot (docs/baselines.md)")
    disturbance: DisturbanceConfig = section(DisturbanceConfig,
                                             "acceleration disturbance added to (II.1)")
    wind: WindConfig = section(WindConfig, "the air's velocity: constant, gust, Dryden "
                               "turbulence (docs/models.md)")
    actuators: ActuatorConfig = section(ActuatorConfig, "actuator limits, rate limits and "
                                        "lags of the plant")
    sensors: SensorConfig = section(SensorConfig, "noise, bias and delay of the state the "
                                    "controller reads")
    simulation: SimulationConfig = section(SimulationConfig, "rates, duration and random seed")
    outcome: OutcomeConfig = section(OutcomeConfig, "the limits of a flight's outcome: fell, "
                                     "lost control, incomplete (docs/outcomes.md)")
    tracking: TrackingCriterion = section(TrackingCriterion, "the paper's path-tracking "
                                          "check (docs/outcomes.md)")
    sources: dict = field(default_factory=dict, compare=False, repr=False,
                          metadata={"swqa_internal": True})

    # -- the core objects it describes ------------------------------------------------
    def model(self):
        """The plant: the real aircraft's dynamics (II.1)-(II.2) with ``aero``'s
        coefficients."""
        return LongitudinalModel(self.aircraft, self.aero)

    def design_model(self):
        """The controller's model of the aircraft (``design.aircraft``)."""
        return LongitudinalModel(self.design.aircraft)

    def reference_path(self, model=None):
        """The path and its trim, computed on the design model (a MissionPath for
        ``path.kind: mission``)."""
        if self.path.kind == "mission":
            return MissionPath(model or self.design_model(), self.path)
        return ReferencePath(model or self.design_model(), self.path)

    def controller_design(self, path=None, enforce=True):
        """The LQ design (and Beard-Jones filter) on the design model; a DesignError says
        which check failed and on which model of the aircraft."""
        path = path or self.reference_path()     # an infeasible path says so itself
        try:
            return design_controller(path, self.design, self.filter, enforce=enforce)
        except DesignError as exc:
            a = self.design.aircraft
            raise DesignError(
                f"controller design refused: {exc}, on the {self.design.check_model} model "
                f"of the design aircraft (design.aircraft: mass {a.mass:g} kg, I_y "
                f"{a.inertia_y:g} kg m^2); design.check_model chooses the check's model, "
                f"design.aircraft.* the aircraft it is designed for") from None

    # -- views ------------------------------------------------------------------------
    def flat(self):
        """{flat key: value} of every key, in declaration order (a new dict)."""
        return dict(self._flat)

    @functools.cached_property
    def _flat(self):
        return flatten(self)        # a resolved scenario never changes: flattened once

    def with_values(self, values, source="override"):
        """A new resolved Scenario with some flat keys ``values`` changed (coerced and
        checked as every key is, their origin ``source``), the others as they are: a key
        that follows another (design.aircraft.*) keeps its resolved value; a key that no
        scenario set and whose section's preset changed takes the new preset's value."""
        known = scenario_keys()
        flat, sources = self.flat(), dict(self.sources)
        for name, value in values.items():
            if name not in known:
                raise ParameterError(f"unknown scenario key {name} ({source})"
                                     f"{suggest(name, known)}; swqa-scenario keys lists them")
            flat[name] = coerce(known[name], value, source)
            sources[name] = source
        for name, key in known.items():
            if (key.preset_key is not None and name not in values
                    and from_default(sources.get(name, "default"))):
                flat[name], sources[name] = preset_value(key, flat[key.preset_key])
        old = self._flat
        changed = {name for name, value in flat.items()
                   if name in values or value != old[name]}
        scenario = rebuild(self, flat, sources, changed)
        object.__setattr__(scenario, "sources", sources)
        return scenario


_KEYS = None


def scenario_keys():
    """{flat name: Key} of every scenario key, in declaration order."""
    global _KEYS
    if _KEYS is None:
        _KEYS = {k.name: k for k in keys(Scenario)}
    return _KEYS


@functools.lru_cache(maxsize=None)
def _section_prefixes():
    out = set()
    for name in scenario_keys():
        parts = name.split(".")
        out.update(".".join(parts[:i]) for i in range(1, len(parts)))
    return frozenset(out)


# -- reading YAML with line numbers ---------------------------------------------------
def _construct(node):
    return yaml.constructor.SafeConstructor().construct_object(node, deep=True)


def _walk(node, prefix, source, out, sections):
    """(flat key, value, origin) of every leaf of a composed YAML mapping."""
    for key_node, value_node in node.value:
        name = prefix + str(_construct(key_node))
        origin = f"{source}:{key_node.start_mark.line + 1}"
        if name in sections:
            if not isinstance(value_node, yaml.MappingNode):
                raise ParameterError(f"{name} ({origin}) must be a mapping of keys")
            _walk(value_node, name + ".", source, out, sections)
        else:
            out.append((name, _construct(value_node), origin))


def _display(path):
    """``path`` relative to the working directory when it is below it."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def _read_file(path):
    source = _display(path)
    try:
        text = Path(path).read_text()
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except OSError as exc:
        raise ParameterError(f"cannot read scenario file {path}: {exc}") from None
    except yaml.YAMLError as exc:
        raise ParameterError(f"scenario file {path} is not valid YAML: {exc}") from None
    if root is None:
        return []
    if not isinstance(root, yaml.MappingNode):
        raise ParameterError(f"scenario file {path} must hold a mapping")
    entries = []
    _walk(root, "", source, entries, _readable_sections())
    return entries


def _entries(spec, seen=()):
    """Flat (key, value, origin) entries of a scenario name, path or mapping, with its
    ``base`` chain first; the file's own name comes from the file unless it sets one."""
    if isinstance(spec, dict):
        entries = []
        _flatten_mapping(spec, "", "mapping", entries)
        return entries
    path = resolve_scenario_path(spec)
    if path.resolve() in seen:
        raise ParameterError(f"scenario {path}: base loop through {', '.join(map(str, seen))}")
    own = _read_file(path)
    out = [("name", path.stem, _display(path))]
    for name, value, origin in own:
        if name == "base":
            if not isinstance(value, str):
                raise ParameterError(f"base ({origin}) must be a scenario name or path")
            try:
                base = _entries(_relative(value, path), seen + (path.resolve(),))
            except FileNotFoundError as exc:
                raise ParameterError(f"base ({origin}): {exc}") from None
            out = base + out
    return out + [e for e in own if e[0] != "base"]


def _relative(spec, near):
    candidate = Path(near).parent / spec
    return candidate if candidate.suffix in (".yaml", ".yml") and candidate.is_file() else spec


def _readable_sections():
    """Section names a file or a stored scenario may hold: today's, the renamed ones and
    the heads of moved keys."""
    return _section_prefixes() | set(_RENAMED) | {k.split(".")[0] for k in _MOVED}


def _flatten_mapping(mapping, prefix, origin, out):
    sections = _readable_sections()
    for key, value in mapping.items():
        name = prefix + str(key)
        if name in sections and isinstance(value, dict):
            _flatten_mapping(value, name + ".", origin, out)
        else:
            out.append((name, value, origin))


def parse_set(items):
    """``["path.t_N=5", "design.aircraft.mass=0.9"]`` -> [(key, value, origin)]; each
    value is read as YAML (numbers, lists, booleans)."""
    out = []
    for item in items or ():
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise ParameterError(f"--set {item!r}: expected section.key=value")
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError:
            value = text
        out.append((key.strip(), value, f"--set {item}"))
    return out


# -- resolution -----------------------------------------------------------------------
def load_scenario(spec, overrides=None, sets=(), override_source="override"):
    """The resolved Scenario of ``spec`` (a name under config/scenarios/, a YAML path, or
    a mapping such as a bag's resolved scenario).

    ``overrides``: {flat key: value}; ``sets``: ``--set`` strings (see parse_set); both
    are applied over the file. Raises ParameterError naming the key and its origin, and
    FileNotFoundError for a scenario that does not exist.
    """
    entries = _entries(spec)
    entries += [(k, v, override_source) for k, v in (overrides or {}).items()]
    entries += parse_set(sets)
    return resolve(entries)


def resolve(entries):
    """Scenario of flat (key, value, origin) entries, later entries winning."""
    known = scenario_keys()
    given, sources = {}, {}
    for name, value, origin in entries:
        if name in _MOVED:
            name, origin = _MOVED[name], f"{origin}, as {name}"
        if name not in known:
            head = name.split(".")[0]
            if head in _RENAMED:
                raise ParameterError(
                    f"{name} ({origin}): section {head} is now {_RENAMED[head]} (the scenario "
                    f"layout changed; see docs/scenarios.md)")
            raise ParameterError(f"unknown scenario key {name} ({origin}){suggest(name, known)};"
                                 f" swqa-scenario keys lists them")
        given[name] = coerce(known[name], value, origin)
        sources[name] = origin
    values = {}
    for name, key in known.items():       # plain keys first, then those of a preset,
        if name in given:                 # then those that follow one
            values[name] = given[name]
        elif key.follows is None and key.preset_key is None:
            values[name] = key.default
            sources[name] = "default"
    for name, key in known.items():
        if name not in values and key.preset_key is not None:
            values[name], sources[name] = preset_value(key, values[key.preset_key])
    for name, key in known.items():
        if name not in values:
            values[name] = values[key.follows]
            sources[name] = f"= {key.follows}"
    scenario = build(Scenario, values, sources)
    object.__setattr__(scenario, "sources", sources)
    return scenario


# -- writing --------------------------------------------------------------------------
def nested(flat):
    """{"path.t_N": 5.0} -> {"path": {"t_N": 5.0}} (vectors as lists)."""
    out = {}
    for name, value in flat.items():
        parts = name.split(".")
        target = out
        for part in parts[:-1]:
            target = target.setdefault(part, {})
        target[parts[-1]] = list(value) if isinstance(value, tuple) else value
    return out


class _Dumper(yaml.SafeDumper):
    """Sections as blocks, vectors on one line."""


_Dumper.add_representer(list, lambda dumper, data: dumper.represent_sequence(
    "tag:yaml.org,2002:seq", data, flow_style=True))


def to_yaml(scenario):
    """The resolved scenario as YAML text: a scenario file with every key, in schema order
    (the same text for the same values, so it can be compared and hashed)."""
    return yaml.dump(nested(scenario.flat()), Dumper=_Dumper, sort_keys=False,
                     default_flow_style=False, width=100)
