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

__all__ = ["LongitudinalModel", "AeroSample", "rk4_hold", "wrap_angle", "STATE_FIELDS"]

STATE_FIELDS = ("X", "Z", "X_dot", "Z_dot", "theta", "theta_dot")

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
        a = params.aero
        self._m = params.mass
        self._g = params.gravity
        self._iy = params.inertia_y
        self._half_rho_s = 0.5 * params.air_density * params.wing_area  # q S / V^2
        self._c = params.mean_chord
        self._arm = params.static_margin_arm
        self._coef = (a.CL0, a.CL1, a.CD0, a.CD1, a.CD2, a.CM0, a.CM1)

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
        _, _, xd, zd, theta, theta_d = state
        v2 = xd * xd + zd * zd
        speed = math.sqrt(v2)
        if speed > 0.0:
            cos_g = xd / speed
            sin_g = -zd / speed
        else:
            cos_g, sin_g = 1.0, 0.0
        alpha = wrap_angle(theta - math.atan2(sin_g, cos_g))
        cl0, cl1, cd0, cd1, cd2, cm0, cm1 = self._coef
        qs = self._half_rho_s * v2
        lift = qs * (cl0 + cl1 * alpha)
        drag = qs * (cd0 + cd1 * alpha + cd2 * alpha * alpha)
        aero_m = qs * self._c * (cm0 + cm1 * alpha)
        inv_m = 1.0 / self._m
        return (xd, zd,
                -(cos_g * drag + sin_g * lift) * inv_m + thrust * math.cos(theta) * inv_m + dist_x,
                -(-sin_g * drag + cos_g * lift) * inv_m + self._g
                - thrust * math.sin(theta) * inv_m + dist_z,
                theta_d,
                (moment_cmd + aero_m + self._arm * lift) / self._iy)


def rk4_hold(model, state, t0, thrust, moment, disturbance, step, count):
    """Integrate ``count`` RK4 steps of ``step`` [s] from ``(t0, state)``, input held.

    ``disturbance(t) -> (dx, dz)`` [m/s^2] is evaluated at the RK4 stage times; pass
    ``None`` for no disturbance. Returns the final state tuple. The command (thrust [N],
    moment [N m]) is constant over the interval: a zero-order hold.
    """
    f = model.derivative
    s = state
    h = step
    half = 0.5 * h
    sixth = h / 6.0
    for i in range(count):
        t = t0 + i * h
        if disturbance is None:
            d0 = dm = d1 = (0.0, 0.0)
        else:
            d0, dm, d1 = disturbance(t), disturbance(t + half), disturbance(t + h)
        k1 = f(s, thrust, moment, d0[0], d0[1])
        k2 = f(tuple(a + half * b for a, b in zip(s, k1)), thrust, moment, dm[0], dm[1])
        k3 = f(tuple(a + half * b for a, b in zip(s, k2)), thrust, moment, dm[0], dm[1])
        k4 = f(tuple(a + h * b for a, b in zip(s, k3)), thrust, moment, d1[0], d1[1])
        s = tuple(a + sixth * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
                  for a, b1, b2, b3, b4 in zip(s, k1, k2, k3, k4))
    return s
