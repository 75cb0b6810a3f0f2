"""Wind: the air mass moves. The ``wind`` section of a scenario.

The wind w = (w_x, w_z) [m/s] is the air's velocity in earth axes (X forward, Z down, so
w_z > 0 is a downdraft). The wing sees the air-relative velocity
v_a = (dX/dt - w_x, dZ/dt - w_z) (``LongitudinalModel``). It is the sum of

  constant  w = (w_x, w_z)
  gust      the 1 - cosine discrete gust, vector amplitude A = (A_x, A_z):
                w(t) = (A/2)(1 - cos(2 pi (t - t_s)/T)) for t_s <= t <= t_s + T, else 0
  dryden    Dryden turbulence in the forms of MIL-HDBK-1797 (those MATLAB's Dryden Wind
            Turbulence Model block documents), u along X and w along Z, at a fixed
            reference airspeed V_t:

                H_u(s) = sigma_u sqrt(2 L_u / (pi V_t)) / (1 + (L_u/V_t) s)
                H_w(s) = sigma_w sqrt(L_w / (pi V_t)) (1 + sqrt(3) (L_w/V_t) s) / (1 + (L_w/V_t) s)^2

            each driven by unit white noise: one-sided power spectral density 1 per rad/s,
            i.e. E[n(t) n(t + tau)] = pi delta(tau), so that the output's variance
            int_0^inf |H(j omega)|^2 d omega is sigma^2.

The defaults are MIL-HDBK-1797's low-altitude light turbulence at h = 10 m (32.8 ft),
W20 = 15 kt: sigma_w = 0.1 W20 = 0.77 m/s, sigma_u = sigma_w / (0.177 + 0.000823 h)^0.4
= 1.46 m/s, L_w = h = 10 m, L_u = h / (0.177 + 0.000823 h)^1.2 = 67 m (h in ft in the
brackets).

The constant and the gust are evaluated at the RK4 stage times (like the disturbance d).
The turbulence is a sampled process: discretised exactly at the plant step h (state space
and Van Loan's method, x_{k+1} = Phi x_k + w_k, w_k ~ N(0, Q_d)), started from its
stationary distribution, and its sample y_k = C x_k is held over the RK4 step
[t_k, t_k + h) (zero-order hold). Stacked (swqa_core.batch), a Wind is the wind of F
flights: (F,) arrays where they differ, each flight with its own random stream.
"""

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..batch import SCALAR
from ..schema import param, section
from .noise import BlockNormals, random_stream

__all__ = ["WindConfig", "GustConfig", "DrydenConfig", "Wind", "DrydenTurbulence",
           "gust_shape", "dryden_state_space", "discretize_white_noise", "WHITE_NOISE_INTENSITY"]

# Unit white noise of the Dryden forms: one-sided PSD 1 per rad/s = intensity pi.
WHITE_NOISE_INTENSITY = math.pi


@dataclass(frozen=True)
class GustConfig:
    """The 1 - cosine discrete gust."""

    amplitude: tuple = param((0.0, 0.0), "m/s", "peak air velocity [A_x, A_z] (earth axes, "
                             "Z down); [0, 0]: no gust", length=2)
    start: float = param(2.0, "s", "start time t_s")
    length: float = param(1.0, "s", "duration T", gt=0.0)


@dataclass(frozen=True)
class DrydenConfig:
    """Dryden turbulence (MIL-HDBK-1797); defaults: light turbulence at 10 m."""

    enabled: bool = param(False, "", "Dryden turbulence on")
    sigma_u: float = param(1.46, "m/s", "rms of u, along X", ge=0.0)
    sigma_w: float = param(0.77, "m/s", "rms of w, along Z", ge=0.0)
    L_u: float = param(67.0, "m", "scale length of u", gt=0.0)
    L_w: float = param(10.0, "m", "scale length of w", gt=0.0)
    airspeed: float = param(10.0, "m/s", "reference airspeed V_t of the forms (fixed: the "
                            "filters are time-invariant)", gt=0.0)


@dataclass(frozen=True)
class WindConfig:
    """The ``wind`` section: the sum of a constant, a gust and turbulence."""

    constant: tuple = param((0.0, 0.0), "m/s", "steady air velocity [w_x, w_z] (earth axes, "
                            "Z down)", length=2)
    gust: GustConfig = section(GustConfig, "1 - cosine discrete gust")
    dryden: DrydenConfig = section(DrydenConfig, "Dryden turbulence (MIL-HDBK-1797)")

    @property
    def active(self):
        """False when the air is still at all times (the paper's plant)."""
        return any(self.constant) or any(self.gust.amplitude) or self.dryden.enabled


def gust_shape(t, start, length, xp=SCALAR):
    """(1 - cos(2 pi (t - t_s)/T)) / 2 for t_s <= t <= t_s + T, else 0: the 1 - cosine gust
    per unit amplitude at ``t`` [s] (``start``, ``length`` [s] may be arrays of flights)."""
    inside = (start <= t) & (t <= start + length)
    return 0.5 * (1.0 - xp.cos(2.0 * math.pi * (t - start) / length)) * inside


def dryden_state_space(sigma_u, sigma_w, L_u, L_w, airspeed):
    """(A (3, 3), B (3, 2), C (2, 3)) of [H_u, H_w] (module docstring): states
    (x_u, x_w1, x_w2), inputs two independent unit white noises, outputs (u, w) [m/s]."""
    tau_u, tau_w = L_u / airspeed, L_w / airspeed
    k_u = sigma_u * math.sqrt(2.0 * L_u / (math.pi * airspeed))
    k_w = sigma_w * math.sqrt(L_w / (math.pi * airspeed))
    a = np.array([[-1.0 / tau_u, 0.0, 0.0],
                  [0.0, 0.0, 1.0],
                  [0.0, -1.0 / tau_w ** 2, -2.0 / tau_w]])
    b = np.array([[1.0 / tau_u, 0.0], [0.0, 0.0], [0.0, 1.0]])
    c = np.array([[k_u, 0.0, 0.0],
                  [0.0, k_w / tau_w ** 2, k_w * math.sqrt(3.0) / tau_w]])
    return a, b, c


def discretize_white_noise(a, b, intensity, dt):
    """(Phi, Q_d) of dx/dt = A x + B n, E[n(t) n(s)^T] = intensity I delta(t - s), sampled
    exactly at ``dt``: x_{k+1} = Phi x_k + w_k, w_k ~ N(0, Q_d),

        Phi = e^(A dt),  Q_d = int_0^dt e^(A s) B intensity B^T e^(A^T s) ds

    by Van Loan's method (1978): e^([[-A, B q B^T], [0, A^T]] dt) = [[., Phi^-1 Q_d], [0, Phi^T]].
    """
    n = a.shape[0]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a
    m[:n, n:] = intensity * b @ b.T
    m[n:, n:] = a.T
    from scipy.linalg import expm     # here, not at import: 0.2 s a process can skip
    e = expm(m * dt)
    phi = e[n:, n:].T
    qd = phi @ e[:n, n:]
    return phi, 0.5 * (qd + qd.T)


@functools.lru_cache(maxsize=64)
def _discretized(L_u, L_w, airspeed, dt):
    """(Phi, Q_d, P, chol(P), chol(Q_d)) of the forms' states at step ``dt`` [s], with
    P = Phi P Phi^T + Q_d the stationary covariance. A and B do not depend on the sigmas
    (only C does), so flights that differ in them share these. Read-only arrays."""
    from scipy.linalg import cholesky, solve_discrete_lyapunov   # see discretize_white_noise
    a, b, _ = dryden_state_space(1.0, 1.0, L_u, L_w, airspeed)
    phi, qd = discretize_white_noise(a, b, WHITE_NOISE_INTENSITY, dt)
    covariance = solve_discrete_lyapunov(phi, qd)
    out = (phi, qd, covariance, cholesky(covariance, lower=True), cholesky(qd, lower=True))
    for array in out:
        array.flags.writeable = False
    return out


class DrydenTurbulence:
    """The sampled Dryden turbulence at step ``dt`` [s], with explicit state.

    ``samples(count)`` returns the next ``count`` samples [(u, w), ...] [m/s] and advances
    the state; ``current()`` is the sample of the next step. The state starts from the
    stationary distribution N(0, P), P = Phi P Phi^T + Q_d, so the variance is sigma^2
    from t = 0. Noise: three N(0, 1) per step from ``rng`` (the first row sets the start).
    """

    xp = SCALAR

    def __init__(self, config, dt, rng):
        self.config = config
        self.dt = float(dt)
        self.a, self.b, self.c = dryden_state_space(config.sigma_u, config.sigma_w,
                                                    config.L_u, config.L_w, config.airspeed)
        self.phi, self.qd, self.covariance, chol_p, chol_qd = _discretized(
            config.L_u, config.L_w, config.airspeed, self.dt)
        self._normals = BlockNormals(rng)
        start = chol_p @ np.array(self._normals.take(3))
        self._x = [float(v) for v in start]
        self._y = tuple(float(v) for v in self.c @ start)      # y_k = C x_k
        # Block-diagonal Phi, C and lower-triangular chol(Q_d) as float constants.
        (p11, _, _), (_, p22, p23), (_, p32, p33) = self.phi.tolist()
        (l11, _, _), (_, l22, _), (_, l32, l33) = chol_qd.tolist()
        c1, c2, c3 = self.c[0, 0], self.c[1, 1], self.c[1, 2]
        self._constants = tuple(float(v) for v in (p11, p22, p23, p32, p33, l11, l22, l32,
                                                   l33, c1, c2, c3))

    def stationary_std(self):
        """(std of u, std of w) [m/s] of the discrete process: sqrt(diag(C P C^T))."""
        return tuple(np.sqrt(np.diag(self.c @ self.covariance @ self.c.T)))

    def psd(self, omega):
        """One-sided PSD [(m/s)^2 / (rad/s)] of (u, w) at ``omega`` (k,) [rad/s] of the
        continuous forms, |C (j omega I - A)^-1 B|^2, as two (k,) arrays."""
        out = []
        for w in np.atleast_1d(omega):
            h = self.c @ np.linalg.solve(1j * w * np.eye(3) - self.a, self.b)
            out.append(np.abs(np.diag(h)) ** 2)
        out = np.array(out)
        return out[:, 0], out[:, 1]

    def current(self):
        """(u, w) [m/s]: the sample held over the next step."""
        return self._y

    def samples(self, count):
        """The next ``count`` samples [(u, w), ...] [m/s], one per step."""
        p11, p22, p23, p32, p33, l11, l22, l32, l33, c1, c2, c3 = self._constants
        x1, x2, x3 = self._x
        y = self._y
        noise = iter(self._normals.take(3 * count))
        out = []
        for n1, n2, n3 in zip(noise, noise, noise):       # three N(0, 1) per step
            out.append(y)
            x1, x2, x3 = (p11 * x1 + l11 * n1,
                          p22 * x2 + p23 * x3 + l22 * n2,
                          p32 * x2 + p33 * x3 + l32 * n2 + l33 * n3)
            y = (c1 * x1, c2 * x2 + c3 * x3)
        self._x = [x1, x2, x3]
        self._y = y
        return out


class Wind:
    """w(t) of a WindConfig for a plant stepping at ``step`` [s]; ``seed``: the scenario's.

    ``at(t)`` is the wind at the plant's current time t; ``stages(t0, count)`` gives the
    winds of the next ``count`` RK4 steps from t0 at their stage times (start, middle,
    end) and advances the turbulence by ``count`` samples.
    """

    xp = SCALAR

    def __init__(self, config, step, seed):
        self.config = config
        self.step = float(step)
        self._constant = tuple(float(v) for v in config.constant)
        g = config.gust
        self._gust = (float(g.amplitude[0]), float(g.amplitude[1]), g.start, g.length) \
            if any(g.amplitude) else None
        self.turbulence = (DrydenTurbulence(config.dryden, step, random_stream(seed, "dryden"))
                           if config.dryden.enabled else None)

    def deterministic(self, t):
        """Constant plus gust at ``t`` [s]: (w_x, w_z) [m/s]."""
        wx, wz = self._constant
        if self._gust is not None:
            ax, az, start, length = self._gust
            shape = gust_shape(t, start, length, self.xp)
            wx, wz = wx + ax * shape, wz + az * shape
        return wx, wz

    def at(self, t):
        """(w_x, w_z) [m/s] at the plant's current time ``t`` [s] (the turbulence sample is
        the one held over the next step)."""
        wx, wz = self.deterministic(t)
        if self.turbulence is not None:
            u, w = self.turbulence.current()
            wx, wz = wx + u, wz + w
        return wx, wz

    def stages(self, t0, count):
        """[(w_x0, w_z0, w_xm, w_zm, w_x1, w_z1), ...] [m/s]: the wind at the start, middle
        and end of each of the next ``count`` RK4 steps of ``step`` from ``t0``."""
        held = (self.turbulence.samples(count) if self.turbulence is not None
                else [(0.0, 0.0)] * count)
        h = self.step
        if self._gust is None or not self.xp.any(     # constant over these steps: no stage
                (self._gust[2] <= t0 + (count + 1) * h)   # in [t_s, t_s + T] (one step spare)
                & (t0 - h <= self._gust[2] + self._gust[3])):
            wx, wz = self._constant
            return [(wx + u, wz + w) * 3 for u, w in held]
        half = 0.5 * h
        deterministic = self.deterministic
        end = deterministic(t0)
        out = []
        for i, (u, w) in enumerate(held):
            t = t0 + i * h
            start, middle, end = end, deterministic(t + half), deterministic(t + h)
            out.append((start[0] + u, start[1] + w, middle[0] + u, middle[1] + w,
                        end[0] + u, end[1] + w))
        return out
