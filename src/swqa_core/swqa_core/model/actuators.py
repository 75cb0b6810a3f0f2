"""Actuators: the ``actuators`` section. Every default is the paper's ideal actuator.

Over each control period of length T the plant holds one command (zero-order hold):

  1. limits:  F_c = clip(F, F_min, F_max),  Tq_c = clip(Tq, -Tq_max, Tq_max)
  2. rate:    F_h = clip(F_c, F_h,prev - r_F T, F_h,prev + r_F T), the same for Tq with r_q
              (F_h,prev: the command held over the previous period)
  3. lag:     dF_a/dt = (F_h - F_a) / tau_F,  dTq_a/dt = (Tq_h - Tq_a) / tau_q

The actual thrust F_a and moment Tq_a are what the rigid body feels; their lag states are
integrated in the same RK4 as the body (``rk4_hold``). tau = 0 means F_a = F_h at once;
infinite bounds and rates mean no limit. The actuators start in steady state at the first
held command (no rate limit and no lag transient in the first period): the aircraft is
already flying at t = 0. Steps 1-2 are the kernels ``limit``, ``rate_limit`` and
``hold`` (swqa_core.jit) of an ``ACTUATORS`` record and an ``ACTUATOR_STATE``; step 3 is
integrated by ``rk4_period``.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..jit import kernel
from ..schema import ConstraintError, param

__all__ = ["ActuatorConfig", "ActuatorDynamics", "ACTUATORS", "ACTUATOR_STATE", "limit",
           "rate_limit", "hold"]

# The actuators of one flight: the limits [N, N m], the largest change per period of the
# held (F, Tq) (``rated``: either finite), the lag rates (1/tau_F, 1/tau_q) [1/s] (0 for
# an instantaneous channel), which channels lag and whether any does.
ACTUATORS = np.dtype([("thrust_min", float), ("thrust_max", float), ("moment_max", float),
                      ("max_step", float, (2,)), ("rated", np.bool_),
                      ("lag_rates", float, (2,)), ("thrust_lag", np.bool_),
                      ("moment_lag", np.bool_), ("lagged", np.bool_)])
# Their state: whether a command was held yet, the held (F_h, Tq_h) of the last period,
# the actual (F_a, Tq_a) at its end.
ACTUATOR_STATE = np.dtype([("holding", np.bool_), ("held", float, (2,)),
                           ("actual", float, (2,))])


@dataclass(frozen=True)
class ActuatorConfig:
    """Thrust in [thrust_min, thrust_max] [N], |Tq| <= moment_max [N m], rate limits and
    first-order lags."""

    thrust_min: float = param(-math.inf, "N", "lowest thrust; -.inf: no limit", finite=False)
    thrust_max: float = param(math.inf, "N", "highest thrust; .inf: no limit", finite=False)
    moment_max: float = param(math.inf, "N m", "largest |pitch moment|; .inf: no limit",
                              gt=0.0, finite=False)
    thrust_rate_max: float = param(math.inf, "N/s", "largest |change| of the held thrust, per "
                                   "second; .inf: no limit", gt=0.0, finite=False)
    moment_rate_max: float = param(math.inf, "N m/s", "largest |change| of the held moment, "
                                   "per second; .inf: no limit", gt=0.0, finite=False)
    tau_thrust: float = param(0.0, "s", "time constant of the thrust's first-order lag; 0: "
                              "instantaneous", ge=0.0)
    tau_moment: float = param(0.0, "s", "time constant of the moment's first-order lag; 0: "
                              "instantaneous", ge=0.0)

    def __post_init__(self):
        if not self.thrust_min < self.thrust_max:
            raise ConstraintError(
                f"actuators.thrust_min ({self.thrust_min:g}) must be below actuators.thrust_max"
                f" ({self.thrust_max:g})", ("actuators.thrust_min", "actuators.thrust_max"))

    @property
    def lagged(self):
        """True when a lag is on: the integrated state has 8 components, not 6."""
        return self.tau_thrust > 0.0 or self.tau_moment > 0.0

    @property
    def ideal(self):
        """True for the paper's actuator: no limit, no rate limit, no lag."""
        return (math.isinf(self.thrust_min) and math.isinf(self.thrust_max)
                and math.isinf(self.moment_max) and math.isinf(self.thrust_rate_max)
                and math.isinf(self.moment_rate_max) and not self.lagged)

    def apply(self, thrust, moment):
        """(thrust, moment, clipped): the command after the limits (step 1), and whether
        they clipped it (the kernel ``limit``)."""
        return _limit(self.thrust_min, self.thrust_max, self.moment_max, float(thrust),
                      float(moment))


@kernel
def _clip(value, low, high):
    """max(value, low), then min(., high), as Python's max and min choose (the first
    argument on a tie or a NaN)."""
    if low > value:
        value = low
    if high < value:
        value = high
    return value


@kernel
def _limit(thrust_min, thrust_max, moment_max, thrust, moment):
    t = _clip(thrust, thrust_min, thrust_max)
    m = _clip(moment, -moment_max, moment_max)
    return t, m, (t != thrust) or (m != moment)


@kernel
def limit(actuators, thrust, moment):
    """(F_c [N], Tq_c [N m], clipped): the command (thrust [N], moment [N m]) after the
    limits of the ACTUATORS record (step 1), and whether they clipped it."""
    return _limit(actuators["thrust_min"], actuators["thrust_max"], actuators["moment_max"],
                  thrust, moment)


@kernel
def rate_limit(value, previous, max_step):
    """``value`` moved at most ``max_step`` (>= 0) from ``previous``."""
    return _clip(value, previous - max_step, previous + max_step)


@kernel
def hold(actuators, state, thrust, moment):
    """Steps 1-2 for the command (thrust [N], moment [N m]) of this period: (F_h, Tq_h,
    thrust clipped, moment clipped, thrust rate-limited, moment rate-limited); ``state``
    (ACTUATOR_STATE) records the held command (and, at the first, the actual values:
    steady state)."""
    f_c, m_c, _ = limit(actuators, thrust, moment)
    f_h, m_h = f_c, m_c
    if not state["holding"]:
        state["actual"][0], state["actual"][1] = f_c, m_c     # steady state at the first
        state["holding"] = True
    elif actuators["rated"]:
        f_h = rate_limit(f_c, state["held"][0], actuators["max_step"][0])
        m_h = rate_limit(m_c, state["held"][1], actuators["max_step"][1])
    state["held"][0], state["held"][1] = f_h, m_h
    return f_h, m_h, f_c != thrust, m_c != moment, f_h != f_c, m_h != m_c


@kernel
def _hold(actuators, states, thrust, moment):
    return hold(actuators[0], states[0], thrust, moment)


class ActuatorDynamics:
    """The actuators of one flight, with explicit state: ``record`` (1,) ACTUATORS and
    ``state`` (1,) ACTUATOR_STATE, what the kernels take.

    Each period: ``hold(F, Tq)`` (steps 1-2), then ``lag_start()`` gives the lag state to
    integrate with ``lag_rates`` = (1/tau_F, 1/tau_q) (or None when no lag is on), then
    ``settle(actual)`` stores the actual values at the end of the period (the plant
    simulator does the three in one kernel).
    """

    def __init__(self, config, period):
        self.config = config
        self.lagged = config.lagged
        self.period = float(period)
        max_step = (config.thrust_rate_max * self.period, config.moment_rate_max * self.period)
        rated = not (math.isinf(max_step[0]) and math.isinf(max_step[1]))
        # RK4 coefficients of the lags: 1/tau, 0 for an instantaneous channel.
        self.lag_rates = (1.0 / config.tau_thrust if config.tau_thrust > 0.0 else 0.0,
                          1.0 / config.tau_moment if config.tau_moment > 0.0 else 0.0)
        lag_on = (config.tau_thrust > 0.0, config.tau_moment > 0.0)   # per channel
        self.record = np.array([(
            float(config.thrust_min), float(config.thrust_max), float(config.moment_max),
            max_step, rated, self.lag_rates, *lag_on, self.lagged)], dtype=ACTUATORS)
        self.state = np.zeros(1, dtype=ACTUATOR_STATE)

    @property
    def held(self):
        """(F_h, Tq_h) of the last period; None before the first."""
        s = self.state[0]
        return tuple(s["held"].tolist()) if s["holding"] else None

    @property
    def actual(self):
        """(F_a, Tq_a) at the end of the last period; None before the first."""
        s = self.state[0]
        return tuple(s["actual"].tolist()) if s["holding"] else None

    def hold(self, thrust, moment):
        """The command (thrust [N], moment [N m]) asked for this period through steps 1-2:
        (F_h, Tq_h, thrust clipped, moment clipped, thrust rate-limited, moment
        rate-limited)."""
        return _hold(self.record, self.state, float(thrust), float(moment))

    def lag_start(self):
        """(F_a, Tq_a) [N, N m], the lag state to integrate over this period with the rates
        ``lag_rates``, or None when no lag is on. An instantaneous channel (rate 0) starts
        at its held value."""
        if not self.lagged:
            return None
        s, a = self.state[0], self.record[0]
        return (float(s["actual"][0] if a["thrust_lag"] else s["held"][0]),
                float(s["actual"][1] if a["moment_lag"] else s["held"][1]))

    def settle(self, actual):
        """Store the actual (F_a, Tq_a) at the end of the period (the held command when no
        lag is on)."""
        s = self.state[0]
        s["actual"] = actual if actual is not None else s["held"]
