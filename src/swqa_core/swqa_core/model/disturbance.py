"""Disturbance accelerations d(t) = (dx, dz) [m/s^2] added to (II.1), earth axes Z down:
the ``disturbance`` section.

Profiles (``type``):
  none      d = 0
  paper     (V.6): d = amplitude * sin(1.1 pi sin(pi t / t_N) + 1)
  step      d = amplitude for t >= start
  sine      d = amplitude * sin(2 pi frequency t + phase)
A negative amplitude flips the sign (e.g. the sign-flipped (V.6)). Keys that a profile
does not use keep their defaults and are ignored. The formula is the kernel
``disturbance(record, t)`` of a ``DISTURBANCE`` record (swqa_core.jit): the amplitude
times the profile's shape w(t) (``disturbance_shape``), which depends on t and the
profile only, so flights that differ in the amplitude alone share it (``shape_row``
gives the shapes one control period's RK4 stages use).
"""

import math
from dataclasses import dataclass

import numpy as np

from ..jit import kernel
from ..schema import param

__all__ = ["DisturbanceConfig", "Disturbance", "DISTURBANCE_TYPES", "DISTURBANCE",
           "disturbance", "disturbance_shape", "shape_row", "shape_key"]

DISTURBANCE_TYPES = ("none", "paper", "step", "sine")
NONE, PAPER, STEP, SINE = 0, 1, 2, 3     # DISTURBANCE["type"]: the index in DISTURBANCE_TYPES

# A disturbance of one flight: the profile (NONE when it is inactive), the amplitude
# (dx, dz) [m/s^2], t_N [s], the step's start [s], the sine's frequency [Hz] and phase.
DISTURBANCE = np.dtype([("type", np.int64), ("amplitude", float, (2,)), ("t_N", float),
                        ("start", float), ("frequency", float), ("phase", float)])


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


@kernel
def disturbance_shape(record, t):
    """The shape w(t) [-] of the DISTURBANCE ``record``'s profile at ``t`` [s] (0 for
    none): d = amplitude w."""
    kind = record["type"]
    if kind == PAPER:
        return math.sin(1.1 * math.pi * math.sin(math.pi * t / record["t_N"]) + 1.0)
    if kind == STEP:
        return 1.0 if t >= record["start"] else 0.0
    if kind == SINE:
        return math.sin(2.0 * math.pi * record["frequency"] * t + record["phase"])
    return 0.0


@kernel
def disturbance(record, t):
    """(dx, dz) [m/s^2] at ``t`` [s] of the DISTURBANCE ``record`` (module docstring)."""
    if record["type"] == NONE:
        return 0.0, 0.0
    w = disturbance_shape(record, t)
    return record["amplitude"][0] * w, record["amplitude"][1] * w


@kernel
def shape_row(record, t, step, out):
    """The shapes w of the RK4 stages of one control period from ``t`` [s] into ``out``
    (1 + 2 count,) for ``count`` steps of ``step`` [s]: w(t), then for each step i,
    at t_i + step/2 and t_i + step with t_i = t + i step (the end of a step is the
    start of the next)."""
    half = 0.5 * step
    out[0] = disturbance_shape(record, t)
    for i in range((out.shape[0] - 1) // 2):
        ti = t + i * step
        out[1 + 2 * i] = disturbance_shape(record, ti + half)
        out[2 + 2 * i] = disturbance_shape(record, ti + step)


def shape_key(record):
    """What the shape of a DISTURBANCE record depends on (its profile's fields but the
    amplitude): flights with equal keys share their shapes."""
    r = record[0] if record.ndim else record
    return (int(r["type"]), float(r["t_N"]), float(r["start"]), float(r["frequency"]),
            float(r["phase"]))


@kernel
def _disturbance(records, t):
    return disturbance(records[0], t)


class Disturbance:
    """Callable d(t) -> (dx, dz) [m/s^2] of a DisturbanceConfig; ``record`` is its (1,)
    DISTURBANCE array (type NONE when it is inactive)."""

    def __init__(self, config=DisturbanceConfig()):
        self.config = config
        self.kind = config.type
        self.amplitude = config.amplitude
        c = config
        self.record = np.array([(
            DISTURBANCE_TYPES.index(c.type) if self.active else NONE,
            tuple(float(a) for a in c.amplitude), float(c.t_N), float(c.start),
            float(c.frequency), float(c.phase))], dtype=DISTURBANCE)

    @property
    def active(self):
        return self.kind != "none" and any(self.amplitude)

    def __call__(self, t):
        return _disturbance(self.record, float(t))
