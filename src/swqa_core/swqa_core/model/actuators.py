"""Actuator limits: the ``actuators`` section. Infinite bounds mean no limit (the paper)."""

import math
from dataclasses import dataclass

from ..schema import ConstraintError, param

__all__ = ["ActuatorConfig"]


@dataclass(frozen=True)
class ActuatorConfig:
    """Thrust in [thrust_min, thrust_max] [N], |Tq| <= moment_max [N m]."""

    thrust_min: float = param(-math.inf, "N", "lowest thrust; -.inf: no limit", finite=False)
    thrust_max: float = param(math.inf, "N", "highest thrust; .inf: no limit", finite=False)
    moment_max: float = param(math.inf, "N m", "largest |pitch moment|; .inf: no limit",
                              gt=0.0, finite=False)

    def __post_init__(self):
        if not self.thrust_min < self.thrust_max:
            raise ConstraintError(
                f"actuators.thrust_min ({self.thrust_min:g}) must be below actuators.thrust_max"
                f" ({self.thrust_max:g})", ("actuators.thrust_min", "actuators.thrust_max"))

    def apply(self, thrust, moment):
        """(thrust, moment, clipped): the command after saturation, and whether it clipped."""
        t = min(max(thrust, self.thrust_min), self.thrust_max)
        m = min(max(moment, -self.moment_max), self.moment_max)
        return t, m, (t != thrust or m != moment)
