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
[t_k, t_k + h) (zero-order hold). The per-step formulas are kernels (swqa_core.jit) of a
``WIND`` record and a ``TURBULENCE`` state: ``wind_at``, ``wind_stages`` (the winds of
the next RK4 steps, which advance the turbulence) and ``turbulence_samples``; the
normals they use are drawn beforehand from the flight's stream (swqa_core.model.noise).
"""

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..jit import kernel
from ..schema import param, section
from .noise import BlockNormals, random_stream

__all__ = ["WindConfig", "GustConfig", "DrydenConfig", "Wind", "DrydenTurbulence",
           "gust_shape", "dryden_state_space", "discretize_white_noise", "WHITE_NOISE_INTENSITY",
           "WIND", "DRYDEN", "TURBULENCE", "deterministic_wind", "wind_at", "wind_stages",
           "turbulence_step", "turbulence_samples"]

# Unit white noise of the Dryden forms: one-sided PSD 1 per rad/s = intensity pi.
WHITE_NOISE_INTENSITY = math.pi

# The sampled Dryden process x_{k+1} = Phi x_k + chol(Q_d) n_k, y_k = C x_k: the nonzero
# entries of the block-diagonal Phi (Phi11, Phi22, Phi23, Phi32, Phi33), of the
# lower-triangular chol(Q_d) (L11, L22, L32, L33) and of C (C11, C22, C23).
DRYDEN = np.dtype([("phi", float, (5,)), ("noise_gain", float, (4,)), ("output", float, (3,))])
# The wind of one flight: the constant (w_x, w_z) [m/s], the gust (on, amplitude
# (A_x, A_z) [m/s], start t_s [s], length T [s]), the turbulence (on, its DRYDEN).
WIND = np.dtype([("constant", float, (2,)), ("gust", np.bool_), ("gust_amplitude", float, (2,)),
                 ("gust_start", float), ("gust_length", float), ("turbulent", np.bool_),
                 ("dryden", DRYDEN)])
# The state of the turbulence: x (3,) and the sample y = C x (u, w) [m/s] held over the
# next step.
TURBULENCE = np.dtype([("x", float, (3,)), ("y", float, (2,))])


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


@kernel
def gust_shape(t, start, length):
    """(1 - cos(2 pi (t - t_s)/T)) / 2 for t_s <= t <= t_s + T, else 0: the 1 - cosine gust
    per unit amplitude at ``t`` [s] (``start``, ``length`` [s])."""
    if start <= t <= start + length:
        return 0.5 * (1.0 - math.cos(2.0 * math.pi * (t - start) / length))
    return 0.0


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


# -- the formulas ----------------------------------------------------------------------
@kernel
def turbulence_step(dryden, state, n1, n2, n3):
    """The sample (u, w) [m/s] held over the next step, then ``state`` (TURBULENCE)
    advanced one step with the normals n1, n2, n3: x <- Phi x + chol(Q_d) n, y <- C x."""
    p, q, c = dryden["phi"], dryden["noise_gain"], dryden["output"]
    x, y = state["x"], state["y"]
    u, w = y[0], y[1]
    x1, x2, x3 = (p[0] * x[0] + q[0] * n1,
                  p[1] * x[1] + p[2] * x[2] + q[1] * n2,
                  p[3] * x[1] + p[4] * x[2] + q[2] * n2 + q[3] * n3)
    x[0], x[1], x[2] = x1, x2, x3
    y[0], y[1] = c[0] * x1, c[1] * x2 + c[2] * x3
    return u, w


@kernel
def turbulence_samples(dryden, state, normals, out):
    """The next ``count`` = len(out) samples (u, w) [m/s] into ``out`` (count, 2), one per
    step, advancing ``state`` (TURBULENCE) by as many steps with the normals ``normals``
    (3 count,), three per step."""
    for k in range(out.shape[0]):
        out[k, 0], out[k, 1] = turbulence_step(dryden, state, normals[3 * k],
                                               normals[3 * k + 1], normals[3 * k + 2])


@kernel
def deterministic_wind(wind, t):
    """Constant plus gust of the WIND record ``wind`` at ``t`` [s]: (w_x, w_z) [m/s]."""
    wx, wz = wind["constant"][0], wind["constant"][1]
    if wind["gust"]:
        shape = gust_shape(t, wind["gust_start"], wind["gust_length"])
        wx, wz = wx + wind["gust_amplitude"][0] * shape, wz + wind["gust_amplitude"][1] * shape
    return wx, wz


@kernel
def wind_at(wind, state, t):
    """(w_x, w_z) [m/s] at the plant's current time ``t`` [s]: the deterministic wind
    plus the turbulence sample held over the next step (``state``, TURBULENCE)."""
    wx, wz = deterministic_wind(wind, t)
    if wind["turbulent"]:
        wx, wz = wx + state["y"][0], wz + state["y"][1]
    return wx, wz


@kernel
def wind_stages(wind, state, t0, step, normals, out):
    """The wind at the start, middle and end of each of the next ``count`` = len(out)
    RK4 steps of ``step`` [s] from ``t0`` [s], (w_x0, w_z0, w_xm, w_zm, w_x1, w_z1) [m/s]
    into ``out`` (count, 6), advancing the turbulence ``state`` by ``count`` samples
    with the normals ``normals`` (3 count,; unused without turbulence). Over steps that
    no gust can reach (one step spare) the stages are the constant wind."""
    count = out.shape[0]
    turbulent = wind["turbulent"]
    h = step
    start, length = wind["gust_start"], wind["gust_length"]
    still = not wind["gust"] or not (start <= t0 + (count + 1) * h
                                     and t0 - h <= start + length)
    half = 0.5 * h
    end_x, end_z = wind["constant"][0], wind["constant"][1]
    if not still:
        end_x, end_z = deterministic_wind(wind, t0)
    for k in range(count):
        u, w = 0.0, 0.0
        if turbulent:
            u, w = turbulence_step(wind["dryden"], state, normals[3 * k], normals[3 * k + 1],
                                   normals[3 * k + 2])
        if still:
            wx, wz = wind["constant"][0], wind["constant"][1]
            out[k, 0], out[k, 1] = wx + u, wz + w
            out[k, 2], out[k, 3] = wx + u, wz + w
            out[k, 4], out[k, 5] = wx + u, wz + w
            continue
        t = t0 + k * h
        start_x, start_z = end_x, end_z
        middle_x, middle_z = deterministic_wind(wind, t + half)
        end_x, end_z = deterministic_wind(wind, t + h)
        out[k, 0], out[k, 1] = start_x + u, start_z + w
        out[k, 2], out[k, 3] = middle_x + u, middle_z + w
        out[k, 4], out[k, 5] = end_x + u, end_z + w


@kernel
def _turbulence_samples(dryden, states, normals, out):
    turbulence_samples(dryden[0], states[0], normals, out)


@kernel
def _deterministic_wind(winds, t):
    return deterministic_wind(winds[0], t)


@kernel
def _wind_at(winds, states, t):
    return wind_at(winds[0], states[0], t)


@kernel
def _wind_stages(winds, states, t0, step, normals, out):
    wind_stages(winds[0], states[0], t0, step, normals, out)


class DrydenTurbulence:
    """The sampled Dryden turbulence at step ``dt`` [s], with explicit state.

    ``samples(count)`` returns the next ``count`` samples (count, 2) [m/s] and advances
    the state; ``current()`` is the sample of the next step. The state starts from the
    stationary distribution N(0, P), P = Phi P Phi^T + Q_d, so the variance is sigma^2
    from t = 0. Noise: three N(0, 1) per step from ``rng`` (the first row sets the start).
    ``record`` (1,) DRYDEN and ``state`` (1,) TURBULENCE are what the kernels take;
    ``normals`` hands out the stream's values.
    """

    def __init__(self, config, dt, rng):
        self.config = config
        self.dt = float(dt)
        self.a, self.b, self.c = dryden_state_space(config.sigma_u, config.sigma_w,
                                                    config.L_u, config.L_w, config.airspeed)
        self.phi, self.qd, self.covariance, chol_p, chol_qd = _discretized(
            config.L_u, config.L_w, config.airspeed, self.dt)
        self.normals = BlockNormals(rng)
        start = chol_p @ np.array(self.normals.take(3))
        self.state = np.zeros(1, dtype=TURBULENCE)
        self.state[0]["x"] = [float(v) for v in start]
        self.state[0]["y"] = [float(v) for v in self.c @ start]      # y_k = C x_k
        (p11, _, _), (_, p22, p23), (_, p32, p33) = self.phi.tolist()
        (l11, _, _), (_, l22, _), (_, l32, l33) = chol_qd.tolist()
        self.record = np.array([((p11, p22, p23, p32, p33), (l11, l22, l32, l33),
                                 (self.c[0, 0], self.c[1, 1], self.c[1, 2]))], dtype=DRYDEN)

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
        return tuple(self.state[0]["y"].tolist())

    def samples(self, count):
        """The next ``count`` samples (count, 2) [m/s], one per step."""
        out = np.empty((count, 2))
        _turbulence_samples(self.record, self.state, self.normals.take_array(3 * count), out)
        return out


class Wind:
    """w(t) of a WindConfig for a plant stepping at ``step`` [s]; ``seed``: the scenario's.

    ``at(t)`` is the wind at the plant's current time t; ``stages(t0, count)`` gives the
    winds of the next ``count`` RK4 steps from t0 at their stage times (start, middle,
    end) and advances the turbulence by ``count`` samples. ``record`` is the (1,) WIND
    array the kernels take, ``turbulence`` the DrydenTurbulence (None when off), whose
    ``state`` they advance (a zero state without turbulence: ``state``).
    """

    def __init__(self, config, step, seed):
        self.config = config
        self.step = float(step)
        g = config.gust
        self.turbulence = (DrydenTurbulence(config.dryden, step, random_stream(seed, "dryden"))
                           if config.dryden.enabled else None)
        self.state = (self.turbulence.state if self.turbulence is not None
                      else np.zeros(1, dtype=TURBULENCE))
        dryden = (self.turbulence.record[0] if self.turbulence is not None
                  else np.zeros((), dtype=DRYDEN))
        self.record = np.array([(
            tuple(float(v) for v in config.constant), any(g.amplitude),
            tuple(float(a) for a in g.amplitude), float(g.start), float(g.length),
            self.turbulence is not None, dryden)], dtype=WIND)

    def deterministic(self, t):
        """Constant plus gust at ``t`` [s]: (w_x, w_z) [m/s]."""
        return _deterministic_wind(self.record, float(t))

    def at(self, t):
        """(w_x, w_z) [m/s] at the plant's current time ``t`` [s] (the turbulence sample is
        the one held over the next step)."""
        return _wind_at(self.record, self.state, float(t))

    def stages(self, t0, count):
        """[(w_x0, w_z0, w_xm, w_zm, w_x1, w_z1), ...] [m/s]: the wind at the start, middle
        and end of each of the next ``count`` RK4 steps of ``step`` from ``t0``."""
        out = np.empty((count, 6))
        normals = (self.turbulence.normals.take_array(3 * count)
                   if self.turbulence is not None else _NO_NORMALS)
        _wind_stages(self.record, self.state, float(t0), self.step, normals, out)
        return [tuple(row) for row in out.tolist()]


_NO_NORMALS = np.zeros(0)
