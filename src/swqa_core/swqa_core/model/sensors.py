"""Sensors: what the controller reads instead of the true state. The ``sensors`` section.

At control tick n, for the plant state s = (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt):

    measured_n = s_{n-d} + b + sigma * e_n,   e_n ~ N(0, I_6) independent over n

d = ``delay_ticks`` control periods (s_{n-d} is the initial state s_0 while n < d), b the
``bias`` and sigma the ``noise`` (standard deviations), per channel. Units of the six
channels: m, m, m/s, m/s, rad, rad/s. The noise is drawn from the scenario's ``sensors``
stream (swqa_core.model.noise), one row of six per tick whenever any sigma is nonzero.
With the defaults (no noise, no bias, no delay) the measured state IS the true one.
"""

from dataclasses import dataclass

from ..batch import SCALAR
from ..schema import param
from .noise import BlockNormals, random_stream

__all__ = ["SensorConfig", "Sensors", "CHANNELS"]

CHANNELS = ("X", "Z", "X_dot", "Z_dot", "theta", "theta_rate")
_UNITS = "m, m, m/s, m/s, rad, rad/s"


@dataclass(frozen=True)
class SensorConfig:
    """The ``sensors`` section: Gaussian noise, bias and delay of the measured state."""

    noise: tuple = param((0.0,) * 6, _UNITS, "standard deviation of the Gaussian noise of "
                         "[X, Z, dX/dt, dZ/dt, Theta, dTheta/dt]", length=6, ge=0.0)
    bias: tuple = param((0.0,) * 6, _UNITS, "constant bias of [X, Z, dX/dt, dZ/dt, Theta, "
                        "dTheta/dt]", length=6)
    delay_ticks: int = param(0, "ticks", "delay of the measurement, in control periods", ge=0)

    @property
    def ideal(self):
        """True when the controller reads the true state."""
        return not any(self.noise) and not any(self.bias) and self.delay_ticks == 0


class Sensors:
    """The sensors of one flight, with explicit state (the delay line, the noise stream,
    the next tick).

    Parameters
    ----------
    config : SensorConfig.
    initial_state : 6-tuple, the plant state at tick 0 (what a delay shows first).
    seed : int, the scenario's ``simulation.seed``.

    Stacked (swqa_core.batch), the sensors of F flights, each with its own noise stream.
    """

    xp = SCALAR

    def __init__(self, config, initial_state, seed):
        self.config = config
        self._ideal = config.ideal
        self._sigma = tuple(float(v) for v in config.noise)
        self._bias = tuple(float(v) for v in config.bias)
        self._normals = (BlockNormals(random_stream(seed, "sensors"))
                         if any(self._sigma) else None)
        self._line = [tuple(initial_state)] * (config.delay_ticks + 1)
        self._tick = 0

    def measure(self, n, true_state):
        """The measured 6-tuple at tick ``n`` of the true 6-tuple ``true_state``; called
        once per tick, n = 0, 1, 2, ... in order (ValueError otherwise)."""
        if n != self._tick:
            raise ValueError(f"sensors: tick {n} measured, expected tick {self._tick}")
        self._tick = n + 1
        if self._ideal:
            return true_state
        line = self._line
        size = len(line)
        line[n % size] = true_state
        delayed = line[(n + 1) % size]          # the state of tick n - d (or the initial)
        if self._normals is None:
            return tuple(s + b for s, b in zip(delayed, self._bias))
        noise = self._normals.take(6)
        return tuple(s + b + sigma * e
                     for s, b, sigma, e in zip(delayed, self._bias, self._sigma, noise))
