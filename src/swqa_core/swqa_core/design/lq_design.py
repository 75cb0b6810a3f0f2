"""LQ state feedback (IV.2)-(IV.5) and the switched-system stability condition (IV.4).

    A-bar^T P0 + P0 A-bar - P0 B R^-1 B^T P0 = -Q0          (IV.3)
    u-bar = -F x,  F = R^-1 B^T P0                             (IV.5)
    lambda_k* = lambda_min(Q0) + lambda_min((A-bar - A_qk)^T P0 + P0 (A-bar - A_qk)) > 0  (IV.4)
"""

from dataclasses import dataclass

import numpy as np

from ..errors import DesignError

__all__ = ["LQDesign", "lq_design", "stability_margins", "check_stability"]


@dataclass(frozen=True)
class LQDesign:
    """Result of (IV.3)-(IV.5): P0 (6, 6), F (2, 6), eig(A-bar - B F) (6,) and the residual."""

    abar: np.ndarray
    b: np.ndarray
    q0: np.ndarray
    r: np.ndarray
    p0: np.ndarray
    gain: np.ndarray
    closed_loop_eigenvalues: np.ndarray
    riccati_residual: float


def lq_design(abar, b, q0, r):
    """Solve (IV.3) for P0 with scipy and return the LQDesign of F = R^-1 B^T P0.

    Parameters
    ----------
    abar : (n, n) array_like, the reference state matrix A-bar.
    b : (n, m) array_like.
    q0 : (n, n) array_like, symmetric positive definite.
    r : (m, m) array_like, symmetric positive definite.
    """
    abar = np.array(abar, dtype=float, ndmin=2)
    b = np.array(b, dtype=float, ndmin=2)
    q0 = np.array(q0, dtype=float, ndmin=2)
    r = np.array(r, dtype=float, ndmin=2)
    n, m = b.shape
    for name, mat, shape in (("A-bar", abar, (n, n)), ("Q0", q0, (n, n)), ("R", r, (m, m))):
        if mat.shape != shape:
            raise DesignError(f"incompatible dimensions of {name}: {mat.shape}, expected {shape}")
    for name, mat in (("Q0", q0), ("R", r)):
        if not np.allclose(mat, mat.T) or np.linalg.eigvalsh(mat).min() <= 0.0:
            raise DesignError(f"{name} must be symmetric positive definite")
    from scipy.linalg import solve_continuous_are   # here: processes that never design skip 0.2 s
    p0 = solve_continuous_are(abar, b, q0, r)
    gain = np.linalg.solve(r, b.T @ p0)
    residual = abar.T @ p0 + p0 @ abar - p0 @ b @ gain + q0
    eig = np.linalg.eigvals(abar - b @ gain)
    eig = eig[np.lexsort((eig.imag, eig.real))]
    return LQDesign(abar, b, q0, r, p0, gain, eig, float(np.abs(residual).max()))


def stability_margins(design, models):
    """lambda_k* of (IV.4) for each A_qk in ``models``: (len(models),) ndarray."""
    lam_q = np.linalg.eigvalsh(design.q0).min()
    out = []
    for a_k in models:
        delta = design.abar - np.asarray(a_k)
        sym = delta.T @ design.p0 + design.p0 @ delta
        out.append(lam_q + np.linalg.eigvalsh(0.5 * (sym + sym.T)).min())
    return np.array(out)


def check_stability(margins, first_k=0):
    """Raise DesignError naming every k whose margin violates (IV.4)."""
    bad = [(first_k + i, float(v)) for i, v in enumerate(margins) if not v > 0.0]
    if bad:
        listed = ", ".join(f"k={k} (lambda_k*={v:.4g})" for k, v in bad)
        raise DesignError(f"stability condition (IV.4) fails for {listed}")
