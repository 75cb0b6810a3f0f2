"""Optional actuator limits: thrust in [thrust_min, thrust_max] [N], |Tq| <= moment_max [N m]."""

import math
from dataclasses import dataclass
from typing import Optional

from .errors import ParameterError

__all__ = ["ActuatorLimits"]


@dataclass(frozen=True)
class ActuatorLimits:
    """None means unlimited (the paper's case)."""

    thrust_min: Optional[float] = None
    thrust_max: Optional[float] = None
    moment_max: Optional[float] = None

    def __post_init__(self):
        for name in ("thrust_min", "thrust_max", "moment_max"):
            v = getattr(self, name)
            if v is not None and (isinstance(v, bool) or not math.isfinite(float(v))):
                raise ParameterError(f"limits.{name} must be a finite number or null, got {v!r}")
        if self.moment_max is not None and self.moment_max <= 0:
            raise ParameterError(f"limits.moment_max must be positive, got {self.moment_max!r}")
        if (self.thrust_min is not None and self.thrust_max is not None
                and self.thrust_min >= self.thrust_max):
            raise ParameterError("limits.thrust_min must be below limits.thrust_max")

    @classmethod
    def from_mapping(cls, data, source=None):
        data = dict(data or {})
        unknown = sorted(set(data) - {"thrust_min", "thrust_max", "moment_max"})
        if unknown:
            raise ParameterError(f"unknown parameter limits.{unknown[0]} (in {source}); "
                                 "valid: moment_max, thrust_max, thrust_min")
        return cls(**data)

    def apply(self, thrust, moment):
        """(thrust, moment, clipped): the command after saturation, and whether it clipped."""
        t, m = thrust, moment
        if self.thrust_min is not None and t < self.thrust_min:
            t = self.thrust_min
        if self.thrust_max is not None and t > self.thrust_max:
            t = self.thrust_max
        if self.moment_max is not None:
            m = max(-self.moment_max, min(self.moment_max, m))
        return t, m, (t != thrust or m != moment)
