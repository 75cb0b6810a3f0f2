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
(II.1)-(II.2) (``LongitudinalModel``). The coefficient functions are kernels
(swqa_core.jit) of floats, called by the plant's derivative in its hot path and from
Python alike; ``coefficients(alpha, aero)`` takes the model and its parameters from an
``AERO`` record (``aero_record``).
"""

import math
from dataclasses import dataclass

import numpy as np

from ..jit import kernel
from ..schema import param

__all__ = ["AeroConfig", "AERO_MODELS", "AERO", "aero_record", "stall_blend",
           "paper_coefficients", "stall_coefficients", "coefficients"]

AERO_MODELS = ("paper", "stall")
PAPER, STALL = 0, 1                  # AERO["model"]: the index in AERO_MODELS

# The parameters of the coefficient functions, per flight: the model, the paper's
# coefficients per radian, the stall's alpha0 [rad], steepness M [1/rad] and x_cp [-].
AERO = np.dtype([("model", np.int64), ("CL0", float), ("CL1", float), ("CD0", float),
                 ("CD1", float), ("CD2", float), ("CM0", float), ("CM1", float),
                 ("alpha0", float), ("M", float), ("x_cp", float)])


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
        """(function, parameters) of the selected model: ``function(alpha, parameters)
        -> (C_L, C_D, C_M)``, alpha in radians; ``coef`` = (C_L0, C_L1, C_D0, C_D1, C_D2,
        C_M0, C_M1) per radian."""
        coef = tuple(float(c) for c in coef)
        if self.model == "stall":
            return stall_coefficients, (coef, math.radians(self.alpha0), self.M, self.x_cp)
        return paper_coefficients, coef


def aero_record(config, coef):
    """The AERO record (a tuple in its field order) of AeroConfig ``config`` and the
    coefficients ``coef`` per radian (``AeroCoefficients.per_radian``)."""
    return ((AERO_MODELS.index(config.model),) + tuple(float(c) for c in coef)
            + (math.radians(config.alpha0), float(config.M), float(config.x_cp)))


@kernel
def stall_blend(alpha, alpha0, m):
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

    Returns
    -------
    float in [0, 1].
    """
    return 1.0 - 1.0 / ((1.0 + math.exp(m * (alpha - alpha0)))
                        * (1.0 + math.exp(-m * (alpha + alpha0))))


@kernel
def paper_coefficients(alpha, coef):
    """(C_L, C_D, C_M) of (II.1)-(II.2) at ``alpha`` [rad]; ``coef`` = (C_L0, C_L1, C_D0,
    C_D1, C_D2, C_M0, C_M1), slopes per radian (a tuple)."""
    cl0, cl1, cd0, cd1, cd2, cm0, cm1 = coef
    return cl0 + cl1 * alpha, cd0 + cd1 * alpha + cd2 * alpha * alpha, cm0 + cm1 * alpha


@kernel
def stall_coefficients(alpha, params):
    """(C_L, C_D, C_M) of the paper's coefficients blended into a flat plate (module
    docstring) at ``alpha`` [rad]; ``params`` = (coef, alpha0 [rad], M [1/rad], x_cp [-]),
    ``coef`` as for ``paper_coefficients``."""
    coef, alpha0, m, x_cp = params
    s = stall_blend(alpha, alpha0, m)
    c_l, c_d, c_m = paper_coefficients(alpha, coef)
    sin_a = math.sin(alpha)
    normal = 2.0 * sin_a                      # flat plate: normal force coefficient
    attached = 1.0 - s
    return (attached * c_l + s * normal * math.cos(alpha),
            attached * c_d + s * normal * sin_a,
            attached * c_m - s * x_cp * normal)


@kernel
def coefficients(alpha, aero):
    """(C_L, C_D, C_M) at ``alpha`` [rad] of the model and parameters of the AERO record
    ``aero``."""
    coef = (aero["CL0"], aero["CL1"], aero["CD0"], aero["CD1"], aero["CD2"], aero["CM0"],
            aero["CM1"])
    if aero["model"] == STALL:
        return stall_coefficients(alpha, (coef, aero["alpha0"], aero["M"], aero["x_cp"]))
    return paper_coefficients(alpha, coef)
