"""Nonlinear longitudinal dynamics (II.1)-(II.2) of the SWQA, and its RK4 integration.

Earth axes (OXZ): X forward, Z down (gravity is +g along Z), pitch Theta measured from
the X axis, nose up positive. The plant state is

    s = (X [m], Z [m], dX/dt [m/s], dZ/dt [m/s], Theta [rad], dTheta/dt [rad/s])

and its time derivative is ``LongitudinalModel.derivative(s, F, Tq, dx, dz, wx, wz)``:

    d2X/dt2 = -(cos G D + sin G L)/m + F cos(Theta)/m + dx
    d2Z/dt2 = -(-sin G D + cos G L)/m + g - F sin(Theta)/m + dz
    d2Theta/dt2 = (Tq + M + c(h - h0) N) / I_y


with the air-relative velocity v_a = (dX/dt - wx, dZ/dt - wz) of the wind (wx, wz) [m/s]
(swqa_core.model.wind), V = |v_a|, G = atan2(-v_a,z, v_a,x) its flight-path angle and
alpha = Theta - G, wrapped to (-pi, pi]: lift L is perpendicular and drag D opposite to
v_a. L = q S C_L, D = q S C_D, M = q S c C_M, q = rho V^2 / 2, with the coefficients of
the ``aero`` model (swqa_core.model.aero). In still air (w = 0) this is (II.1)-(II.2)
exactly. The disturbance (dx, dz) [m/s^2] is an acceleration added to the right side of
(II.1).

N is the force the arm c(h - h0) along the chord transfers from the quarter chord to the
c.g.: its component normal to the chord, N = L cos(alpha) + D sin(alpha). (II.2) writes
N = L, its small-alpha form, and the ``paper`` aerodynamics keeps it, bit for bit; the
``stall`` aerodynamics, which flies at any alpha, takes the normal force itself
(docs/models.md, "The moment of the aerodynamic force about the c.g.").

The formulas are kernels (swqa_core.jit) of an ``AIRFRAME`` record, the aircraft's
constants (``LongitudinalModel.record``): ``accelerations`` (the hot path: four calls
per RK4 step), ``air_data``, ``forces`` and ``rk4_period``, the RK4 integration of one
control period, which the plant simulator calls for one flight and the closed loop of a
campaign for each of its flights.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..batch import ARRAY, SCALAR, stack
from ..errors import ParameterError
from ..jit import kernel
from .aero import AERO, STALL, AeroConfig, aero_record, coefficients, paper_coefficients

__all__ = ["LongitudinalModel", "AeroSample", "AIRFRAME", "FORCING", "rk4_hold",
           "rk4_period", "accelerations", "air_data", "angle_of_attack", "forces",
           "wrap_angle", "principal_angle"]

_PI = math.pi
_TWO_PI = 2.0 * math.pi

# The constants of (II.1)-(II.2) of one aircraft: m [kg], 1/m, g [m/s^2], 1/I_y,
# rho S / 2 [kg/m] (q S = rho S V^2 / 2), c-bar [m], c-bar (h - h0) [m] and the wing.
AIRFRAME = np.dtype([("mass", float), ("inverse_mass", float), ("gravity", float),
                     ("inverse_inertia_y", float), ("half_rho_s", float), ("chord", float),
                     ("arm", float), ("aero", AERO)])

# The forcing of one RK4 step, the columns of ``rk4_period``'s ``forcing``: the
# disturbance (dx, dz) [m/s^2] and the wind (wx, wz) [m/s] at the start, the middle and
# the end of the step.
FORCING = ("dx0", "dz0", "dxm", "dzm", "dx1", "dz1", "wx0", "wz0", "wxm", "wzm", "wx1", "wz1")


@dataclass(frozen=True)
class AeroSample:
    """Air-relative quantities of one plant state (in still air, the inertial V, Gamma)."""

    speed: float          # [m/s] V = |v_a|
    flight_path: float    # [rad] Gamma of v_a
    alpha: float          # [rad] angle of attack
    lift: float           # [N] L
    drag: float           # [N] D
    moment: float         # [N m] M, about the quarter chord


# -- the formulas ----------------------------------------------------------------------
@kernel
def wrap_angle(angle):
    """An angle [rad] wrapped to (-pi, pi]: fmod(angle + pi, 2 pi), moved into (0, 2 pi],
    minus pi (fmod is exact)."""
    wrapped = np.fmod(angle + _PI, _TWO_PI)
    if wrapped <= 0.0:
        wrapped = wrapped + _TWO_PI
    return wrapped - _PI


@kernel
def principal_angle(angle):
    """``angle`` [rad] if it is in (-pi, pi] already (untouched), else wrap_angle(angle)."""
    if -_PI < angle <= _PI:
        return angle
    return wrap_angle(angle)


@kernel
def forces(airframe, speed, alpha):
    """(L, D, M) [N, N, N m] at airspeed ``speed`` [m/s] and ``alpha`` [rad]: q S = rho S
    V^2 / 2 times the coefficients (C_L, C_D, c-bar C_M)."""
    qs = airframe["half_rho_s"] * speed * speed
    c_l, c_d, c_m = coefficients(alpha, airframe["aero"])
    return qs * c_l, qs * c_d, qs * airframe["chord"] * c_m


@kernel
def angle_of_attack(x_dot, z_dot, theta, wind_x, wind_z):
    """(G [rad], alpha [rad]) of the velocity (dX/dt, dZ/dt) [m/s] and pitch Theta [rad]
    in the wind (wx, wz) [m/s]: G = atan2(-v_a,z, v_a,x), alpha = Theta - G wrapped to
    (-pi, pi]."""
    xa, za = x_dot - wind_x, z_dot - wind_z
    gamma = math.atan2(-za, xa)
    return gamma, wrap_angle(theta - gamma)


@kernel
def air_data(airframe, x_dot, z_dot, theta, wind_x, wind_z):
    """(V [m/s], G [rad], alpha [rad], L [N], D [N], M [N m]) of the velocity (dX/dt,
    dZ/dt) [m/s] and pitch Theta [rad] in the wind (wx, wz) [m/s]: V = |v_a| and
    ``angle_of_attack``."""
    speed = math.hypot(x_dot - wind_x, z_dot - wind_z)
    gamma, alpha = angle_of_attack(x_dot, z_dot, theta, wind_x, wind_z)
    lift, drag, moment = forces(airframe, speed, alpha)
    return speed, gamma, alpha, lift, drag, moment


@kernel
def accelerations(airframe, x_dot, z_dot, theta, theta_dot, thrust, moment, dist_x, dist_z,
                  wind_x, wind_z):
    """(d2X/dt2 [m/s^2], d2Z/dt2 [m/s^2], d2Theta/dt2 [rad/s^2]) of (II.1)-(II.2) (module
    docstring) for thrust F [N], pitch moment Tq [N m], disturbance (dx, dz) [m/s^2] and
    wind (wx, wz) [m/s]. At v_a = 0 the direction is any (cos G = 1): no force acts."""
    xa = x_dot - wind_x          # air-relative velocity (exactly dX/dt in still air)
    za = z_dot - wind_z
    v2 = xa * xa + za * za
    speed = math.sqrt(v2)
    if speed == 0.0:
        cos_g, sin_g = 1.0, 0.0
    else:
        cos_g = xa / speed
        sin_g = -za / speed
    alpha = principal_angle(theta - math.atan2(sin_g, cos_g))
    qs = airframe["half_rho_s"] * v2
    c_l, c_d, c_m = coefficients(alpha, airframe["aero"])
    lift, drag, aero_m = qs * c_l, qs * c_d, qs * airframe["chord"] * c_m
    normal = lift                # (II.2): the lift alone through the arm c(h - h0)
    if airframe["aero"]["model"] == STALL:
        normal = lift * math.cos(alpha) + drag * math.sin(alpha)   # at any alpha
    inv_m = airframe["inverse_mass"]
    f_m = thrust * inv_m
    return (-(cos_g * drag + sin_g * lift) * inv_m + f_m * math.cos(theta) + dist_x,
            -(-sin_g * drag + cos_g * lift) * inv_m + airframe["gravity"]
            - f_m * math.sin(theta) + dist_z,
            (moment + aero_m + airframe["arm"] * normal) * airframe["inverse_inertia_y"])


@kernel
def rk4_period(airframe, y, thrust, moment, forcing, step, count, lag_rates, lagged):
    """Integrate ``count`` RK4 steps of ``step`` [s] of the body, the command held.

    Parameters
    ----------
    airframe : AIRFRAME record.
    y : (8,) float array, updated in place: the body (X, Z, dX/dt, dZ/dt, Theta,
        dTheta/dt) and, with ``lagged``, the actual (F_a [N], Tq_a [N m]).
    thrust, moment : float, N and N m: the command held over the interval (zero-order
        hold).
    forcing : (count, 12) float array, the columns FORCING of each step.
    step : float, s; count : int.
    lag_rates : (2,) float array, (1/tau_F, 1/tau_q) [1/s]: with ``lagged``, the actuator
        lags dF_a/dt = (thrust - F_a)/tau_F, dTq_a/dt = (moment - Tq_a)/tau_q are
        integrated with the body, which feels (F_a, Tq_a); a rate of 0 keeps that actual
        value constant.
    lagged : bool.

    Written out per component (the derivatives of X, Z and Theta are the stage's
    velocities); the classical RK4 weights (1, 2, 2, 1)/6.
    """
    x, z, xd, zd, th, thd = y[0], y[1], y[2], y[3], y[4], y[5]
    fa, ma = y[6], y[7]
    kf, km = lag_rates[0], lag_rates[1]
    f1 = f2 = f3 = f4 = thrust
    m1 = m2 = m3 = m4 = moment
    p1 = p2 = p3 = q1 = q2 = q3 = 0.0
    h = step
    half = 0.5 * h
    sixth = h / 6.0
    for i in range(count):
        d = forcing[i]
        if lagged:
            f1, m1 = fa, ma
        c1, e1, k1 = accelerations(airframe, xd, zd, th, thd, f1, m1, d[0], d[1], d[6], d[7])
        if lagged:
            p1, q1 = (thrust - f1) * kf, (moment - m1) * km
            f2, m2 = fa + half * p1, ma + half * q1
        xd2, zd2, thd2 = xd + half * c1, zd + half * e1, thd + half * k1
        c2, e2, k2 = accelerations(airframe, xd2, zd2, th + half * thd, thd2, f2, m2, d[2],
                                   d[3], d[8], d[9])
        if lagged:
            p2, q2 = (thrust - f2) * kf, (moment - m2) * km
            f3, m3 = fa + half * p2, ma + half * q2
        xd3, zd3, thd3 = xd + half * c2, zd + half * e2, thd + half * k2
        c3, e3, k3 = accelerations(airframe, xd3, zd3, th + half * thd2, thd3, f3, m3, d[2],
                                   d[3], d[8], d[9])
        if lagged:
            p3, q3 = (thrust - f3) * kf, (moment - m3) * km
            f4, m4 = fa + h * p3, ma + h * q3
        xd4, zd4, thd4 = xd + h * c3, zd + h * e3, thd + h * k3
        c4, e4, k4 = accelerations(airframe, xd4, zd4, th + h * thd3, thd4, f4, m4, d[4],
                                   d[5], d[10], d[11])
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
    y[0], y[1], y[2], y[3], y[4], y[5] = x, z, xd, zd, th, thd
    y[6], y[7] = fa, ma


# -- the entry points from Python (records as (1,) arrays: the cheapest argument) ---------
@kernel
def _forces(airframes, speed, alpha):
    return forces(airframes[0], speed, alpha)


@kernel
def _air_data(airframes, x_dot, z_dot, theta, wind_x, wind_z):
    return air_data(airframes[0], x_dot, z_dot, theta, wind_x, wind_z)


@kernel
def _air_data_many(airframes, flight, x_dot, z_dot, theta, wind_x, wind_z, out):
    """air_data of N samples, sample k of flight ``flight[k]``: out (6, N)."""
    for k in range(x_dot.shape[0]):
        v = air_data(airframes[flight[k]], x_dot[k], z_dot[k], theta[k], wind_x[k],
                     wind_z[k])
        for j in range(6):
            out[j, k] = v[j]


@kernel
def _accelerations(airframes, x_dot, z_dot, theta, theta_dot, thrust, moment, dist_x,
                   dist_z, wind_x, wind_z):
    return accelerations(airframes[0], x_dot, z_dot, theta, theta_dot, thrust, moment,
                         dist_x, dist_z, wind_x, wind_z)


@kernel
def _rk4_period(airframes, y, thrust, moment, forcing, step, count, lag_rates, lagged):
    rk4_period(airframes[0], y, thrust, moment, forcing, step, count, lag_rates, lagged)


class LongitudinalModel:
    """Forces, moments and state derivative of (II.1)-(II.2) for one AircraftParams and
    aerodynamic model (AeroConfig; default: the paper's coefficients).

    ``record`` is the (1,) AIRFRAME array the kernels take. ``swqa_core.batch.stack`` of
    several models is the model of F flights (what analysis.metrics evaluates the air
    data of every sample of F flights with): ``params`` and ``aero`` stacked (numbers
    that differ become (F,) arrays), ``record`` (F,), and ``air_data`` takes arrays whose
    last axis is the flight.
    """

    xp = SCALAR

    def __init__(self, params, aero=AeroConfig()):
        self.params = params
        self.aero = aero
        self._coef = params.aero.per_radian()
        self.record = np.array([(
            float(params.mass), 1.0 / params.mass, float(params.gravity),
            1.0 / params.inertia_y, 0.5 * params.air_density * params.wing_area,
            float(params.mean_chord), float(params.static_margin_arm),
            aero_record(aero, self._coef))], dtype=AIRFRAME)

    @classmethod
    def _stack(cls, models):
        """The model of F flights (swqa_core.batch.stack)."""
        out = object.__new__(cls)
        out.params = stack([m.params for m in models], "LongitudinalModel.params")
        out.aero = stack([m.aero for m in models], "LongitudinalModel.aero")
        out.record = np.empty(len(models), dtype=AIRFRAME)
        for k, m in enumerate(models):       # (np.concatenate promotes field by field)
            out.record[k] = m.record[0]
        out.xp = ARRAY
        return out

    def forces(self, speed, alpha):
        """(L, D, M) [N, N, N m] at airspeed ``speed`` [m/s] and ``alpha`` [rad]."""
        return _forces(self.record, float(speed), float(alpha))

    def force_derivatives(self, speed, alpha):
        """Partial derivatives of (L, D, M) with respect to V and alpha, of the paper's
        coefficients (the design models' aerodynamics).

        Returns ``((L_V, L_a), (D_V, D_a), (M_V, M_a))``.
        """
        if self.aero.model != "paper":
            raise ParameterError(f"force derivatives of aero model {self.aero.model!r}: only "
                                 f"the paper's coefficients are linearized")
        _, cl1, _, cd1, cd2, _, cm1 = self._coef
        c_l, c_d, c_m = paper_coefficients(float(alpha), tuple(float(c) for c in self._coef))
        half_rho_s = float(self.record[0]["half_rho_s"])
        chord = self.params.mean_chord
        qs = half_rho_s * speed * speed
        rho_v_s = 2.0 * half_rho_s * speed
        return ((rho_v_s * c_l, qs * cl1),
                (rho_v_s * c_d, qs * (cd1 + 2.0 * cd2 * alpha)),
                (rho_v_s * chord * c_m, qs * chord * cm1))

    def air_data(self, state, wind=(0.0, 0.0)):
        """AeroSample of a plant state tuple in the wind ``wind`` = (wx, wz) [m/s]: V, G
        and alpha of the air-relative velocity (the kernel ``air_data``). Its components
        may be arrays (of a common broadcast shape): the AeroSample's are then arrays of
        that shape; with a stacked model of F > 1 flights, their last axis is the
        flight."""
        _, _, xd, zd, theta, _ = state
        values = (xd, zd, theta, wind[0], wind[1])
        if all(np.ndim(v) == 0 for v in values):
            return AeroSample(*_air_data(self.record, *(float(v) for v in values)))
        arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in values))
        shape = arrays[0].shape
        count = len(self.record)
        if count == 1:
            flight = np.zeros(arrays[0].size, dtype=np.int64)
        else:
            if not shape or shape[-1] != count:
                raise ValueError(f"air_data of a model of {count} flights: the last axis "
                                 f"of the state must be the flight, got shape {shape}")
            flight = np.broadcast_to(np.arange(count), shape).ravel()
        flat = [np.ascontiguousarray(a).ravel() for a in arrays]
        out = np.empty((6, flat[0].size))
        _air_data_many(self.record, flight, *flat, out)
        return AeroSample(*(row.reshape(shape) for row in out))

    def derivative(self, state, thrust, moment_cmd, dist_x=0.0, dist_z=0.0, wind_x=0.0,
                   wind_z=0.0):
        """ds/dt for thrust F [N], pitch moment Tq [N m], disturbance (dx, dz) [m/s^2] and
        wind (wx, wz) [m/s]."""
        _, _, xd, zd, theta, theta_d = (float(v) for v in state)
        ddx, ddz, ddtheta = _accelerations(self.record, xd, zd, theta, theta_d,
                                           float(thrust), float(moment_cmd), float(dist_x),
                                           float(dist_z), float(wind_x), float(wind_z))
        return xd, zd, ddx, ddz, theta_d, ddtheta


def rk4_hold(model, state, t0, thrust, moment, disturbance, step, count, winds=None,
             lag=None):
    """Integrate ``count`` RK4 steps of ``step`` [s] from ``(t0, state)``, command held
    (``rk4_period`` with its forcing evaluated here).

    Parameters
    ----------
    model : LongitudinalModel.
    state : 6-tuple of the body, or with ``lag`` an 8-tuple: the body and the actual
        (F_a [N], Tq_a [N m]).
    t0 : float, s.
    thrust, moment : float, N and N m: the command held over the interval.
    disturbance : ``disturbance(t) -> (dx, dz)`` [m/s^2] evaluated at the RK4 stage times
        (the end of a step once, as the start of the next), or None (no disturbance).
    step : float, s; count : int, number of steps.
    winds : None (still air), or ``count`` tuples (wx0, wz0, wxm, wzm, wx1, wz1) [m/s]:
        the wind at the start, middle and end of each step (``Wind.stages``).
    lag : None, or (1/tau_F, 1/tau_q) [1/s]: the actuator lags (``rk4_period``).

    Returns
    -------
    The final state tuple, of the length of ``state``.
    """
    forcing = np.zeros((count, len(FORCING)))
    if disturbance is not None:
        half = 0.5 * step
        end = disturbance(t0)
        for i in range(count):
            t = t0 + i * step
            middle, new_end = disturbance(t + half), disturbance(t + step)
            forcing[i, :6] = (*end, *middle, *new_end)
            end = new_end
    if winds is not None:
        forcing[:, 6:] = winds
    y = np.zeros(8)
    y[:len(state)] = state
    lagged = lag is not None
    _rk4_period(model.record, y, float(thrust), float(moment), forcing, float(step),
                int(count), np.array(lag if lagged else (0.0, 0.0), dtype=float), lagged)
    return tuple(y[:len(state)].tolist())
