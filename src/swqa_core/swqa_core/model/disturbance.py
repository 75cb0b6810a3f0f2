"""Disturbance accelerations d(t) = (dx, dz) [m/s^2] added to (II.1), earth axes Z down:
the ``disturbance`` section.

Profiles (``type``):
  none      d = 0
  paper     (V.6): d = amplitude * sin(1.1 pi sin(pi t / t_N) + 1)
  step      d = amplitude for t >= start
  sine      d = amplitude * sin(2 pi frequency t + phase)
A negative amplitude flips the sign (e.g. the sign-flipped (V.6)). Keys that a profile
does not use keep their defaults and are ignored.
"""

import math
from dataclasses import dataclass

from ..batch import SCALAR
from ..schema import param

__all__ = ["DisturbanceConfig", "Disturbance", "DISTURBANCE_TYPES"]

DISTURBANCE_TYPES = ("none", "paper", "step", "sine")


@dataclass(frozen=True)
class DisturbanceConfig:
    type: str = param("none", "", "disturbance profile: none, paper (V.6), step, sine",
                      choices=DISTURBANCE_TYPES)
    amplitude: tuple = param((1.5, 0.5), "m/s^2", "amplitude [dx, dz] of the acceleration",
                             length=2)
    t_N: float = param(5.0, "s", "t_N inside (V.6)", gt=0.0, follows="path.t_N")
    start: float = param(0.0, "s", "start time of a step")
    frequency: float = param(1.0, "Hz", "frequency of a sine", gt=0.0)
    phase: float = param(0.0, "rad", "phase of a sine")


class Disturbance:
    """Callable d(t) -> (dx, dz) [m/s^2] of a DisturbanceConfig (of F flights when
    stacked: swqa_core.batch)."""

    xp = SCALAR

    def __init__(self, config=DisturbanceConfig()):
        self.config = config
        self.kind = config.type
        self.amplitude = config.amplitude

    @property
    def active(self):
        return self.kind != "none" and any(self.amplitude)

    def __call__(self, t):
        c = self.config
        ax, az = self.amplitude
        sin = self.xp.sin
        if self.kind == "paper":
            w = sin(1.1 * math.pi * sin(math.pi * t / c.t_N) + 1.0)
        elif self.kind == "step":
            w = (t >= c.start) * 1.0
        elif self.kind == "sine":
            w = sin(2.0 * math.pi * c.frequency * t + c.phase)
        else:
            return 0.0, 0.0
        return ax * w, az * w
