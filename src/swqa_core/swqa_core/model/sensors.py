"""Sensors: what the controller reads instead of the true state. The ``sensors`` section.

At control tick n, for the plant state s = (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt):

    measured_n = s_{n-d} + b + sigma * e_n,   e_n ~ N(0, I_6) independent over n

d = ``delay_ticks`` control periods (s_{n-d} is the initial state s_0 while n < d), b the
``bias`` and sigma the ``noise`` (standard deviations), per channel. Units of the six
channels: m, m, m/s, m/s, rad, rad/s. The noise is drawn from the scenario's ``sensors``
stream (swqa_core.model.noise), one row of six per tick whenever any sigma is nonzero.
With the defaults (no noise, no bias, no delay) the measured state IS the true one. The
formula is the kernel ``measure`` (swqa_core.jit) of a ``SENSORS`` record, the delay
line (d + 1, 6) and the tick.
"""

from dataclasses import dataclass

import numpy as np

from ..jit import kernel
from ..schema import param
from .noise import BlockNormals, random_stream

__all__ = ["SensorConfig", "Sensors", "CHANNELS", "SENSORS", "measure"]

# The sensors of one flight: ideal (the true state), noisy (any sigma > 0), the standard
# deviations and biases of the six channels, the delay d [ticks].
SENSORS = np.dtype([("ideal", np.bool_), ("noisy", np.bool_), ("sigma", float, (6,)),
                    ("bias", float, (6,)), ("delay", np.int64)])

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


@kernel
def measure(sensors, line, n, true_state, normals, out):
    """The measured state of tick ``n`` into ``out`` (6,) from the true state
    ``true_state`` (6,): s_{n-d} + b + sigma e_n with the normals ``normals`` (6,; unused
    unless noisy). ``line`` (d + 1, 6) is the delay line, holding the initial state
    until tick d: tick n's state is stored in row n mod (d + 1), tick n - d's read from
    row (n + 1) mod (d + 1)."""
    if sensors["ideal"]:
        for j in range(6):
            out[j] = true_state[j]
        return
    size = line.shape[0]
    row = n % size
    for j in range(6):
        line[row, j] = true_state[j]
    delayed = line[(n + 1) % size]
    bias, sigma = sensors["bias"], sensors["sigma"]
    if not sensors["noisy"]:
        for j in range(6):
            out[j] = delayed[j] + bias[j]
        return
    for j in range(6):
        out[j] = delayed[j] + bias[j] + sigma[j] * normals[j]


@kernel
def _measure(sensors, line, n, true_state, normals, out):
    measure(sensors[0], line, n, true_state, normals, out)


class Sensors:
    """The sensors of one flight, with explicit state (the delay line, the noise stream,
    the next tick).

    Parameters
    ----------
    config : SensorConfig.
    initial_state : 6-tuple, the plant state at tick 0 (what a delay shows first).
    seed : int, the scenario's ``simulation.seed``.

    ``record`` (1,) SENSORS, ``line`` (d + 1, 6) and ``tick`` are what the kernel takes
    and keeps; ``normals`` hands out the noise stream's values (None when noiseless).
    """

    def __init__(self, config, initial_state, seed):
        self.config = config
        self._ideal = config.ideal
        sigma = tuple(float(v) for v in config.noise)
        self.record = np.array([(config.ideal, any(sigma), sigma,
                                 tuple(float(v) for v in config.bias),
                                 config.delay_ticks)], dtype=SENSORS)
        self.normals = (BlockNormals(random_stream(seed, "sensors")) if any(sigma) else None)
        self.line = np.empty((config.delay_ticks + 1, 6))
        self.line[:] = initial_state
        self.tick = 0
        self._out = np.empty(6)

    def measure(self, n, true_state):
        """The measured 6-tuple at tick ``n`` of the true 6-tuple ``true_state``; called
        once per tick, n = 0, 1, 2, ... in order (ValueError otherwise)."""
        if n != self.tick:
            raise ValueError(f"sensors: tick {n} measured, expected tick {self.tick}")
        self.tick = n + 1
        if self._ideal:
            return true_state
        normals = self.normals.take_array(6) if self.normals is not None else _NO_NORMALS
        _measure(self.record, self.line, n, np.asarray(true_state, dtype=float), normals,
                 self._out)
        return tuple(self._out.tolist())


_NO_NORMALS = np.zeros(6)
