"""Flight metrics: IAE (V.7), the no-fall criterion, thrust, alpha, final speed and path angle.

The same function evaluates an offline simulation and a flight read back from a bag, so
the two summaries agree by construction when the flights agree.

No-fall criterion (docs/no-fall.md). With altitude h = -Z:
  1. the altitude never drops more than ``altitude_tolerance`` [m] below the reference;
  2. it never descends faster than ``sink_rate_tolerance`` [m/s] (climb rate -dZ/dt);
  3. the altitude never drops below its start by more than ``altitude_tolerance``.
Margins are reported as the distance to each limit (positive: inside). The vertical force
margin min (U - U-bar)/(m g), U = F sin(Theta) + L cos(G) - D sin(G) the upward force and
U-bar = m (g - d2Z-bar/dt2) the upward force the reference needs, is reported as well.
"""

import math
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

    t (n+1,) [s]; state (n+1, 6) plant states; ref {field: (n+1,)} for REF_FIELDS;
    thrust, moment (n+1,) [N], [N m]: the command answering each state (the last one is
    never applied).
    """

    t: np.ndarray
    state: np.ndarray
    ref: dict
    thrust: np.ndarray
    moment: np.ndarray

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
    """Metrics of one flight as a flat dict of floats (angles in degrees where named _deg)."""
    t, st, r = record.t, record.state, record.ref
    y, dy = record.output()
    air = [model.air_data(tuple(s)) for s in st]
    alpha = np.array([a.alpha for a in air])
    speed = np.array([a.speed for a in air])
    gamma = np.array([a.flight_path for a in air])
    lift = np.array([a.lift for a in air])
    drag = np.array([a.drag for a in air])
    applied = slice(0, len(t) - 1)
    thrust = record.thrust[applied]
    weight = model.params.weight
    h, h_ref = -st[:, 1], -r["Z"]
    climb = -st[:, 3]
    upward = (record.thrust * np.sin(st[:, 4]) + lift * np.cos(gamma) - drag * np.sin(gamma))
    upward_ref = model.params.mass * (model.params.gravity - r["Z_ddot"])
    alt_margin = float(np.min(h - h_ref)) + criterion.altitude_tolerance
    rate_margin = float(np.min(climb)) + criterion.sink_rate_tolerance
    start_margin = float(np.min(h - h[0])) + criterion.altitude_tolerance
    late = t >= 0.5
    return {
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
        "final_speed": float(speed[-1]),
        "final_gamma_deg": math.degrees(float(gamma[-1])),
        "altitude_change": float(h[-1] - h[0]),
        "max_position_error": float(np.max(np.linalg.norm(y, axis=1))),
        "duration": float(t[-1] - t[0]),
    }



def scenario_metrics(record, scenario):
    """flight_metrics of a flight of ``scenario``: the plant's aircraft (weight, air data),
    the path's t_N and the scenario's no-fall criterion."""
    return flight_metrics(record, scenario.model(), scenario.path.t_N, scenario.no_fall)
