"""The control law (IV.1) as a discrete-time stepper with explicit state (control.base).

At each control instant t_n the stepper maps (t_n, measured state, ReferenceSample) to

    u = u-bar + u^,  u-bar = -F x,  u^ = H^l (C x^ - y)              (IV.1), (IV.5), (IV.7)
    F_total = F-bar + u[0],  Tq_total = Tq-bar + u[1]

and advances the Beard-Jones filter state x^ over one control period, discretized
exactly with y held (zero-order hold): x^ <- Phi x^ + Gamma y. The command's parts are
``trim`` (F-bar, Tq-bar), ``feedback`` (-F x) and ``rejection`` (u^); its phase is
``track``. The open-loop trim law (control.trim) is the same step with u = 0.

The step is the kernel ``control_step`` (swqa_core.jit) of a ``LAW`` record (the design's
matrices) and a ``LAW_STATE`` (x^, the frame angle of the last step), with the
reference's REFERENCE columns: the controller node's ``law.step`` and the compiled closed
loop of ``simulate`` and of a campaign (swqa_core.sim.closed_loop) all run it. The
matrix products are summed term by term in a fixed order (``dot``), the same in every
caller.
"""

import math
from typing import NamedTuple

import numpy as np

from ..errors import ParameterError
from ..design.beard_jones import FRAME_SWITCH_POLICIES
from ..design.linear_model import output_matrix
from ..jit import kernel
from ..model.dynamics import wrap_angle
from .base import Command, Controller

__all__ = ["ControlLaw", "control_law", "LQCommand", "LQDetails", "ControlOutput", "incremental_state",
           "FRAME_SWITCH_POLICIES", "LAW", "LAW_STATE", "REFERENCE", "COMMAND",
           "OPEN_LOOP", "LQ", "control_step", "dot", "reference_row", "command_of"]

OPEN_LOOP, LQ = 0, 1                # LAW["kind"]: the trim law (u = 0), or (IV.1)

# A compiled law: its kind, the Beard-Jones filter on, the frame switch ``rotate``, and
# F (2, 6) of (IV.5), Phi (6, 6) and Gamma (6, 2) of the discretized filter, H^l (2, 2)
# and C (2, 6) of (IV.7).
LAW = np.dtype([("kind", np.int64), ("filtered", np.bool_), ("rotate", np.bool_),
                ("gain", float, (2, 6)), ("phi", float, (6, 6)), ("gamma", float, (6, 2)),
                ("h_left", float, (2, 2)), ("output", float, (2, 6))])
# Its state: x^ (6,), the frame angle Theta-bar_k [rad] of the last step (``framed``:
# there was one).
LAW_STATE = np.dtype([("filter_state", float, (6,)), ("frame_angle", float),
                      ("framed", np.bool_)])
# The ReferenceSample fields a law reads, in the order of a reference row.
REFERENCE = ("X", "Z", "X_dot", "Z_dot", "theta", "theta_rate", "frame_angle", "thrust",
             "moment")
_X, _Z, _XD, _ZD, _TH, _THR, _FRAME, _THRUST, _MOMENT = range(len(REFERENCE))
# What a step writes: the command (F, Tq) and the LQ law's feedback -F x (2), rejection
# u^ (2), x (6) and the x^ it used (6).
COMMAND = (("thrust", 1), ("moment", 1), ("feedback", 2), ("rejection", 2), ("x", 6),
           ("filter_state", 6))
COMMAND_SIZE = 18


@kernel
def dot(a, i, x):
    """Row i of A times x: sum_k A[i, k] x[k], term by term, k = 0..n-1 (every product
    A x of the laws is summed in this order, by every caller)."""
    acc = a[i, 0] * x[0]
    for k in range(1, a.shape[1]):
        acc = acc + a[i, k] * x[k]
    return acc


@kernel
def incremental(state, ref, out):
    """x (6,) of (III.13) into ``out``: the errors of ``state`` (6,) from the reference
    row ``ref`` (REFERENCE) rotated into the frame Theta-bar_k; the theta error wrapped
    to (-pi, pi]."""
    c, s = math.cos(ref[_FRAME]), math.sin(ref[_FRAME])
    ex, ez = state[0] - ref[_X], state[1] - ref[_Z]
    evx, evz = state[2] - ref[_XD], state[3] - ref[_ZD]
    out[0] = c * ex - s * ez
    out[1] = c * evx - s * evz
    out[2] = s * ex + c * ez
    out[3] = s * evx + c * evz
    out[4] = wrap_angle(state[4] - ref[_TH])
    out[5] = state[5] - ref[_THR]


@kernel
def control_step(law, state, measured, ref, out):
    """One step of the LAW record ``law`` from its LAW_STATE ``state`` (updated) for the
    ``measured`` state (6,) against the reference row ``ref`` (REFERENCE): the COMMAND
    values into ``out`` (18,).

    The open-loop law answers (F-bar, Tq-bar). The LQ law, when Theta-bar_k switched
    since the last step and the frame switch is ``rotate``, first rotates the x^/z^
    pairs of x^ into the new frame; then u = -F x + u^ (module docstring).
    """
    if law["kind"] == OPEN_LOOP:
        out[0], out[1] = ref[_THRUST], ref[_MOMENT]
        for j in range(2, COMMAND_SIZE):
            out[j] = 0.0
        return
    xhat = state["filter_state"]
    frame = ref[_FRAME]
    if state["framed"] and frame != state["frame_angle"] and law["rotate"]:
        delta = frame - state["frame_angle"]
        c, s = math.cos(delta), math.sin(delta)
        for i, j in ((0, 2), (1, 3)):
            a, b = xhat[i], xhat[j]
            xhat[i], xhat[j] = c * a - s * b, s * a + c * b
    state["frame_angle"] = frame
    state["framed"] = True
    x = out[6:12]
    incremental(measured, ref, x)
    gain = law["gain"]
    for i in range(2):            # rows by a loop index: one compiled dot, not one per row
        out[2 + i] = -dot(gain, i, x)
    used = out[12:18]
    for j in range(6):
        used[j] = xhat[j]
    if law["filtered"]:
        y = (x[0], x[2])
        c = law["output"]
        for i in range(2):
            out[4 + i] = dot(c, i, used) - y[i]        # C x^ - y
        h_left = law["h_left"]
        e = (out[4], out[5])
        for i in range(2):
            out[4 + i] = dot(h_left, i, e)             # u^ = H^l (C x^ - y)
        phi, gamma = law["phi"], law["gamma"]
        for j in range(6):
            xhat[j] = dot(phi, j, used) + dot(gamma, j, y)
    else:
        out[4], out[5] = 0.0, 0.0
    out[0] = ref[_THRUST] + (out[2] + out[4])
    out[1] = ref[_MOMENT] + (out[3] + out[5])


@kernel
def _control_step(laws, states, measured, ref, out):
    control_step(laws[0], states[0], measured, ref, out)


@kernel
def _incremental(state, ref, out):
    incremental(state, ref, out)


_kernel_loaded = False


def load_kernel(record):
    """Once per process: one step of a law of the LAW ``record`` (1,) on scratch
    arrays, so that ``control_step`` is loaded (or compiled) when a law is built, not at
    its first step in a flight (a real-time controller would answer late)."""
    global _kernel_loaded
    if not _kernel_loaded:
        _kernel_loaded = True
        _control_step(record.copy(), np.zeros(1, dtype=LAW_STATE), np.zeros(6),
                      np.zeros(len(REFERENCE)), np.empty(COMMAND_SIZE))


def reference_row(ref):
    """The REFERENCE values of a ReferenceSample, a (9,) float array."""
    return np.array([ref.X, ref.Z, ref.X_dot, ref.Z_dot, ref.theta, ref.theta_rate,
                     ref.frame_angle, ref.thrust, ref.moment], dtype=float)


def incremental_state(state, ref):
    """x (6,) of (III.13): errors from ``ref`` (a ReferenceSample) rotated into the frame
    ``ref.frame_angle`` (the kernel ``incremental``).

    ``state`` = (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt); theta error wrapped to (-pi, pi].
    """
    out = np.empty(6)
    _incremental(np.asarray(state, dtype=float), reference_row(ref), out)
    return out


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


def command_of(values, ref, kind):
    """The Command of the COMMAND ``values`` (18,) of one step of a law of ``kind``
    (OPEN_LOOP: a trim Command; LQ: an LQCommand) against ReferenceSample ``ref``."""
    v = values.tolist() if isinstance(values, np.ndarray) else list(values)
    if kind == OPEN_LOOP:
        return Command(v[0], v[1], (("trim", ref.thrust, ref.moment),), "open_loop")
    feedback, rejection = np.array(v[2:4]), np.array(v[4:6])
    return LQCommand(v[0], v[1],
                     (("trim", ref.thrust, ref.moment), ("feedback", v[2], v[3]),
                      ("rejection", v[4], v[5])),
                     "track", LQDetails(np.array(v[6:12]), np.array(v[12:18]), ref.interval,
                                        feedback, rejection))


def control_law(design, control_period):
    """A fresh ControlLaw stepper (filter state zero) flying ``design`` (a
    design.controller_design.ControllerDesign) at ``control_period`` [s]. The filter's
    discretization at that period is computed once per design: the law built first is
    kept in the design and copied."""
    laws = design.laws
    if control_period not in laws:
        laws[control_period] = ControlLaw(
            design.gain, control_period,
            design.bj_filter if design.filter_config.enabled else None,
            design.filter_config.frame_switch)
    return laws[control_period].copy()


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

    ``record`` (1,) LAW and ``state`` (1,) LAW_STATE are what ``control_step`` takes.
    """

    def __init__(self, gain, control_period, bj_filter=None, frame_switch="keep"):
        if not (control_period > 0.0 and math.isfinite(control_period)):
            raise ParameterError(f"control_period must be positive, got {control_period!r}")
        if frame_switch not in FRAME_SWITCH_POLICIES:
            raise ParameterError(f"filter frame_switch {frame_switch!r} unknown; valid: "
                                 f"{', '.join(FRAME_SWITCH_POLICIES)}")
        gain = np.array(gain, dtype=float)
        if gain.shape != (2, 6):
            raise ParameterError(f"gain F must be (2, 6), got {gain.shape}")
        self.control_period = float(control_period)
        self.bj_filter = bj_filter
        self.frame_switch = frame_switch
        self.record = np.zeros(1, dtype=LAW)
        law = self.record[0]
        law["kind"] = LQ
        law["rotate"] = frame_switch == "rotate"
        law["gain"] = gain
        law["output"] = output_matrix()
        if bj_filter is not None:
            n = 6
            aug = np.zeros((n + 2, n + 2))
            aug[:n, :n] = bj_filter.a_y
            aug[:n, n:] = bj_filter.b_y
            from scipy.linalg import expm   # here, not at import: nodes that never filter
            disc = expm(aug * self.control_period)
            law["filtered"] = True
            law["phi"] = disc[:n, :n]
            law["gamma"] = disc[:n, n:]
            law["h_left"] = bj_filter.h_left
        self.state = np.zeros(1, dtype=LAW_STATE)
        self._out = np.empty(COMMAND_SIZE)
        load_kernel(self.record)

    @property
    def gain(self):
        """F (2, 6) of (IV.5) (a view of the record: setting it changes the law)."""
        return self.record[0]["gain"]

    @gain.setter
    def gain(self, value):
        self.record[0]["gain"] = np.asarray(value, dtype=float)

    @property
    def filter_state(self):
        """x^ (6,) of the Beard-Jones filter."""
        return self.state[0]["filter_state"].copy()

    @property
    def frame_angle(self):
        """Theta-bar_k [rad] of the last step; None before the first."""
        s = self.state[0]
        return float(s["frame_angle"]) if s["framed"] else None

    def reset(self):
        """Filter state x^ = 0, no interval seen yet."""
        self.state[0] = np.zeros((), dtype=LAW_STATE)

    def copy(self):
        """A reset law of the same design (its own record: changing one's gain leaves
        the other's)."""
        out = object.__new__(ControlLaw)
        out.__dict__.update(self.__dict__)
        out.record = self.record.copy()
        out.state = np.zeros(1, dtype=LAW_STATE)
        out._out = np.empty(COMMAND_SIZE)
        return out

    def step(self, t, state, ref):
        """LQCommand for the measured ``state`` at time ``t`` [s] against ReferenceSample
        ``ref``."""
        _control_step(self.record, self.state, np.asarray(state, dtype=float),
                      reference_row(ref), self._out)
        return command_of(self._out, ref, LQ)
