"""A whole flight: hover, the take-off (V.1), cruise, the back-transition, hover.

``path.kind: mission`` flies one path after the other on one clock: the take-off over
[0, t_N] (``path.t_N``, ``path.partition_exponent``), level flight at V_N for
``path.cruise_time`` (the take-off's reference held, as after every take-off), then the
back-transition over ``path.back_time`` with its own partition
(``path.back_partition_exponent``) to (V_h, gamma_end), held after. ``MissionPath`` is a
ReferencePath whose sample at t is the take-off's up to the switch at t_S = t_N +
cruise_time, then the back-transition's at t - t_S, moved to where the take-off left the
aircraft; the back-transition's intervals are numbered N..2N-1.

The switch is bumpless: both phases are trimmed level flight at V_N there with zero rates
(the same alpha-bar, F-bar, Theta-bar, position and velocity); Tq-bar moves by I_y
d2Gamma-bar/dt2 of the back-transition's start, and the frame from the take-off's last,
Theta-bar(t_N-1), to the back-transition's first, Theta-bar(0) of level flight. The design
switches with the path: each phase is checked against (IV.4) on its own intervals
(``phases``); both design A-bar on the same level flight at V_N, so the gain and the
filter are the same in both.
"""

import dataclasses

from .reference import ReferencePath

__all__ = ["MissionPath"]


class MissionPath(ReferencePath):
    """The take-off, cruise and back-transition of a PathConfig of kind ``mission``."""

    def __init__(self, model, config):
        self.model = model
        self.config = config
        self.takeoff = ReferencePath(model, dataclasses.replace(config, kind="takeoff"))
        self.back_transition = ReferencePath(model, dataclasses.replace(
            config, kind="back_transition", t_N=config.back_time,
            partition_exponent=config.back_partition_exponent))
        self.switch = config.t_N + config.cruise_time        # [s] t_S
        self.end = self.switch + config.back_time            # [s] hover from here
        self.phases = (self.takeoff, self.back_transition)
        n = config.N
        self.partition = list(self.takeoff.partition) + [
            self.switch + t for t in self.back_transition.partition]
        self._frame_angles = ([self.takeoff.frame_angle(k) for k in range(n + 1)]
                              + [self.back_transition.frame_angle(k) for k in range(n + 1)])
        self._offset = None
        self._ticks = {}

    def _start(self):
        """(X, Z) [m] of the take-off's reference at the switch."""
        if self._offset is None:
            self._offset = self.takeoff.position(self.switch)
        return self._offset

    def phase(self, t):
        """0 (take-off and cruise) up to the switch, 1 (back-transition) after it."""
        return 0 if t <= self.switch else 1

    def shape(self, t, hold=True):
        if t <= self.switch:
            return self.takeoff.shape(t, hold)
        return self.back_transition.shape(t - self.switch, hold)

    def position(self, t):
        if t <= self.switch:
            return self.takeoff.position(t)
        x0, z0 = self._start()
        x, z = self.back_transition.position(t - self.switch)
        return x0 + x, z0 + z

    def interval(self, t):
        if t <= self.switch:
            return self.takeoff.interval(t)
        return self.config.N + self.back_transition.interval(t - self.switch)

    def sample(self, t):
        if t <= self.switch:
            return self.takeoff.sample(t)
        ref = self.back_transition.sample(t - self.switch)
        x0, z0 = self._start()
        return dataclasses.replace(ref, t=t, X=x0 + ref.X, Z=z0 + ref.Z,
                                   interval=self.config.N + ref.interval)
