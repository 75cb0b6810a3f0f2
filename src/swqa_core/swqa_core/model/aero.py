"""Aerodynamic coefficients of the wing: the paper's polynomials, or blended into a flat
plate past the stall. The ``aero`` section of a scenario.

Models (``aero.model``), alpha [rad] wrapped to (-pi, pi], coefficients per radian
(``AeroCoefficients.per_radian``):

  paper   (II.1)-(II.2): C_L = C_L0 + C_L1 a, C_D = C_D0 + C_D1 a + C_D2 a^2,
          C_M = C_M0 + C_M1 a (about the quarter chord)
  stall   the paper's coefficients blended into a flat plate with the sigmoid of Beard
          and McLain, *Small Unmanned Aircraft* (2012), eq. 4.10:

              C_L = (1 - s)(C_L0 + C_L1 a) + s 2 sin(a) cos(a)
              C_D = (1 - s)(C_D0 + C_D1 a + C_D2 a^2) + s 2 sin(a)^2
              C_M = (1 - s)(C_M0 + C_M1 a) - s 2 x_cp sin(a)

          s = ``stall_blend(a, alpha0, M)``; the flat plate's normal force coefficient
          2 sin(a) acts x_cp c-bar behind the quarter chord. Beard and McLain write the
          flat plate's lift 2 sign(a) sin(a)^2 cos(a); this model takes the lift and drag
          of that same normal force, 2 sin(a) (cos(a), sin(a)).

The forces are L = q S C_L, D = q S C_D, M = q S c-bar C_M, q = rho V^2 / 2, as in
(II.1)-(II.2) (``LongitudinalModel``). The coefficient functions are plain functions of
floats, parameters passed in: the plant's derivative calls them in its hot path. Their
``xp`` (swqa_core.batch) lets alpha and the parameters be (F,) arrays of flights.
"""

import math
from dataclasses import dataclass

from ..batch import SCALAR
from ..schema import param

__all__ = ["AeroConfig", "AERO_MODELS", "stall_blend", "paper_coefficients",
           "stall_coefficients"]

AERO_MODELS = ("paper", "stall")


@dataclass(frozen=True)
class AeroConfig:
    """The ``aero`` section: which coefficient model the plant flies."""

    model: str = param("paper", "", "aerodynamic coefficients: paper (II.1)-(II.2) | stall "
                       "(blended into a flat plate, Beard & McLain eq. 4.10)",
                       choices=AERO_MODELS)
    alpha0: float = param(12.0, "deg", "stall angle alpha0: centre of the blend; also the "
                          "threshold of the time-in-stall metric", gt=0.0, lt=90.0)
    M: float = param(50.0, "1/rad", "steepness M of the blend", gt=0.0, le=200.0)
    x_cp: float = param(0.25, "-", "flat plate: centre of pressure behind the quarter "
                        "chord, fraction of c-bar")

    def coefficient_function(self, coef):
        """(function, parameters) of the selected model: ``function(alpha, parameters,
        xp=SCALAR) -> (C_L, C_D, C_M)``, alpha in radians; ``coef`` = (C_L0, C_L1, C_D0, C_D1, C_D2,
        C_M0, C_M1) per radian."""
        coef = tuple(float(c) for c in coef)
        if self.model == "stall":
            return stall_coefficients, (coef, math.radians(self.alpha0), self.M, self.x_cp)
        return paper_coefficients, coef


def stall_blend(alpha, alpha0, m, xp=SCALAR):
    """The blending sigmoid of Beard and McLain (2012), eq. 4.10.

        s(a) = (1 + e^(-M(a - a0)) + e^(M(a + a0))) / ((1 + e^(-M(a - a0))) (1 + e^(M(a + a0))))

    With p = e^(-M(a - a0)) and q = e^(M(a + a0)), (1 + p)(1 + q) = 1 + p + q + pq, so

        s(a) = 1 - pq / ((1 + p)(1 + q)) = 1 - logistic(-M(a - a0)) logistic(M(a + a0))
             = 1 - 1 / ((1 + e^(M(a - a0))) (1 + e^(-M(a + a0)))),

    logistic(x) = 1 / (1 + e^-x), computed in the last form. Its exponents are at most
    M (pi - a0) for |a| <= pi, below 709 (the largest exponent of a double) for every
    M <= 200 (the key's range), so nothing overflows; p and q of the printed form reach
    e^(M(pi + a0)). s ~ 0 for |a| < a0 (attached flow), 1/2 at |a| = a0, ~ 1 beyond.

    Parameters
    ----------
    alpha : float, rad, in [-pi, pi].
    alpha0 : float, rad, in (0, pi/2).
    m : float, 1/rad, in (0, 200].
    xp : swqa_core.batch namespace (ARRAY: alpha and the parameters may be arrays).

    Returns
    -------
    float in [0, 1].
    """
    exp = xp.exp
    return 1.0 - 1.0 / ((1.0 + exp(m * (alpha - alpha0))) * (1.0 + exp(-m * (alpha + alpha0))))


def paper_coefficients(alpha, coef, xp=SCALAR):
    """(C_L, C_D, C_M) of (II.1)-(II.2) at ``alpha`` [rad]; ``coef`` = (C_L0, C_L1, C_D0,
    C_D1, C_D2, C_M0, C_M1), slopes per radian. Arithmetic only: any ``xp``."""
    cl0, cl1, cd0, cd1, cd2, cm0, cm1 = coef
    return cl0 + cl1 * alpha, cd0 + cd1 * alpha + cd2 * alpha * alpha, cm0 + cm1 * alpha


def stall_coefficients(alpha, params, xp=SCALAR):
    """(C_L, C_D, C_M) of the paper's coefficients blended into a flat plate (module
    docstring) at ``alpha`` [rad]; ``params`` = (coef, alpha0 [rad], M [1/rad], x_cp [-]),
    ``coef`` as for ``paper_coefficients``."""
    coef, alpha0, m, x_cp = params
    s = stall_blend(alpha, alpha0, m, xp)
    c_l, c_d, c_m = paper_coefficients(alpha, coef)
    sin_a = xp.sin(alpha)
    normal = 2.0 * sin_a                      # flat plate: normal force coefficient
    attached = 1.0 - s
    return (attached * c_l + s * normal * xp.cos(alpha),
            attached * c_d + s * normal * sin_a,
            attached * c_m - s * x_cp * normal)
