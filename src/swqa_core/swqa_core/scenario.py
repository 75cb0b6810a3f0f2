"""Scenarios: one YAML file under ``config/scenarios/`` drives the offline simulator and
every node. Sections: name, description, aircraft, aircraft_overrides, path, design,
filter, disturbance, limits, simulation, no_fall (see config/scenarios/README.md)."""

from dataclasses import dataclass, field
from pathlib import Path

import yaml

from .actuators import ActuatorLimits
from .config_paths import config_dir, resolve_scenario_path
from .controller_design import DesignConfig, FilterConfig, design_controller
from .disturbance import Disturbance
from .dynamics import LongitudinalModel
from .errors import ParameterError
from .metrics import NoFallCriterion
from .params import load_aircraft
from .reference import PathConfig, ReferencePath
from .validation import reject_unknown, require_positive

__all__ = ["Scenario", "SimulationConfig", "load_scenario", "parse_overrides"]

_SECTIONS = ("name", "description", "aircraft", "aircraft_overrides", "path", "design",
             "filter", "disturbance", "limits", "simulation", "no_fall")


@dataclass(frozen=True)
class SimulationConfig:
    """Rates [Hz] and duration [s]; plant_rate must be a multiple of control_rate."""

    plant_rate: float = 1000.0
    control_rate: float = 200.0
    duration: float = 5.0

    def __post_init__(self):
        require_positive("simulation.plant_rate", self.plant_rate)
        require_positive("simulation.control_rate", self.control_rate)
        require_positive("simulation.duration", self.duration)
        ratio = self.plant_rate / self.control_rate
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ParameterError(f"simulation.plant_rate ({self.plant_rate}) must be a whole "
                                 f"multiple of simulation.control_rate ({self.control_rate})")
        steps = self.duration * self.control_rate
        if abs(steps - round(steps)) > 1e-6:
            raise ParameterError("simulation.duration must be a whole number of control periods")

    @property
    def substeps(self):
        """Plant RK4 steps per control period."""
        return int(round(self.plant_rate / self.control_rate))

    @property
    def control_steps(self):
        return int(round(self.duration * self.control_rate))

    def tick_time(self, n):
        """t_n = n / control_rate [s]: the one formula every process uses for tick n."""
        return n / self.control_rate

    @classmethod
    def from_mapping(cls, data, source=None):
        data = dict(data or {})
        reject_unknown(data, ("plant_rate", "control_rate", "duration"), source, "simulation")
        return cls(**data)


@dataclass(frozen=True)
class Scenario:
    """A parsed scenario; ``build_*`` methods make the core objects it describes."""

    name: str
    description: str
    source: str
    aircraft_file: Path
    aircraft_overrides: dict
    path: PathConfig
    design: DesignConfig
    filter: FilterConfig
    disturbance_spec: dict
    limits: ActuatorLimits
    simulation: SimulationConfig
    no_fall: NoFallCriterion
    raw: dict = field(default_factory=dict, compare=False)

    def params(self):
        return load_aircraft(self.aircraft_file, self.aircraft_overrides)

    def model(self):
        return LongitudinalModel(self.params())

    def reference_path(self, model=None):
        return ReferencePath(model or self.model(), self.path)

    def disturbance(self):
        return Disturbance.from_mapping(self.disturbance_spec, self.path.t_N, self.source)

    def controller_design(self, path=None, enforce=True):
        return design_controller(path or self.reference_path(), self.design, self.filter,
                                 enforce=enforce)


def _section(data, key, source):
    value = data.get(key) or {}
    if not isinstance(value, dict):
        raise ParameterError(f"section {key} (in {source}) must be a mapping")
    return value


def parse_overrides(items):
    """``["design.abar=paper", "filter.enabled=false"]`` -> {section: {key: value}}; each
    value is read as YAML (numbers, lists, booleans)."""
    out = {}
    for item in items or ():
        key, sep, value = item.partition("=")
        section, dot, name = key.partition(".")
        if not sep or not dot:
            raise ParameterError(f"--set {item!r}: expected section.key=value")
        out.setdefault(section, {})[name] = yaml.safe_load(value)
    return out


def load_scenario(name_or_path, overrides=None):
    """Load a scenario by name (``S2``) or path; ``overrides`` maps section -> mapping merged
    over the file (used by the nodes for their ROS parameters). Raises ParameterError."""
    path = resolve_scenario_path(name_or_path)
    source = str(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise ParameterError(f"scenario file {path} is not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise ParameterError(f"scenario file {path} must hold a mapping")
    for section, values in (overrides or {}).items():
        if isinstance(values, dict):
            data[section] = {**(data.get(section) or {}), **values}
        else:
            data[section] = values
    reject_unknown(data, _SECTIONS, source)
    aircraft = data.get("aircraft", "aircraft.yaml")
    aircraft_file = Path(aircraft)
    if not aircraft_file.is_absolute():
        near = path.parent / aircraft_file
        aircraft_file = near if near.is_file() else config_dir() / aircraft_file
    scenario = Scenario(
        name=str(data.get("name", path.stem)),
        description=str(data.get("description", "")),
        source=source,
        aircraft_file=aircraft_file,
        aircraft_overrides=_section(data, "aircraft_overrides", source),
        path=PathConfig.from_mapping(_section(data, "path", source), source),
        design=_wrap(DesignConfig.from_mapping, _section(data, "design", source), source),
        filter=_wrap(FilterConfig.from_mapping, _section(data, "filter", source), source),
        disturbance_spec=_section(data, "disturbance", source),
        limits=_wrap(ActuatorLimits.from_mapping, _section(data, "limits", source), source),
        simulation=_wrap(SimulationConfig.from_mapping, _section(data, "simulation", source),
                         source),
        no_fall=_wrap(NoFallCriterion.from_mapping, _section(data, "no_fall", source), source),
        raw=data,
    )
    scenario.disturbance()  # validate the profile now, not at the first step
    return scenario


def _wrap(builder, data, source):
    try:
        return builder(data, source)
    except ParameterError as exc:
        if source in str(exc):
            raise
        raise ParameterError(f"{exc} (in {source})") from None
    except TypeError as exc:
        raise ParameterError(f"{exc} (in {source})") from None
