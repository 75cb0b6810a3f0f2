"""Flight metrics: IAE (V.7), the no-fall criterion, thrust, alpha, final speed and path angle,
and of the plant's models (docs/models.md): time in stall, wind, commanded and actual thrust.

The same function evaluates an offline simulation and a flight read back from a bag, so
the two summaries agree by construction when the flights agree.

No-fall criterion (docs/no-fall.md). With altitude h = -Z:
  1. the altitude never drops more than ``altitude_tolerance`` [m] below the reference;
  2. it never descends faster than ``sink_rate_tolerance`` [m/s] (climb rate -dZ/dt);
  3. the altitude never drops below its start by more than ``altitude_tolerance``.
Margins are reported as the distance to each limit (positive: inside). The vertical force
margin min (U - U-bar)/(m g), U = F sin(Theta) + L cos(G) - D sin(G) the upward force and
U-bar = m (g - d2Z-bar/dt2) the upward force the reference needs, is reported as well;
G there is the flight-path angle of the air-relative velocity (lift and drag act on it).
"""

import math
import typing
from dataclasses import dataclass

import numpy as np

from ..schema import param

__all__ = ["NoFallCriterion", "FlightRecord", "flight_metrics", "scenario_metrics", "REF_FIELDS"]

# Reference fields a FlightRecord carries (names of ReferenceSample attributes).
REF_FIELDS = ("X", "Z", "X_dot", "Z_dot", "Z_ddot", "theta", "theta_rate", "frame_angle",
              "alpha", "thrust", "moment", "lift", "drag")


@dataclass(frozen=True)
class NoFallCriterion:
    """The ``no_fall`` section: how much altitude loss and sink rate count as a fall."""

    altitude_tolerance: float = param(0.5, "m", "altitude loss that counts as a fall", gt=0.0)
    sink_rate_tolerance: float = param(0.5, "m/s", "sink rate that counts as a fall", gt=0.0)


@dataclass
class FlightRecord:
    """Samples at the control instants t_0..t_n.

    t (n+1,) [s]; state (n+1, 6) true plant states; ref {field: (n+1,)} for REF_FIELDS;
    thrust, moment (n+1,) [N], [N m]: the command answering each state, as held by the
    actuators (the last one is never applied). Optional series (None: not recorded):
    wind (n+1, 2) [m/s] the wind (w_x, w_z) at each sample (None: still air);
    commanded_thrust (n+1,) [N] as the controller asked; actual_thrust (n+1,) [N] what the
    body felt at each sample (the actuator model's output); alpha (n+1,) [rad] the plant's
    own angle of attack.
    """

    t: np.ndarray
    state: np.ndarray
    ref: dict
    thrust: np.ndarray
    moment: np.ndarray
    wind: typing.Optional[np.ndarray] = None
    commanded_thrust: typing.Optional[np.ndarray] = None
    actual_thrust: typing.Optional[np.ndarray] = None
    alpha: typing.Optional[np.ndarray] = None

    def output(self):
        """y = [x^, z^] (n+1, 2) and dy/dt (n+1, 2) in each sample's frame (III.10)."""
        r = self.ref
        c, s = np.cos(r["frame_angle"]), np.sin(r["frame_angle"])
        ex, ez = self.state[:, 0] - r["X"], self.state[:, 1] - r["Z"]
        evx, evz = self.state[:, 2] - r["X_dot"], self.state[:, 3] - r["Z_dot"]
        y = np.column_stack([c * ex - s * ez, s * ex + c * ez])
        dy = np.column_stack([c * evx - s * evz, s * evx + c * evz])
        return y, dy


def _trapezoid(values, t):
    return float(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(t)))


def flight_metrics(record, model, t_N, criterion=NoFallCriterion()):
    """Metrics of one flight as a flat dict of floats (angles in degrees where named _deg).

    ``model`` (LongitudinalModel) gives the weight, the air data and the stall angle
    (``model.aero.alpha0``). Besides the paper's metrics: ``stall_time`` [s], the time
    with |alpha| > alpha0 (each period counted by its starting sample),
    ``alpha_abs_max_deg``; with a wind series ``wind_{x,z}_{min,max}`` [m/s] and
    ``final_airspeed``; with commanded and actual thrust series
    ``{commanded,actual}_thrust_{min,max}`` [N]. ``final_speed`` and ``final_gamma_deg``
    are of the inertial velocity (the path's V and Gamma).
    """
    t, st, r = record.t, record.state, record.ref
    y, dy = record.output()
    winds = record.wind if record.wind is not None else [(0.0, 0.0)] * len(t)
    air = [model.air_data(tuple(s), tuple(w)) for s, w in zip(st, winds)]
    alpha = record.alpha if record.alpha is not None else np.array([a.alpha for a in air])
    gamma = np.array([a.flight_path for a in air])
    lift = np.array([a.lift for a in air])
    drag = np.array([a.drag for a in air])
    final_speed = math.hypot(st[-1, 2], st[-1, 3])
    final_gamma = math.atan2(-st[-1, 3], st[-1, 2])
    applied = slice(0, len(t) - 1)
    thrust = record.thrust[applied]
    felt = record.actual_thrust if record.actual_thrust is not None else record.thrust
    weight = model.params.weight
    h, h_ref = -st[:, 1], -r["Z"]
    climb = -st[:, 3]
    upward = (felt * np.sin(st[:, 4]) + lift * np.cos(gamma) - drag * np.sin(gamma))
    upward_ref = model.params.mass * (model.params.gravity - r["Z_ddot"])
    alt_margin = float(np.min(h - h_ref)) + criterion.altitude_tolerance
    rate_margin = float(np.min(climb)) + criterion.sink_rate_tolerance
    start_margin = float(np.min(h - h[0])) + criterion.altitude_tolerance
    late = t >= 0.5
    above = np.abs(alpha[applied]) > math.radians(model.aero.alpha0)
    out = {
        "iae_y": _trapezoid(np.linalg.norm(y, axis=1), t) / t_N,
        "iae_dy": _trapezoid(np.linalg.norm(dy, axis=1), t) / t_N,
        # |e| read as the sum of absolute values: a reading of (V.7), docs/reproduction.md
        "iae_y_l1": _trapezoid(np.abs(y).sum(axis=1), t) / t_N,
        "iae_dy_l1": _trapezoid(np.abs(dy).sum(axis=1), t) / t_N,
        "no_fall": bool(alt_margin >= 0 and rate_margin >= 0 and start_margin >= 0),
        "no_fall_altitude_margin": alt_margin,
        "no_fall_climb_rate_margin": rate_margin,
        "no_fall_start_altitude_margin": start_margin,
        "vertical_force_margin": float(np.min((upward - upward_ref)[applied]) / weight),
        "max_thrust_over_weight": float(np.max(thrust) / weight),
        "min_thrust": float(np.min(thrust)),
        "alpha_min_deg": math.degrees(float(np.min(alpha))),
        "alpha_max_deg": math.degrees(float(np.max(alpha))),
        "alpha_min_after_0_5s_deg": math.degrees(float(np.min(alpha[late]))),
        "alpha_max_after_0_5s_deg": math.degrees(float(np.max(alpha[late]))),
        "final_speed": final_speed,
        "final_gamma_deg": math.degrees(final_gamma),
        "altitude_change": float(h[-1] - h[0]),
        "max_position_error": float(np.max(np.linalg.norm(y, axis=1))),
        "duration": float(t[-1] - t[0]),
        "stall_time": float(np.sum(np.diff(t)[above])),
        "alpha_abs_max_deg": math.degrees(float(np.max(np.abs(alpha)))),
    }
    if record.wind is not None:
        for i, axis in enumerate("xz"):
            out[f"wind_{axis}_min"] = float(np.min(record.wind[:, i]))
            out[f"wind_{axis}_max"] = float(np.max(record.wind[:, i]))
        out["final_airspeed"] = float(air[-1].speed)
    for name in ("commanded_thrust", "actual_thrust"):
        series = getattr(record, name)
        if series is not None:
            values = series[applied] if name == "commanded_thrust" else series
            out[f"{name}_min"] = float(np.min(values))
            out[f"{name}_max"] = float(np.max(values))
    return out


def scenario_metrics(record, scenario):
    """flight_metrics of a flight of ``scenario``: the plant's aircraft and aerodynamics
    (weight, air data, stall angle), the path's t_N and the scenario's no-fall criterion."""
    return flight_metrics(record, scenario.model(), scenario.path.t_N, scenario.no_fall)
