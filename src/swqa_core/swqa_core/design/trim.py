"""Trim values of the reference path: (II.7)-(II.8) with small angles, or (II.6) exactly.

Along the path the wind-axes balance of (II.6) is

    m dV/dt       = F cos(a) - D(V, a) - m g sin(G)
    m V dG/dt     = F sin(a) + L(V, a) - m g cos(G)

``small_angle`` takes alpha-bar from (II.8) and F-bar from the first row of (II.7);
``exact`` solves both equations for (alpha-bar, F-bar) with Newton's method.
"""

import math

from ..errors import DesignError
from ..schema import unknown_value

__all__ = ["TRIM_METHODS", "solve_trim", "small_angle_alpha"]

TRIM_METHODS = ("small_angle", "exact")


def small_angle_alpha(model, speed, speed_rate, gamma, gamma_rate):
    """alpha-bar [rad] of (II.8)."""
    p = model.params
    cl0, cl1, cd0 = p.aero.per_radian()[:3]
    m, g = p.mass, p.gravity
    qs = 0.5 * p.air_density * speed * speed * p.wing_area
    num = m * g * math.cos(gamma) + m * speed * gamma_rate - qs * cl0
    den = qs * (cl1 + cd0) + m * g * math.sin(gamma) + m * speed_rate
    return num / den


def solve_trim(model, speed, speed_rate, gamma, gamma_rate, method="small_angle"):
    """(alpha-bar [rad], F-bar [N], L-bar [N], D-bar [N], M-bar [N m]) on the path.

    L-bar, D-bar and M-bar are the wing's forces at (V-bar, alpha-bar).
    """
    p = model.params
    m, g = p.mass, p.gravity
    alpha = small_angle_alpha(model, speed, speed_rate, gamma, gamma_rate)
    along = m * g * math.sin(gamma) + m * speed_rate      # needed along the velocity [N]
    normal = m * g * math.cos(gamma) + m * speed * gamma_rate  # needed normal to it [N]
    if method == "exact":
        for _ in range(60):
            (lift, drag, _), ((_, l_a), (_, d_a), _) = (
                model.forces(speed, alpha), model.force_derivatives(speed, alpha))
            c, s = math.cos(alpha), math.sin(alpha)
            residual = lift * c + (drag + along) * s - normal * c
            slope = l_a * c - lift * s + d_a * s + (drag + along) * c + normal * s
            step = residual / slope
            alpha -= step
            if abs(step) < 1e-15:
                break
        else:
            raise DesignError(f"exact trim did not converge at V={speed} m/s, G={gamma} rad")
    elif method != "small_angle":
        raise ValueError(unknown_value(f"trim method {method!r}", TRIM_METHODS))
    lift, drag, aero_m = model.forces(speed, alpha)
    thrust = (drag + along) / math.cos(alpha)
    return alpha, thrust, lift, drag, aero_m
