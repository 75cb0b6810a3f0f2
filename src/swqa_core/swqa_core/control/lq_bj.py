"""The control law (IV.1) as a discrete-time stepper with explicit state (control.base).

At each control instant t_n the stepper maps (t_n, measured state, ReferenceSample) to

    u = u-bar + u^,  u-bar = -F x,  u^ = H^l (C x^ - y)              (IV.1), (IV.5), (IV.7)
    F_total = F-bar + u[0],  Tq_total = Tq-bar + u[1]

and advances the Beard-Jones filter state x^ over one control period, discretized
exactly with y held (zero-order hold). The command's parts are ``trim`` (F-bar, Tq-bar),
``feedback`` (-F x) and ``rejection`` (u^); its phase is ``track``. The same object runs
in the offline simulator and inside the controller node; stacked (swqa_core.batch), it
steps F flights of one design at once (states (6, F)).
"""

import math
from typing import NamedTuple

import numpy as np

from ..batch import SCALAR, wrap_angle
from ..errors import ParameterError
from ..design.linear_model import output_matrix
from .base import Command, Controller

__all__ = ["ControlLaw", "LQCommand", "LQDetails", "ControlOutput", "incremental_state",
           "FRAME_SWITCH_POLICIES"]

FRAME_SWITCH_POLICIES = ("keep", "rotate")


def incremental_state(state, ref, xp=SCALAR):
    """x (6,) of (III.13): errors from ``ref`` rotated into the frame ``ref.frame_angle``.

    ``state`` = (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt); theta error wrapped to (-pi, pi].
    With ``xp`` ARRAY the components may be (F,) arrays: x is (6, F).
    """
    c, s = xp.cos(ref.frame_angle), xp.sin(ref.frame_angle)
    ex, ez = state[0] - ref.X, state[1] - ref.Z
    evx, evz = state[2] - ref.X_dot, state[3] - ref.Z_dot
    return xp.vector([c * ex - s * ez, c * evx - s * evz, s * ex + c * ez, s * evx + c * evz,
                      wrap_angle(state[4] - ref.theta, xp), state[5] - ref.theta_rate])


class LQDetails(NamedTuple):
    """Diagnostics of one LQ command; arrays are (2,) [f [N], tau_q [N m]] or (6,)."""

    x: np.ndarray             # (6,) incremental state (III.13)
    filter_state: np.ndarray  # (6,) x^ used for this command
    interval: int             # k: t in (t_k, t_k+1]
    feedback: np.ndarray      # (2,) -F x
    rejection: np.ndarray     # (2,) u^ of the Beard-Jones filter (zeros when disabled)


class LQCommand(Command):
    """A Command of the LQ law; its diagnostics are also attributes, as the controller
    node and the recorder read them: ``trim`` (F-bar [N], Tq-bar [N m]), ``feedback`` and
    ``rejection`` ((2,) arrays), ``x`` (6,), ``filter_state`` (6,), ``interval``."""

    @property
    def trim(self):
        return self.parts[0][1:]

    @property
    def feedback(self):
        return self.details.feedback

    @property
    def rejection(self):
        return self.details.rejection

    @property
    def x(self):
        return self.details.x

    @property
    def filter_state(self):
        return self.details.filter_state

    @property
    def interval(self):
        return self.details.interval


ControlOutput = LQCommand    # the name of the LQ command before control.base


class ControlLaw(Controller):
    """State feedback plus optional Beard-Jones filter, stepped at a fixed period.

    Parameters
    ----------
    gain : (2, 6) array_like, F of (IV.5).
    control_period : float, s.
    bj_filter : BeardJonesFilter or None.
    frame_switch : ``keep`` (the filter state is kept as it is when Theta-bar_k switches,
        the paper's literal reading) or ``rotate`` (its x^/z^ pairs are rotated into the new
        frame).
    """

    xp = SCALAR

    def __init__(self, gain, control_period, bj_filter=None, frame_switch="keep"):
        if not (control_period > 0.0 and math.isfinite(control_period)):
            raise ParameterError(f"control_period must be positive, got {control_period!r}")
        if frame_switch not in FRAME_SWITCH_POLICIES:
            raise ParameterError(f"filter frame_switch {frame_switch!r} unknown; valid: "
                                 f"{', '.join(FRAME_SWITCH_POLICIES)}")
        self.gain = np.array(gain, dtype=float)
        if self.gain.shape != (2, 6):
            raise ParameterError(f"gain F must be (2, 6), got {self.gain.shape}")
        self.control_period = float(control_period)
        self.bj_filter = bj_filter
        self.frame_switch = frame_switch
        self._c = output_matrix()
        if bj_filter is not None:
            n = 6
            aug = np.zeros((n + 2, n + 2))
            aug[:n, :n] = bj_filter.a_y
            aug[:n, n:] = bj_filter.b_y
            from scipy.linalg import expm   # here, not at import: start-up of nodes that never filter
            disc = expm(aug * self.control_period)
            self._phi = disc[:n, :n]
            self._gamma = disc[:n, n:]
            self._h_left = bj_filter.h_left
        self.reset()

    def reset(self):
        """Filter state x^ = 0, no interval seen yet."""
        self.filter_state = np.zeros(6)
        self.frame_angle = None

    def step(self, t, state, ref):
        """LQCommand for the measured ``state`` at time ``t`` [s] against ReferenceSample
        ``ref``."""
        xp = self.xp
        if self.frame_angle is not None and xp.any(ref.frame_angle != self.frame_angle):
            self._on_frame_switch(ref.frame_angle - self.frame_angle)
        self.frame_angle = ref.frame_angle
        matvec = xp.matvec
        x = incremental_state(state, ref, xp)
        feedback = -matvec(self.gain, x)
        xhat = self.filter_state
        if self.bj_filter is not None:
            y = x[[0, 2]]
            rejection = matvec(self._h_left, matvec(self._c, xhat) - y)
            self.filter_state = matvec(self._phi, xhat) + matvec(self._gamma, y)
        else:
            rejection = np.zeros_like(feedback)
        u_thrust, u_moment = xp.unpack(feedback + rejection)
        fb_thrust, fb_moment = xp.unpack(feedback)
        rej_thrust, rej_moment = xp.unpack(rejection)
        return LQCommand(ref.thrust + u_thrust, ref.moment + u_moment,
                         (("trim", ref.thrust, ref.moment),
                          ("feedback", fb_thrust, fb_moment),
                          ("rejection", rej_thrust, rej_moment)),
                         "track", LQDetails(x, xhat, ref.interval, feedback, rejection))

    def _on_frame_switch(self, delta):
        """Theta-bar_k switched by ``delta`` [rad] (zero for the flights of a stack whose
        frame did not switch: their rotation is the identity)."""
        if self.frame_switch != "rotate":
            return
        c, s = self.xp.cos(delta), self.xp.sin(delta)
        # New frame = old frame rotated by delta: p_new = R(delta) applied in frame space.
        xs = self.filter_state.copy()
        for i, j in ((0, 2), (1, 3)):
            xs[i], xs[j] = c * self.filter_state[i] - s * self.filter_state[j], \
                s * self.filter_state[i] + c * self.filter_state[j]
        self.filter_state = xs
