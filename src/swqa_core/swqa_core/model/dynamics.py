"""Nonlinear longitudinal dynamics (II.1)-(II.2) of the SWQA, and its RK4 integration.

Earth axes (OXZ): X forward, Z down (gravity is +g along Z), pitch Theta measured from
the X axis, nose up positive. The plant state is the tuple

    s = (X [m], Z [m], dX/dt [m/s], dZ/dt [m/s], Theta [rad], dTheta/dt [rad/s])

and its time derivative is ``LongitudinalModel.derivative(s, F, Tq, dx, dz)``:

    d2X/dt2 = -(cos G D + sin G L)/m + F cos(Theta)/m + dx
    d2Z/dt2 = -(-sin G D + cos G L)/m + g - F sin(Theta)/m + dz
    d2Theta/dt2 = (Tq + M + c(h - h0) L) / I_y

with V = |(dX/dt, dZ/dt)|, G = atan2(-dZ/dt, dX/dt) the flight-path angle and
alpha = Theta - G, wrapped to (-pi, pi]. The disturbance (dx, dz) [m/s^2] is an
acceleration added to the right side of (II.1). Pure-float code: it is the hot path.
"""

import math
from dataclasses import dataclass

__all__ = ["LongitudinalModel", "AeroSample", "rk4_hold", "wrap_angle"]

_TWO_PI = 2.0 * math.pi


def wrap_angle(angle):
    """Wrap an angle [rad] to (-pi, pi]."""
    wrapped = math.fmod(angle + math.pi, _TWO_PI)
    if wrapped <= 0.0:
        wrapped += _TWO_PI
    return wrapped - math.pi


@dataclass(frozen=True)
class AeroSample:
    """Air-relative quantities of one plant state."""

    speed: float          # [m/s] V
    flight_path: float    # [rad] Gamma
    alpha: float          # [rad] angle of attack
    lift: float           # [N] L
    drag: float           # [N] D
    moment: float         # [N m] M, about the quarter chord


class LongitudinalModel:
    """Forces, moments and state derivative of (II.1)-(II.2) for one AircraftParams."""

    def __init__(self, params):
        self.params = params
        self._m = params.mass
        self._g = params.gravity
        self._iy = params.inertia_y
        self._half_rho_s = 0.5 * params.air_density * params.wing_area  # q S / V^2
        self._c = params.mean_chord
        self._arm = params.static_margin_arm
        self._coef = params.aero.per_radian()
        self._derivative = self._build_derivative()

    # -- aerodynamics -------------------------------------------------------------------
    def forces(self, speed, alpha):
        """(L, D, M) [N, N, N m] at airspeed ``speed`` [m/s] and ``alpha`` [rad]."""
        cl0, cl1, cd0, cd1, cd2, cm0, cm1 = self._coef
        qs = self._half_rho_s * speed * speed
        return (qs * (cl0 + cl1 * alpha),
                qs * (cd0 + cd1 * alpha + cd2 * alpha * alpha),
                qs * self._c * (cm0 + cm1 * alpha))

    def force_derivatives(self, speed, alpha):
        """Partial derivatives of (L, D, M) with respect to V and alpha.

        Returns ``((L_V, L_a), (D_V, D_a), (M_V, M_a))``.
        """
        cl0, cl1, cd0, cd1, cd2, cm0, cm1 = self._coef
        qs = self._half_rho_s * speed * speed
        rho_v_s = 2.0 * self._half_rho_s * speed
        return ((rho_v_s * (cl0 + cl1 * alpha), qs * cl1),
                (rho_v_s * (cd0 + cd1 * alpha + cd2 * alpha * alpha), qs * (cd1 + 2.0 * cd2 * alpha)),
                (rho_v_s * self._c * (cm0 + cm1 * alpha), qs * self._c * cm1))

    def air_data(self, state):
        """AeroSample of a plant state tuple."""
        _, _, xd, zd, theta, _ = state
        speed = math.hypot(xd, zd)
        gamma = math.atan2(-zd, xd)
        alpha = wrap_angle(theta - gamma)
        lift, drag, moment = self.forces(speed, alpha)
        return AeroSample(speed, gamma, alpha, lift, drag, moment)

    # -- dynamics -------------------------------------------------------------------
    def derivative(self, state, thrust, moment_cmd, dist_x=0.0, dist_z=0.0):
        """ds/dt for thrust F [N], pitch moment Tq [N m], disturbance (dx, dz) [m/s^2]."""
        return self._derivative(state, thrust, moment_cmd, dist_x, dist_z)

    def _build_derivative(self):
        # A closure over the constants: local names are the fastest lookups in CPython,
        # and this function is called four times per RK4 step.
        cl0, cl1, cd0, cd1, cd2, cm0, cm1 = self._coef
        half_rho_s, chord, arm = self._half_rho_s, self._c, self._arm
        inv_m, g, inv_iy = 1.0 / self._m, self._g, 1.0 / self._iy
        sqrt, atan2, cos, sin, pi = math.sqrt, math.atan2, math.cos, math.sin, math.pi

        def derivative(state, thrust, moment_cmd, dist_x=0.0, dist_z=0.0):
            _, _, xd, zd, theta, theta_d = state
            v2 = xd * xd + zd * zd
            speed = sqrt(v2)
            if speed > 0.0:
                cos_g = xd / speed
                sin_g = -zd / speed
            else:
                cos_g, sin_g = 1.0, 0.0
            alpha = theta - atan2(sin_g, cos_g)
            if not -pi < alpha <= pi:
                alpha = wrap_angle(alpha)
            qs = half_rho_s * v2
            lift = qs * (cl0 + cl1 * alpha)
            drag = qs * (cd0 + cd1 * alpha + cd2 * alpha * alpha)
            aero_m = qs * chord * (cm0 + cm1 * alpha)
            f_m = thrust * inv_m
            return (xd, zd,
                    -(cos_g * drag + sin_g * lift) * inv_m + f_m * cos(theta) + dist_x,
                    -(-sin_g * drag + cos_g * lift) * inv_m + g - f_m * sin(theta) + dist_z,
                    theta_d,
                    (moment_cmd + aero_m + arm * lift) * inv_iy)

        return derivative


def rk4_hold(model, state, t0, thrust, moment, disturbance, step, count):
    """Integrate ``count`` RK4 steps of ``step`` [s] from ``(t0, state)``, input held.

    ``disturbance(t) -> (dx, dz)`` [m/s^2] is evaluated at the RK4 stage times; pass
    ``None`` for no disturbance. Returns the final state tuple. The command (thrust [N],
    moment [N m]) is constant over the interval: a zero-order hold. Written out per
    component: this loop is most of the offline run time.
    """
    f = model._derivative
    x, z, xd, zd, th, thd = state
    h = step
    half = 0.5 * h
    sixth = h / 6.0
    d_end = disturbance(t0) if disturbance is not None else (0.0, 0.0)
    for i in range(count):
        t = t0 + i * h
        if disturbance is None:
            d0 = dm = d1 = d_end
        else:
            d0, dm, d1 = d_end, disturbance(t + half), disturbance(t + h)
            d_end = d1
        a1, b1, c1, e1, g1, k1 = f((x, z, xd, zd, th, thd), thrust, moment, d0[0], d0[1])
        a2, b2, c2, e2, g2, k2 = f((x + half * a1, z + half * b1, xd + half * c1,
                                    zd + half * e1, th + half * g1, thd + half * k1),
                                   thrust, moment, dm[0], dm[1])
        a3, b3, c3, e3, g3, k3 = f((x + half * a2, z + half * b2, xd + half * c2,
                                    zd + half * e2, th + half * g2, thd + half * k2),
                                   thrust, moment, dm[0], dm[1])
        a4, b4, c4, e4, g4, k4 = f((x + h * a3, z + h * b3, xd + h * c3,
                                    zd + h * e3, th + h * g3, thd + h * k3),
                                   thrust, moment, d1[0], d1[1])
        x += sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        z += sixth * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
        xd += sixth * (c1 + 2.0 * c2 + 2.0 * c3 + c4)
        zd += sixth * (e1 + 2.0 * e2 + 2.0 * e3 + e4)
        th += sixth * (g1 + 2.0 * g2 + 2.0 * g3 + g4)
        thd += sixth * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return (x, z, xd, zd, th, thd)
