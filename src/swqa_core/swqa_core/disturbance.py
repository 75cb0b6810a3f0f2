"""Disturbance accelerations d(t) = (dx, dz) [m/s^2] added to (II.1), earth axes Z down.

Profiles (``type``):
  none      d = 0
  paper     (V.6): d = amplitude * sin(1.1 pi sin(pi t / t_N) + 1)   (default [1.5, 0.5])
  step      d = amplitude for t >= start
  sine      d = amplitude * sin(2 pi frequency t + phase)
A negative amplitude flips the sign (e.g. the sign-flipped (V.6)). Keys that a profile
does not use are accepted and ignored, so one set of ROS parameters serves every profile.
"""

import math

from .errors import ParameterError
from .validation import reject_unknown, require_finite, require_positive

__all__ = ["Disturbance", "DISTURBANCE_TYPES"]

DISTURBANCE_TYPES = ("none", "paper", "step", "sine")
_KEYS = ("type", "amplitude", "t_N", "start", "frequency", "phase")


class Disturbance:
    """Callable d(t) -> (dx, dz) [m/s^2] built from a scenario's ``disturbance:`` section."""

    def __init__(self, kind="none", amplitude=(0.0, 0.0), t_N=5.0, start=0.0,
                 frequency=1.0, phase=0.0):
        if kind not in DISTURBANCE_TYPES:
            raise ParameterError(f"disturbance.type {kind!r} unknown; "
                                 f"valid: {', '.join(DISTURBANCE_TYPES)}")
        if len(amplitude) != 2:
            raise ParameterError("disturbance.amplitude must be [dx, dz]")
        self.kind = kind
        self.amplitude = tuple(require_finite("disturbance.amplitude", a) for a in amplitude)
        self.t_N = require_positive("disturbance.t_N", t_N)
        self.start = require_finite("disturbance.start", start)
        self.frequency = require_positive("disturbance.frequency", frequency)
        self.phase = require_finite("disturbance.phase", phase)

    @classmethod
    def from_mapping(cls, data, t_N, source=None):
        data = dict(data or {"type": "none"})
        kind = data.get("type", "none")
        if kind not in DISTURBANCE_TYPES:
            raise ParameterError(f"disturbance.type {kind!r} (in {source}) unknown; "
                                 f"valid: {', '.join(DISTURBANCE_TYPES)}")
        reject_unknown(data, _KEYS, source, section="disturbance")
        default_amp = (1.5, 0.5) if kind == "paper" else (0.0, 0.0)
        return cls(kind=kind, amplitude=tuple(data.get("amplitude", default_amp)),
                   t_N=data.get("t_N", t_N), start=data.get("start", 0.0),
                   frequency=data.get("frequency", 1.0), phase=data.get("phase", 0.0))

    @property
    def active(self):
        return self.kind != "none" and any(self.amplitude)

    def __call__(self, t):
        ax, az = self.amplitude
        if self.kind == "paper":
            w = math.sin(1.1 * math.pi * math.sin(math.pi * t / self.t_N) + 1.0)
        elif self.kind == "step":
            w = 1.0 if t >= self.start else 0.0
        elif self.kind == "sine":
            w = math.sin(2.0 * math.pi * self.frequency * t + self.phase)
        else:
            return 0.0, 0.0
        return ax * w, az * w

    def as_dict(self):
        return {"type": self.kind, "amplitude": list(self.amplitude), "t_N": self.t_N,
                "start": self.start, "frequency": self.frequency, "phase": self.phase}
