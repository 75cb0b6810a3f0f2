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
already flying at t = 0. Stacked (swqa_core.batch), an ActuatorDynamics is the actuators
of F flights.
"""

import math
from dataclasses import dataclass

from ..batch import SCALAR
from ..schema import ConstraintError, param

__all__ = ["ActuatorConfig", "ActuatorDynamics", "rate_limit"]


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

    def apply(self, thrust, moment, xp=SCALAR):
        """(thrust, moment, clipped): the command after the limits (step 1), and whether
        they clipped it."""
        t = xp.minimum(xp.maximum(thrust, self.thrust_min), self.thrust_max)
        m = xp.minimum(xp.maximum(moment, -self.moment_max), self.moment_max)
        return t, m, (t != thrust) | (m != moment)


def rate_limit(value, previous, max_step, xp=SCALAR):
    """``value`` moved at most ``max_step`` (>= 0) from ``previous``."""
    return xp.minimum(xp.maximum(value, previous - max_step), previous + max_step)


class ActuatorDynamics:
    """The actuators of one flight, with explicit state: the held command of the previous
    period and the actual (F_a, Tq_a).

    Each period: ``hold(F, Tq)`` (steps 1-2), then ``lag_start()`` gives the lag state to
    integrate with ``lag_rates`` = (1/tau_F, 1/tau_q) (or None when no lag is on), then
    ``settle(actual)`` stores the actual values at the end of the period.
    """

    xp = SCALAR

    def __init__(self, config, period):
        self.config = config
        self.lagged = config.lagged
        self.period = float(period)
        self._max_step = (config.thrust_rate_max * self.period,
                          config.moment_rate_max * self.period)
        self._rated = not (math.isinf(self._max_step[0]) and math.isinf(self._max_step[1]))
        # RK4 coefficients of the lags: 1/tau, 0 for an instantaneous channel.
        self.lag_rates = (1.0 / config.tau_thrust if config.tau_thrust > 0.0 else 0.0,
                          1.0 / config.tau_moment if config.tau_moment > 0.0 else 0.0)
        self._lag_on = (config.tau_thrust > 0.0, config.tau_moment > 0.0)   # per channel
        self.held = None        # (F_h, Tq_h) of the last period
        self.actual = None      # (F_a, Tq_a) at the end of the last period

    def hold(self, thrust, moment):
        """The command (thrust [N], moment [N m]) asked for this period through steps 1-2:
        (F_h, Tq_h, thrust clipped, moment clipped, thrust rate-limited, moment
        rate-limited)."""
        xp = self.xp
        f_c, m_c, _ = self.config.apply(thrust, moment, xp)
        f_h, m_h = f_c, m_c
        if self.held is None:
            self.actual = (f_c, m_c)          # steady state at the first command
        elif self._rated:
            f_h = rate_limit(f_c, self.held[0], self._max_step[0], xp)
            m_h = rate_limit(m_c, self.held[1], self._max_step[1], xp)
        self.held = (f_h, m_h)
        return f_h, m_h, f_c != thrust, m_c != moment, f_h != f_c, m_h != m_c

    def lag_start(self):
        """(F_a, Tq_a) [N, N m], the lag state to integrate over this period with the rates
        ``lag_rates``, or None when no lag is on. An instantaneous channel (rate 0) starts
        at its held value."""
        if not self.lagged:
            return None
        thrust_lag, moment_lag = self._lag_on
        return (self.actual[0] if thrust_lag else self.held[0],
                self.actual[1] if moment_lag else self.held[1])

    def settle(self, actual):
        """Store the actual (F_a, Tq_a) at the end of the period (the held command when no
        lag is on)."""
        self.actual = tuple(actual) if actual is not None else self.held
