"""Aircraft parameters of the SWQA (paper section II) as a typed, validated object."""

import math
from dataclasses import dataclass, replace
from pathlib import Path

import yaml

from .errors import ParameterError
from .validation import reject_unknown, require_finite, require_positive

__all__ = ["AeroCoefficients", "AircraftParams", "load_aircraft", "default_aircraft_path"]

DEG = math.pi / 180.0

_POSITIVE = ("mass", "inertia_x", "inertia_y", "inertia_z", "gravity", "air_density",
             "span", "aspect_ratio", "mean_chord")
_FINITE = ("cg_location", "aero_center")
_AERO_KEYS = ("CL0", "CL1", "CD0", "CD1", "CD2", "CM0", "CM1")


@dataclass(frozen=True)
class AeroCoefficients:
    """Wing coefficients with alpha in radians.

    ``C_L = CL0 + CL1 a``, ``C_D = CD0 + CD1 a + CD2 a^2``, ``C_M = CM0 + CM1 a``.
    """

    CL0: float
    CL1: float  # [1/rad]
    CD0: float
    CD1: float  # [1/rad]
    CD2: float  # [1/rad^2]
    CM0: float
    CM1: float  # [1/rad]

    @classmethod
    def from_paper_units(cls, CL0, CL1, CD0, CD1, CD2, CM0, CM1):
        """Build from the paper's per-degree slopes: the one place degrees become radians."""
        return cls(CL0=CL0, CL1=CL1 / DEG, CD0=CD0, CD1=CD1 / DEG, CD2=CD2 / DEG ** 2,
                   CM0=CM0, CM1=CM1 / DEG)


@dataclass(frozen=True)
class AircraftParams:
    """Mass, inertia, environment and wing of the SWQA. SI units, radians."""

    mass: float          # [kg]
    inertia_x: float     # [kg m^2]
    inertia_y: float     # [kg m^2]
    inertia_z: float     # [kg m^2]
    gravity: float       # [m/s^2]
    air_density: float   # [kg/m^3]
    span: float          # [m]
    aspect_ratio: float  # [-]
    mean_chord: float    # [m]
    cg_location: float   # [-] h
    aero_center: float   # [-] h0
    aero: AeroCoefficients

    @property
    def wing_area(self):
        """Reference area S = b^2 / AR [m^2]."""
        return self.span ** 2 / self.aspect_ratio

    @property
    def weight(self):
        """m g [N]."""
        return self.mass * self.gravity

    @property
    def static_margin_arm(self):
        """c-bar (h - h0) [m]: lever arm of the lift about the c.g. in (II.2)."""
        return self.mean_chord * (self.cg_location - self.aero_center)

    def with_values(self, **changes):
        """Return a copy with some fields replaced (validated again)."""
        out = replace(self, **changes)
        _validate(out.__dict__, source="with_values")
        return out

    @classmethod
    def from_mapping(cls, data, source=None):
        """Build from a mapping in the paper's units (see ``config/aircraft.yaml``)."""
        if not isinstance(data, dict):
            raise ParameterError(f"aircraft parameters (in {source}) must be a mapping")
        reject_unknown(data, _POSITIVE + _FINITE + ("aero",), source)
        for key in _POSITIVE + _FINITE + ("aero",):
            if key not in data:
                raise ParameterError(f"missing parameter {key} (in {source})")
        values = {k: require_positive(k, data[k], source) for k in _POSITIVE}
        values.update({k: require_finite(k, data[k], source) for k in _FINITE})
        aero = data["aero"]
        if not isinstance(aero, dict):
            raise ParameterError(f"aero (in {source}) must be a mapping of {_AERO_KEYS}")
        reject_unknown(aero, _AERO_KEYS, source, section="aero")
        for key in _AERO_KEYS:
            if key not in aero:
                raise ParameterError(f"missing parameter aero.{key} (in {source})")
        coeffs = {k: require_finite(f"aero.{k}", aero[k], source) for k in _AERO_KEYS}
        return cls(aero=AeroCoefficients.from_paper_units(**coeffs), **values)


def _validate(values, source):
    for key in _POSITIVE:
        require_positive(key, values[key], source)
    for key in _FINITE:
        require_finite(key, values[key], source)


def default_aircraft_path():
    """``config/aircraft.yaml`` of the source tree, or of the installed share directory."""
    from .config_paths import config_dir
    return config_dir() / "aircraft.yaml"


def load_aircraft(path=None, overrides=None):
    """Load AircraftParams from a YAML file (default: ``config/aircraft.yaml``).

    ``overrides`` is a mapping merged over the file's top-level keys (paper units).
    Raises ParameterError naming the parameter and the file.
    """
    path = Path(path) if path is not None else default_aircraft_path()
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise ParameterError(f"cannot read aircraft file {path}: {exc}") from None
    except yaml.YAMLError as exc:
        raise ParameterError(f"aircraft file {path} is not valid YAML: {exc}") from None
    if overrides:
        data = dict(data or {})
        for key, value in overrides.items():
            if key == "aero" and isinstance(value, dict):
                data["aero"] = {**data.get("aero", {}), **value}
            else:
                data[key] = value
    return AircraftParams.from_mapping(data, source=str(path))
