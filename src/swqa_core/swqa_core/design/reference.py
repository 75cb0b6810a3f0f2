"""The take-off path (V.1), its positions (II.4), trim values (II.7)-(II.10), partition t_k;
and beside it the back-transition (level flight back to hover, docs/back-transition.md).

``path.kind`` chooses the family. ``takeoff`` is (V.1): V-bar from V_0 up to V_N and
Gamma-bar from pi/2 down to 0 over t_N. ``back_transition`` has (V.1)'s cosine shape the
other way: over t_N (the back-transition's t_B)

    V-bar(t)     = V_N + (V_h - V_N) (1 - cos(pi t / t_N)) / 2
    Gamma-bar(t) = Gamma_end (1 - cos(pi t / t_N)) / 2

from level flight at V_N to the hover speed V_h on the path angle Gamma_end (pi/2: the
take-off flown backwards, a climbing deceleration; 0: a level deceleration), with zero
rates at both ends, held at (V_h, Gamma_end) after t_N; its partition is the take-off's
mirrored, t_k = t_N (1 - (1 - k/N)^e), dense near level flight as the take-off's is (where
A-bar is), its last interval reaching to hover. A back-transition
whose trim is infeasible somewhere (F-bar < 0, abs(alpha-bar) > 90 deg, no trim) is
refused when the path is built (``DesignError`` naming the time and the quantity).

All angles in radians, earth axes with Z down. ``ReferencePath.sample(t)`` returns one
``ReferenceSample``: a pure function of t, so the offline simulation and the reference
node publish identical numbers. ``ReferencePath.tick_samples(simulation)`` are the
samples of a tick clock's ticks, computed once per path and clock (and ``tick_columns``
the same as arrays): what every flight of the path on that clock reads.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..errors import DesignError
from ..schema import param
from .trim import TRIM_METHODS, solve_trim

__all__ = ["PathConfig", "ReferenceSample", "ReferencePath", "PITCH_RATE_MODES",
           "PATH_KINDS", "partition_times", "MESSAGE_FIELDS", "check_feasible"]

PITCH_RATE_MODES = ("paper", "exact")
PATH_KINDS = ("takeoff", "back_transition", "mission")
# [rad] The largest abs(alpha-bar) a trim may have: beyond it the thrust points against
# the flight (and the paper's linear aerodynamics have long stopped meaning anything).
ALPHA_TRIM_MAX = math.pi / 2.0
# Samples of the feasibility check of a back-transition: t_N i / FEASIBILITY_SAMPLES.
FEASIBILITY_SAMPLES = 2000

# Gauss-Legendre nodes and weights on [-1, 1] for the position quadrature.
_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)


@dataclass(frozen=True)
class PathConfig:
    """The path: the take-off (V.1) or the back-transition (``kind``), its partition t_k
    and its trim."""

    t_N: float = param(5.0, "s", "transition time of the path (V.1)", gt=0.0)
    V0: float = param(1.0, "m/s", "initial reference speed", gt=0.0)
    VN: float = param(15.0, "m/s", "final reference speed", gt=0.0)
    N: int = param(10, "-", "number of sub-intervals of the partition t_k", ge=1)
    partition_exponent: float = param(475.0 / 1918.0, "-",
                                      "e in t_k = t_N (k/N)^e (paper: 475/1918)", gt=0.0)
    trim: str = param("small_angle", "", "trim solution: small_angle (II.8) or exact (II.6)",
                      choices=TRIM_METHODS)
    pitch_rate: str = param("paper", "", "reference pitch rate: paper (dGamma/dt) or exact "
                            "(d(Gamma + alpha)/dt)", choices=PITCH_RATE_MODES)
    kind: str = param("takeoff", "", "path family: takeoff (V.1), V0 -> VN; "
                      "back_transition, VN -> V_h, Gamma 0 -> gamma_end, over t_N; or "
                      "mission: take-off, cruise, back-transition (design.mission)",
                      choices=PATH_KINDS)
    V_h: float = param(1.0, "m/s", "back_transition: hover speed at the end of the path",
                       gt=0.0, follows="path.V0")
    gamma_end: float = param(90.0, "deg", "back_transition: path angle at the end (90: "
                             "the take-off reversed, 0: a level deceleration)",
                             ge=0.0, le=90.0)
    cruise_time: float = param(5.0, "s", "mission: level flight at VN between the take-off "
                               "(t_N) and the back-transition", ge=0.0)
    back_time: float = param(10.0, "s", "mission: duration of the back-transition",
                             gt=0.0)
    back_partition_exponent: float = param(0.207, "-", "mission: e of the back-"
                                           "transition's partition", gt=0.0)

    @property
    def back(self):
        """True for a path that ends in hover (a back-transition, a mission)."""
        return self.kind != "takeoff"


def partition_times(config):
    """t_k = t_N (k/N)^e for k = 0..N: (N+1,) ndarray [s] (reading 5 of the notes); for a
    back-transition the mirror image t_N (1 - (1 - k/N)^e), dense near level flight at 0."""
    k = np.arange(config.N + 1, dtype=float)
    if config.kind == "back_transition":
        return config.t_N * (1.0 - ((config.N - k) / config.N) ** config.partition_exponent)
    return config.t_N * (k / config.N) ** config.partition_exponent


@dataclass(frozen=True)
class ReferenceSample:
    """Reference and trim at one instant. SI units, radians, earth axes (Z down)."""

    t: float                 # [s]
    speed: float             # [m/s] V-bar
    gamma: float             # [rad] Gamma-bar
    speed_rate: float        # [m/s^2] dV-bar/dt
    gamma_rate: float        # [rad/s] dGamma-bar/dt
    gamma_accel: float       # [rad/s^2] d2Gamma-bar/dt2
    X: float                 # [m]
    Z: float                 # [m]
    X_dot: float             # [m/s]
    Z_dot: float             # [m/s]
    X_ddot: float            # [m/s^2]
    Z_ddot: float            # [m/s^2]
    theta: float             # [rad] Theta-bar = Gamma-bar + alpha-bar
    theta_rate: float        # [rad/s] dTheta-bar/dt (see PathConfig.pitch_rate)
    theta_accel: float       # [rad/s^2] d2Theta-bar/dt2 used in (II.10)
    alpha: float             # [rad] alpha-bar
    thrust: float            # [N] F-bar
    moment: float            # [N m] Tq-bar (II.10)
    lift: float              # [N] L-bar
    drag: float              # [N] D-bar
    aero_moment: float       # [N m] M-bar
    interval: int            # k: t in (t_k, t_k+1]
    frame_angle: float       # [rad] Theta-bar_k = Theta-bar(t_k), the frame of (III.10)


# ReferenceSample attribute -> field of swqa_msgs/ReferenceState that carries it.
MESSAGE_FIELDS = {
    "t": "t", "speed": "speed", "gamma": "flight_path_angle", "speed_rate": "speed_rate",
    "gamma_rate": "flight_path_rate", "gamma_accel": "flight_path_accel", "X": "x",
    "Z": "z", "X_dot": "x_dot", "Z_dot": "z_dot", "X_ddot": "x_ddot", "Z_ddot": "z_ddot",
    "theta": "pitch", "theta_rate": "pitch_rate", "theta_accel": "pitch_accel",
    "alpha": "angle_of_attack", "thrust": "thrust", "moment": "pitch_moment",
    "lift": "lift", "drag": "drag", "aero_moment": "aero_moment", "interval": "interval",
    "frame_angle": "frame_angle",
}


class ReferencePath:
    """The path (V.1) for one aircraft and PathConfig, with trim and partition."""

    def __init__(self, model, config=PathConfig()):
        self.model = model
        self.config = config
        if config.kind == "back_transition":
            check_feasible(self)
        self.partition = partition_times(config)
        self._frame_angles = [self._theta_bar(tk) for tk in self.partition]
        self._cell = config.t_N / 1000.0
        self._grid = None
        self._ticks = {}          # (control rate, control steps): (samples, columns)

    def _positions(self):
        """Cumulative positions on a grid of 1000 cells, refined by one quadrature of a
        cell in ``position``; computed on first use (the plant needs only t = 0)."""
        if self._grid is None:
            grid_x, grid_z = [0.0], [0.0]
            for j in range(1000):
                dx, dz = self._integral(j * self._cell, (j + 1) * self._cell)
                grid_x.append(grid_x[-1] + dx)
                grid_z.append(grid_z[-1] + dz)
            self._grid = (grid_x, grid_z)
        return self._grid

    # -- path shape (V.1) -----------------------------------------------------------
    def shape(self, t, hold=True):
        """(V, dV/dt, Gamma, dGamma/dt, d2Gamma/dt2) of (V.1) at t [s].

        Held at (V_N, 0, 0, 0, 0) after t_N; ``hold=False`` continues the formulas (for
        the central differences of pitch_rate ``exact`` at the end of the path).
        """
        c = self.config
        if c.kind == "back_transition":
            return self._back_shape(t, hold)
        if hold and t >= c.t_N:
            return c.VN, 0.0, 0.0, 0.0, 0.0
        w = math.pi / c.t_N
        cos_wt = math.cos(w * t)
        sin_wt = math.sin(w * t)
        speed = c.V0 + (c.VN - c.V0) * (1.0 - cos_wt) / 2.0
        speed_rate = math.pi * (c.VN - c.V0) * sin_wt / (2.0 * c.t_N)
        gamma = math.pi / 2.0 - (math.pi / 4.0) * (1.0 - cos_wt)
        gamma_rate = -math.pi ** 2 * sin_wt / (4.0 * c.t_N)
        gamma_accel = -math.pi ** 3 * cos_wt / (4.0 * c.t_N ** 2)
        return speed, speed_rate, gamma, gamma_rate, gamma_accel

    def _back_shape(self, t, hold):
        """The back-transition's (V, dV/dt, Gamma, dGamma/dt, d2Gamma/dt2) at t [s]."""
        c = self.config
        gamma_end = math.radians(c.gamma_end)
        if hold and t >= c.t_N:
            return c.V_h, 0.0, gamma_end, 0.0, 0.0
        w = math.pi / c.t_N
        cos_wt = math.cos(w * t)
        sin_wt = math.sin(w * t)
        speed = c.VN + (c.V_h - c.VN) * (1.0 - cos_wt) / 2.0
        speed_rate = math.pi * (c.V_h - c.VN) * sin_wt / (2.0 * c.t_N)
        gamma = gamma_end * (1.0 - cos_wt) / 2.0
        gamma_rate = math.pi * gamma_end * sin_wt / (2.0 * c.t_N)
        gamma_accel = math.pi ** 2 * gamma_end * cos_wt / (2.0 * c.t_N ** 2)
        return speed, speed_rate, gamma, gamma_rate, gamma_accel

    def _velocity(self, t):
        speed, _, gamma, _, _ = self.shape(t)
        return speed * math.cos(gamma), -speed * math.sin(gamma)

    def _integral(self, a, b):
        half = 0.5 * (b - a)
        mid = 0.5 * (a + b)
        sx = sz = 0.0
        for x, w in zip(_GL_X, _GL_W):
            vx, vz = self._velocity(mid + half * x)
            sx += w * vx
            sz += w * vz
        return half * sx, half * sz

    def position(self, t):
        """(X-bar, Z-bar) [m] from (II.4), starting at the origin at t = 0."""
        c = self.config
        if t <= 0.0:
            return (0.0, 0.0) if t == 0.0 else self._integral(0.0, t)
        grid_x, grid_z = self._positions()
        if t >= c.t_N:
            if c.kind == "back_transition":
                gamma_end = math.radians(c.gamma_end)
                return (grid_x[-1] + c.V_h * math.cos(gamma_end) * (t - c.t_N),
                        grid_z[-1] - c.V_h * math.sin(gamma_end) * (t - c.t_N))
            return grid_x[-1] + c.VN * (t - c.t_N), grid_z[-1]
        j = min(int(t / self._cell), len(grid_x) - 2)
        if t == j * self._cell:      # on the grid (every 200 Hz tick of a 5 s path)
            return grid_x[j], grid_z[j]
        dx, dz = self._integral(j * self._cell, t)
        return grid_x[j] + dx, grid_z[j] + dz

    # -- trim -----------------------------------------------------------------------
    def _alpha_bar(self, t):
        speed, speed_rate, gamma, gamma_rate, _ = self.shape(t, hold=False)
        return solve_trim(self.model, speed, speed_rate, gamma, gamma_rate,
                          self.config.trim)[0]

    def _theta_bar(self, t):
        return self.shape(t)[2] + self._trim_at(t)[0]

    def _trim_at(self, t):
        speed, speed_rate, gamma, gamma_rate, _ = self.shape(t)
        return solve_trim(self.model, speed, speed_rate, gamma, gamma_rate, self.config.trim)

    def _alpha_rates(self, t):
        """(d alpha-bar/dt, d2 alpha-bar/dt2) by central differences (pitch_rate=exact)."""
        if t >= self.config.t_N:
            return 0.0, 0.0
        h = 1e-3
        a_m2, a_m1, a_0, a_p1, a_p2 = (self._alpha_bar(t + i * h) for i in (-2, -1, 0, 1, 2))
        rate = (a_m2 - 8.0 * a_m1 + 8.0 * a_p1 - a_p2) / (12.0 * h)
        accel = (-a_m2 + 16.0 * a_m1 - 30.0 * a_0 + 16.0 * a_p1 - a_p2) / (12.0 * h * h)
        return rate, accel

    # -- partition ------------------------------------------------------------------
    def interval(self, t):
        """k with t in (t_k, t_k+1], k in 0..N-1 (t <= 0 gives 0, t > t_N gives N-1)."""
        tk = self.partition
        for k in range(1, len(tk)):
            if t <= tk[k]:
                return k - 1
        return len(tk) - 2

    def frame_angle(self, k):
        """Theta-bar_k = Theta-bar(t_k) [rad] (reading 6 of the notes)."""
        return self._frame_angles[k]

    # -- the samples of a tick clock --------------------------------------------------
    def tick_samples(self, simulation):
        """The ReferenceSample of each tick t_0..t_n of SimulationConfig ``simulation``
        (t_i = ``simulation.tick_time(i)``), a tuple; computed on first use per clock."""
        return self._on_ticks(simulation)[0]

    def tick_columns(self, simulation):
        """{field: (n+1,) read-only float array} of ``tick_samples`` for every
        ReferenceSample field."""
        return self._on_ticks(simulation)[1]

    def _on_ticks(self, simulation):
        key = (simulation.control_rate, simulation.control_steps)
        if key not in self._ticks:
            samples = tuple(self.sample(simulation.tick_time(i))
                            for i in range(simulation.control_steps + 1))
            columns = {}
            for name in ReferenceSample.__dataclass_fields__:
                column = np.array([getattr(r, name) for r in samples])
                column.flags.writeable = False
                columns[name] = column
            self._ticks[key] = (samples, columns)
        return self._ticks[key]

    # -- one sample -----------------------------------------------------------------
    def sample(self, t):
        """The ReferenceSample at t [s]."""
        speed, speed_rate, gamma, gamma_rate, gamma_accel = self.shape(t)
        alpha, thrust, lift, drag, aero_m = self._trim_at(t)
        if self.config.pitch_rate == "paper":
            theta_rate, theta_accel = gamma_rate, gamma_accel
        else:
            a_rate, a_accel = self._alpha_rates(t)
            theta_rate, theta_accel = gamma_rate + a_rate, gamma_accel + a_accel
        iy = self.model.params.inertia_y
        moment = iy * theta_accel - aero_m - self.model.params.static_margin_arm * lift
        x, z = self.position(t)
        cos_g, sin_g = math.cos(gamma), math.sin(gamma)
        k = self.interval(t)
        return ReferenceSample(
            t=t, speed=speed, gamma=gamma, speed_rate=speed_rate, gamma_rate=gamma_rate,
            gamma_accel=gamma_accel, X=x, Z=z, X_dot=speed * cos_g, Z_dot=-speed * sin_g,
            X_ddot=cos_g * speed_rate - speed * sin_g * gamma_rate,
            Z_ddot=-sin_g * speed_rate - speed * cos_g * gamma_rate,
            theta=gamma + alpha, theta_rate=theta_rate, theta_accel=theta_accel, alpha=alpha,
            thrust=thrust, moment=moment, lift=lift, drag=drag, aero_moment=aero_m,
            interval=k, frame_angle=self._frame_angles[k])


def check_feasible(path):
    """Raise DesignError (one line, naming the time and the quantity) at the first of
    FEASIBILITY_SAMPLES + 1 instants of [0, t_N] where the path's trim is infeasible:
    no trim (the exact solution does not converge, or a value is not finite), F-bar < 0
    (the rotors cannot pull backwards) or abs(alpha-bar) > 90 deg."""
    c = path.config
    where = (f"path.kind {c.kind}, t_N = {c.t_N:g} s, V_N = {c.VN:g} m/s, V_h = "
             f"{c.V_h:g} m/s, gamma_end = {c.gamma_end:g} deg, trim {c.trim}")
    for i in range(FEASIBILITY_SAMPLES + 1):
        t = c.t_N * i / FEASIBILITY_SAMPLES
        try:
            alpha, thrust = path._trim_at(t)[:2]
        except DesignError:
            raise DesignError(f"infeasible path: no trim (the exact trim does not converge) "
                              f"at t = {t:.3f} s ({where})") from None
        if not (math.isfinite(alpha) and math.isfinite(thrust)):
            raise DesignError(f"infeasible path: trim not finite at t = {t:.3f} s ({where})")
        if abs(alpha) > ALPHA_TRIM_MAX:
            raise DesignError(f"infeasible path: trim alpha-bar = {math.degrees(alpha):.2f} deg "
                              f"beyond +-90 deg at t = {t:.3f} s ({where})")
        if thrust < 0.0:
            raise DesignError(f"infeasible path: trim thrust F-bar = {thrust:.3f} N < 0 at "
                              f"t = {t:.3f} s ({where})")
