"""Nonlinear longitudinal dynamics (II.1)-(II.2) of the SWQA, and its RK4 integration.

Earth axes (OXZ): X forward, Z down (gravity is +g along Z), pitch Theta measured from
the X axis, nose up positive. The plant state is the tuple

    s = (X [m], Z [m], dX/dt [m/s], dZ/dt [m/s], Theta [rad], dTheta/dt [rad/s])

and its time derivative is ``LongitudinalModel.derivative(s, F, Tq, dx, dz, wx, wz)``:

    d2X/dt2 = -(cos G D + sin G L)/m + F cos(Theta)/m + dx
    d2Z/dt2 = -(-sin G D + cos G L)/m + g - F sin(Theta)/m + dz
    d2Theta/dt2 = (Tq + M + c(h - h0) L) / I_y

with the air-relative velocity v_a = (dX/dt - wx, dZ/dt - wz) of the wind (wx, wz) [m/s]
(swqa_core.model.wind), V = |v_a|, G = atan2(-v_a,z, v_a,x) its flight-path angle and
alpha = Theta - G, wrapped to (-pi, pi]: lift L is perpendicular and drag D opposite to
v_a. L = q S C_L, D = q S C_D, M = q S c C_M, q = rho V^2 / 2, with the coefficients of
the ``aero`` model (swqa_core.model.aero). In still air (w = 0) this is (II.1)-(II.2)
exactly. The disturbance (dx, dz) [m/s^2] is an acceleration added to the right side of
(II.1). Float code, written once for one flight (floats) or many ((F,) arrays,
swqa_core.batch): it is the hot path.
"""

import functools
from dataclasses import dataclass

from ..batch import SCALAR, wrap_angle
from ..errors import ParameterError
from .aero import AeroConfig, paper_coefficients

__all__ = ["LongitudinalModel", "AeroSample", "rk4_hold", "wrap_angle"]


@dataclass(frozen=True)
class AeroSample:
    """Air-relative quantities of one plant state (in still air, the inertial V, Gamma)."""

    speed: float          # [m/s] V = |v_a|
    flight_path: float    # [rad] Gamma of v_a
    alpha: float          # [rad] angle of attack
    lift: float           # [N] L
    drag: float           # [N] D
    moment: float         # [N m] M, about the quarter chord


class LongitudinalModel:
    """Forces, moments and state derivative of (II.1)-(II.2) for one AircraftParams and
    aerodynamic model (AeroConfig; default: the paper's coefficients).

    ``swqa_core.batch.stack`` of several models is the model of F flights: its constants
    are (F,) arrays where the flights differ, and its methods take (F,) arrays.
    """

    xp = SCALAR
    _derived = ("_aero_forces", "_accelerations")

    def __init__(self, params, aero=AeroConfig()):
        self.params = params
        self.aero = aero
        self._m = params.mass
        self._g = params.gravity
        self._iy = params.inertia_y
        self._half_rho_s = 0.5 * params.air_density * params.wing_area  # q S / V^2
        self._c = params.mean_chord
        self._arm = params.static_margin_arm
        self._coef = params.aero.per_radian()
        self._coefficients, self._aero_params = aero.coefficient_function(self._coef)
        self._derive()

    def _derive(self):
        """Build the closures of the hot path over the constants, in ``xp``."""
        self._aero_forces = self._build_aero_forces()
        self._accelerations = self._build_accelerations()

    # -- aerodynamics -------------------------------------------------------------------
    def _build_aero_forces(self):
        coefficients, params, chord = self._coefficients, self._aero_params, self._c
        if self.xp is not SCALAR:
            coefficients = functools.partial(coefficients, xp=self.xp)

        def aero_forces(qs, alpha):
            """(L, D, M) [N, N, N m] for q S = ``qs`` [N] and ``alpha`` [rad]."""
            c_l, c_d, c_m = coefficients(alpha, params)
            return qs * c_l, qs * c_d, qs * chord * c_m

        return aero_forces

    def forces(self, speed, alpha):
        """(L, D, M) [N, N, N m] at airspeed ``speed`` [m/s] and ``alpha`` [rad]."""
        return self._aero_forces(self._half_rho_s * speed * speed, alpha)

    def force_derivatives(self, speed, alpha):
        """Partial derivatives of (L, D, M) with respect to V and alpha, of the paper's
        coefficients (the design models' aerodynamics).

        Returns ``((L_V, L_a), (D_V, D_a), (M_V, M_a))``.
        """
        if self.aero.model != "paper":
            raise ParameterError(f"force derivatives of aero model {self.aero.model!r}: only "
                                 f"the paper's coefficients are linearized")
        _, cl1, _, cd1, cd2, _, cm1 = self._coef
        c_l, c_d, c_m = paper_coefficients(alpha, self._coef)
        qs = self._half_rho_s * speed * speed
        rho_v_s = 2.0 * self._half_rho_s * speed
        return ((rho_v_s * c_l, qs * cl1),
                (rho_v_s * c_d, qs * (cd1 + 2.0 * cd2 * alpha)),
                (rho_v_s * self._c * c_m, qs * self._c * cm1))

    def air_data(self, state, wind=(0.0, 0.0)):
        """AeroSample of a plant state tuple in the wind ``wind`` = (wx, wz) [m/s]: V, G
        and alpha of the air-relative velocity. With a stacked model (``xp`` ARRAY) the
        components are arrays whose last axis is the flight."""
        xp = self.xp
        _, _, xd, zd, theta, _ = state
        xa, za = xd - wind[0], zd - wind[1]
        speed = xp.hypot(xa, za)
        gamma = xp.atan2(-za, xa)
        alpha = wrap_angle(theta - gamma, xp)
        lift, drag, moment = self.forces(speed, alpha)
        return AeroSample(speed, gamma, alpha, lift, drag, moment)

    # -- dynamics -------------------------------------------------------------------
    def derivative(self, state, thrust, moment_cmd, dist_x=0.0, dist_z=0.0, wind_x=0.0,
                   wind_z=0.0):
        """ds/dt for thrust F [N], pitch moment Tq [N m], disturbance (dx, dz) [m/s^2] and
        wind (wx, wz) [m/s]."""
        _, _, xd, zd, theta, theta_d = state
        ddx, ddz, ddtheta = self._accelerations(xd, zd, theta, theta_d, thrust, moment_cmd,
                                                dist_x, dist_z, wind_x, wind_z)
        return xd, zd, ddx, ddz, theta_d, ddtheta

    def _build_accelerations(self):
        # A closure over the constants: local names are the fastest lookups in CPython,
        # and this function is called four times per RK4 step.
        aero_forces = self._aero_forces
        half_rho_s, arm = self._half_rho_s, self._arm
        inv_m, g, inv_iy = 1.0 / self._m, self._g, 1.0 / self._iy
        xp = self.xp
        norm, atan2, cos, sin, principal = xp.norm, xp.atan2, xp.cos, xp.sin, xp.principal

        def accelerations(xd, zd, theta, theta_d, thrust, moment_cmd, dist_x, dist_z,
                          wind_x, wind_z):
            """(d2X/dt2, d2Z/dt2, d2Theta/dt2) of (II.1)-(II.2)."""
            xa = xd - wind_x          # air-relative velocity (exactly xd in still air)
            za = zd - wind_z
            v2 = xa * xa + za * za
            speed = norm(v2)
            try:
                cos_g = xa / speed
                sin_g = -za / speed
            except ZeroDivisionError:           # v_a = 0: any direction, no force
                cos_g, sin_g = 1.0, 0.0
            alpha = principal(theta - atan2(sin_g, cos_g))
            lift, drag, aero_m = aero_forces(half_rho_s * v2, alpha)
            f_m = thrust * inv_m
            return (-(cos_g * drag + sin_g * lift) * inv_m + f_m * cos(theta) + dist_x,
                    -(-sin_g * drag + cos_g * lift) * inv_m + g - f_m * sin(theta) + dist_z,
                    (moment_cmd + aero_m + arm * lift) * inv_iy)

        return accelerations


def rk4_hold(model, state, t0, thrust, moment, disturbance, step, count, winds=None,
             lag=None):
    """Integrate ``count`` RK4 steps of ``step`` [s] from ``(t0, state)``, command held.

    Parameters
    ----------
    model : LongitudinalModel.
    state : 6-tuple of the body, or with ``lag`` an 8-tuple: the body and the actual
        (F_a [N], Tq_a [N m]).
    t0 : float, s.
    thrust, moment : float, N and N m: the command held over the interval (zero-order
        hold).
    disturbance : ``disturbance(t) -> (dx, dz)`` [m/s^2] evaluated at the RK4 stage times,
        or None (no disturbance).
    step : float, s; count : int, number of steps.
    winds : None (still air), or ``count`` tuples (wx0, wz0, wxm, wzm, wx1, wz1) [m/s]:
        the wind at the start, middle and end of each step (``Wind.stages``).
    lag : None, or (1/tau_F, 1/tau_q) [1/s]: the actuator lags, integrated with the body,
        dF_a/dt = (thrust - F_a)/tau_F, dTq_a/dt = (moment - Tq_a)/tau_q; the body feels
        (F_a, Tq_a). A rate of 0 keeps that actual value constant.

    Every value may be an (F,) array of flights with a stacked model (swqa_core.batch).

    Returns
    -------
    The final state tuple, of the length of ``state``. Written out per component (the
    derivatives of X, Z and Theta are the stage's velocities): this loop is most of the
    offline run time. New values, never updates in place: the caller keeps the arrays
    of the start.
    """
    f = model._accelerations
    lagged = lag is not None
    if lagged:
        x, z, xd, zd, th, thd, fa, ma = state
        kf, km = lag
    else:
        x, z, xd, zd, th, thd = state
        f1 = f2 = f3 = f4 = thrust
        m1 = m2 = m3 = m4 = moment
    h = step
    half = 0.5 * h
    sixth = h / 6.0
    d_end = disturbance(t0) if disturbance is not None else (0.0, 0.0)
    wx0 = wz0 = wxm = wzm = wx1 = wz1 = 0.0
    for i in range(count):
        t = t0 + i * h
        if disturbance is None:
            d0 = dm = d1 = d_end
        else:
            d0, dm, d1 = d_end, disturbance(t + half), disturbance(t + h)
            d_end = d1
        dmx, dmz = dm
        if winds is not None:
            wx0, wz0, wxm, wzm, wx1, wz1 = winds[i]
        if lagged:
            f1, m1 = fa, ma
        c1, e1, k1 = f(xd, zd, th, thd, f1, m1, d0[0], d0[1], wx0, wz0)
        if lagged:
            p1, q1 = (thrust - f1) * kf, (moment - m1) * km
            f2, m2 = fa + half * p1, ma + half * q1
        xd2, zd2, thd2 = xd + half * c1, zd + half * e1, thd + half * k1
        c2, e2, k2 = f(xd2, zd2, th + half * thd, thd2, f2, m2, dmx, dmz, wxm, wzm)
        if lagged:
            p2, q2 = (thrust - f2) * kf, (moment - m2) * km
            f3, m3 = fa + half * p2, ma + half * q2
        xd3, zd3, thd3 = xd + half * c2, zd + half * e2, thd + half * k2
        c3, e3, k3 = f(xd3, zd3, th + half * thd2, thd3, f3, m3, dmx, dmz, wxm, wzm)
        if lagged:
            p3, q3 = (thrust - f3) * kf, (moment - m3) * km
            f4, m4 = fa + h * p3, ma + h * q3
        xd4, zd4, thd4 = xd + h * c3, zd + h * e3, thd + h * k3
        c4, e4, k4 = f(xd4, zd4, th + h * thd3, thd4, f4, m4, d1[0], d1[1], wx1, wz1)
        x = x + sixth * (xd + 2.0 * xd2 + 2.0 * xd3 + xd4)
        z = z + sixth * (zd + 2.0 * zd2 + 2.0 * zd3 + zd4)
        th = th + sixth * (thd + 2.0 * thd2 + 2.0 * thd3 + thd4)
        xd = xd + sixth * (c1 + 2.0 * c2 + 2.0 * c3 + c4)
        zd = zd + sixth * (e1 + 2.0 * e2 + 2.0 * e3 + e4)
        thd = thd + sixth * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if lagged:
            p4, q4 = (thrust - f4) * kf, (moment - m4) * km
            fa = fa + sixth * (p1 + 2.0 * p2 + 2.0 * p3 + p4)
            ma = ma + sixth * (q1 + 2.0 * q2 + 2.0 * q3 + q4)
    if lagged:
        return (x, z, xd, zd, th, thd, fa, ma)
    return (x, z, xd, zd, th, thd)
