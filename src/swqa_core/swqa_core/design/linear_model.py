"""Piecewise-constant incremental model (III.10)-(III.14): A_qk and B.

Incremental state x = [x^, dx^/dt, z^, dz^/dt, theta, dtheta/dt] (6,), input
u = [f [N], tau_q [N m]] (2,), output y = [x^, z^] = C x, where (x^, z^) is the position
error rotated into the frame of (III.10):

    [x^; z^] = [[cos Th_k, -sin Th_k], [sin Th_k, cos Th_k]] [X - X-bar; Z - Z-bar].

Two design models (``DESIGN_MODELS``):

``jacobian``  the exact linearization of (II.1)-(II.2) about the reference at t_k, in
              the frame Th_k = Theta-bar(t_k).
``paper``     the paper's (V.2): the x^ and z^ rows of the exact linearization and the
              pitch row of Appendix A, read as a65 = P_a, a62 = P_v - a65 alpha-bar,
              a64 = a65 + P_v alpha-bar, with P_a = (M_a + c(h-h0) L_a)/I_y and
              P_v = (M_v + c(h-h0) L_v)/I_y (the printed formulas omit the 1/V-bar of
              d alpha/dz: see docs/reproduction.md).
"""

import math

import numpy as np

from ..errors import ParameterError
from ..schema import unknown_value

__all__ = ["DESIGN_MODELS", "input_matrix", "output_matrix", "linearize", "model_matrices"]

DESIGN_MODELS = ("paper", "jacobian")


def input_matrix(params):
    """B (6, 2) of (III.13): f acts on d2x^/dt2 with 1/m, tau_q on d2theta/dt2 with 1/I_y."""
    b = np.zeros((6, 2))
    b[1, 0] = 1.0 / params.mass
    b[5, 1] = 1.0 / params.inertia_y
    return b


def output_matrix():
    """C (2, 6): y = [x^, z^]."""
    c = np.zeros((2, 6))
    c[0, 0] = 1.0
    c[1, 2] = 1.0
    return c


def _rotation(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def linearize(model, ref, frame_angle, design_model="jacobian"):
    """A (6, 6) of the incremental dynamics about ReferenceSample ``ref`` in ``frame_angle``.

    The position columns are zero: the dynamics do not depend on position.
    """
    if design_model not in DESIGN_MODELS:
        raise ParameterError(unknown_value(f"design model {design_model!r}", DESIGN_MODELS))
    p = model.params
    m = p.mass
    speed, gamma, alpha, thrust = ref.speed, ref.gamma, ref.alpha, ref.thrust
    theta = gamma + alpha
    lift, drag, _ = model.forces(speed, alpha)
    (l_v, l_a), (d_v, d_a), (m_v, m_a) = model.force_derivatives(speed, alpha)
    cg, sg = math.cos(gamma), math.sin(gamma)
    wind = np.array([[cg, sg], [-sg, cg]])
    dwind = np.array([[-sg, cg], [-cg, -sg]])
    da_dv = -wind @ np.array([d_v, l_v]) / m
    da_dalpha = -wind @ np.array([d_a, l_a]) / m
    da_dgamma = -dwind @ np.array([drag, lift]) / m - da_dalpha   # alpha = Theta - Gamma
    da_dtheta = thrust / m * np.array([-math.sin(theta), -math.cos(theta)]) + da_dalpha
    dv_dvel = np.array([cg, -sg])
    dgamma_dvel = np.array([-sg, -cg]) / speed
    j_vel = np.outer(da_dv, dv_dvel) + np.outer(da_dgamma, dgamma_dvel)
    arm, iy = p.static_margin_arm, p.inertia_y
    p_v = (m_v + arm * l_v) / iy
    p_a = (m_a + arm * l_a) / iy
    rot = _rotation(frame_angle)
    a = np.zeros((6, 6))
    a[0, 1] = a[2, 3] = a[4, 5] = 1.0
    a[np.ix_([1, 3], [1, 3])] = rot @ j_vel @ rot.T
    a[[1, 3], 4] = rot @ da_dtheta
    if design_model == "jacobian":
        pitch_vel = p_v * dv_dvel - p_a * dgamma_dvel
        a[5, [1, 3]] = pitch_vel @ rot.T
        a[5, 4] = p_a
    else:
        a[5, 4] = p_a
        a[5, 1] = p_v - p_a * alpha
        a[5, 3] = p_a + p_v * alpha
    return a


def model_matrices(path, design_model):
    """[A_q0, ..., A_qN]: A at each t_k of the partition, in the frame Theta-bar(t_k)."""
    return [linearize(path.model, path.sample(tk), path.frame_angle(k), design_model)
            for k, tk in enumerate(path.partition)]
