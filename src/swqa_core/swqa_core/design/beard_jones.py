"""Beard-Jones disturbance-rejection filter (IV.7)-(IV.9) with Appendix C.

    dx^/dt = A_k x^ - K_o y + B u^,   u^ = H^l (C x^ - y)           (IV.7)
    A_k = A_F + K_o C,  A_F = A-bar - B F,  H = -C A_k^-1 B
    K_o = T (K-bar - K^)                                               (IV.8)

with K^ holding the coefficients of pi_ex(s) = (s + rho_x)^2 = s^2 + k11 s + k12 and
pi_ez(s) = (s + rho_z)^2 (s + r rho_z)^2 = s^4 + k21 s^3 + k22 s^2 + k23 s + k24, so that
eig(A_k) = {-rho_x (x2), -rho_z (x2), -r rho_z (x2)}. T and K-bar follow Appendix C, read
as in docs/reproduction.md (row 6 of T completed, a_c66^- read as a_c66^2).
"""

from dataclasses import dataclass

import numpy as np

from ..errors import DesignError
from .linear_model import output_matrix

# What becomes of the filter's state when the frame Theta-bar_k switches (docs/design.md):
# kept as it is (the paper's literal reading) or its x^/z^ pairs rotated into the new frame.
FRAME_SWITCH_POLICIES = ("keep", "rotate")

__all__ = ["BeardJonesGains", "BeardJonesFilter", "coefficients_from_poles",
           "design_beard_jones", "designed_poles", "GAIN_SOURCES"]

GAIN_SOURCES = ("derived", "printed")


@dataclass(frozen=True)
class BeardJonesGains:
    """k11, k12 of the x^ subsystem and k21..k24 of the z^-theta subsystem."""

    k11: float
    k12: float
    k21: float
    k22: float
    k23: float
    k24: float

    def as_dict(self):
        return dict(self.__dict__)


def coefficients_from_poles(rho_x, rho_z, r):
    """Exact coefficients of (s + rho_x)^2 and (s + rho_z)^2 (s + r rho_z)^2."""
    cx = np.poly([-rho_x, -rho_x])
    cz = np.poly([-rho_z, -rho_z, -r * rho_z, -r * rho_z])
    return BeardJonesGains(k11=cx[1], k12=cx[2], k21=cz[1], k22=cz[2], k23=cz[3], k24=cz[4])


@dataclass(frozen=True)
class BeardJonesFilter:
    """Designed filter: K_o (6, 2), A_k (6, 6), H^l (2, 2) and the continuous matrices of
    the filter as a system driven by y: dx^/dt = A_y x^ + B_y y, u^ = H^l (C x^ - y)."""

    gains: BeardJonesGains
    k_o: np.ndarray
    a_kappa: np.ndarray
    h_left: np.ndarray
    a_y: np.ndarray
    b_y: np.ndarray
    eigenvalues: np.ndarray


def _appendix_c(a_f):
    a = lambda i, j: a_f[i - 1, j - 1]  # noqa: E731  (1-based, as printed)
    a45 = a(4, 5)
    if abs(a45) < 1e-12:
        raise DesignError("Appendix C needs a_c45 != 0 (theta must act on d2z^/dt2)")
    s = (a(6, 6) ** 2 + a(6, 5)) / a45
    k_bar = np.array([
        [-a(2, 1), -a(2, 3) - a(2, 5) * s],
        [-a(2, 2), -a(2, 4) - a(2, 6) * s],
        [-a45 * a(6, 1), -a45 * a(6, 3)],
        [a(4, 2) * a(6, 5) - a45 * a(6, 2), a(4, 4) * a(6, 5) - a45 * a(6, 4)],
        [a(4, 2) * a(6, 6), a(4, 4) * a(6, 6) - a(6, 5)],
        [-a(4, 2), -a(4, 4) - a(6, 6)],
    ])
    t = np.array([
        [0, 1, 0, 0, 0, 0],
        [1, a(2, 2), 0, a(2, 6) / a45, a(2, 6) * a(6, 6) / a45, a(2, 4) + a(2, 6) * s],
        [0, 0, 0, 0, 0, 1],
        [0, a(4, 2), 0, 0, 1, a(4, 4) + a(6, 6)],
        [0, 0, 0, 1 / a45, a(6, 6) / a45, s],
        [0, a(6, 2), 1 / a45, a(6, 6) / a45, s,
         a(6, 4) + (a(6, 6) * (a(6, 6) ** 2 + a(6, 5)) + a(6, 5) * a(6, 6)) / a45],
    ], dtype=float)
    return t, k_bar


def design_beard_jones(abar, b, gain, gains, poles=None, tolerance=1e-6):
    """Design (IV.7)-(IV.9) for A_F = A-bar - B F and the coefficients ``gains``.

    With ``poles`` (the designed eigenvalues, e.g. from ``designed_poles``), eig(A_kappa)
    must match them to ``tolerance`` relative to the largest pole, else DesignError.
    """
    c = output_matrix()
    a_f = np.asarray(abar) - np.asarray(b) @ np.asarray(gain)
    t, k_bar = _appendix_c(a_f)
    g = gains
    k_hat = np.array([[g.k12, g.k11, 0, 0, 0, 0], [0, 0, g.k24, g.k23, g.k22, g.k21]]).T
    k_o = t @ (k_bar - k_hat)
    a_kappa = a_f + k_o @ c
    eig = np.linalg.eigvals(a_kappa)
    if eig.real.max() >= 0.0:
        raise DesignError(f"A_kappa is not Hurwitz: eigenvalues {np.sort_complex(eig)}")
    h = -c @ np.linalg.solve(a_kappa, b)
    h_left = np.linalg.solve(h.T @ h, h.T)
    a_y = a_kappa + b @ h_left @ c
    b_y = -(k_o + b @ h_left)
    eig = eig[np.lexsort((eig.imag, eig.real))]
    if poles is not None:
        target = np.sort(np.asarray(poles, dtype=float))
        error = np.max(np.abs(eig - target)) / np.max(np.abs(target))
        if error > tolerance:
            raise DesignError(f"eig(A_kappa) = {np.round(eig, 4)} misses the designed poles "
                              f"{target} (relative error {error:.2e})")
    return BeardJonesFilter(g, k_o, a_kappa, h_left, a_y, b_y, eig)


def designed_poles(rho_x, rho_z, r):
    """The six eigenvalues (IV.8) places: -rho_x, -rho_z, -r rho_z, each twice."""
    return [-r * rho_z] * 2 + [-rho_z] * 2 + [-rho_x] * 2
