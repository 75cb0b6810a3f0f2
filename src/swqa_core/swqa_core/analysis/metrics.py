"""Flight metrics: IAE (V.7), the outcome, thrust, alpha, final speed and path angle,
and of the plant's models (docs/models.md): time in stall, wind, commanded and actual thrust.

The same function evaluates an offline simulation and a flight read back from a bag, so
the two summaries agree by construction when the flights agree; and the flights of a
campaign (swqa_core.campaign): a record of F flights has the flight first in every series
((F, n+1, ...)), a stacked model (swqa_core.batch) and gives (F,) arrays per metric.

The outcome of the flight (analysis.outcome, docs/outcomes.md): ``outcome`` (success,
incomplete, lost_control or fell), ``criteria`` (the broken ones) and each criterion's
margin and crossing time, judged from the trajectory alone; and the paper's
path-tracking check ``tracking_ok`` with its margins (not a fall). The vertical force
margin min (U - U-bar)/(m g), U = F sin(Theta) + L cos(G) - D sin(G) the upward force and
U-bar = m (g - d2Z-bar/dt2) the upward force the reference needs, is reported as well;
G there is the flight-path angle of the air-relative velocity (lift and drag act on it).
IAE (V.7) integrates over [0, t_N] only, whatever the flight's duration.
"""

import numpy as np

from ..batch import ARRAY, stack
from .outcome import (OutcomeConfig, TrackingCriterion, classify, classify_flights,
                      outcome_metrics, tracking_metrics)

__all__ = ["flight_metrics", "scenario_metrics", "hover_of"]

def _trapezoid(values, t, until=None):
    """Trapezoidal integral over the last axis of ``values`` sampled at ``t``; with
    ``until`` (a float or (F,) array) over the periods that end by then only."""
    terms = 0.5 * (values[..., 1:] + values[..., :-1]) * np.diff(t)
    if until is not None:
        terms = terms * (t[1:] <= _per_flight(until) * (1.0 + 1e-12))
    return np.sum(terms, axis=-1)


def _per_flight(value):
    """A float, or an (F,) array of flights, as a column against (F, n) series."""
    return np.asarray(value)[..., None]


def _value(x):
    """A float for one flight, the (F,) array for F."""
    x = np.asarray(x)
    return x.item() if x.ndim == 0 else x


def flight_metrics(record, model, t_N, VN, tracking=TrackingCriterion(),
                   outcome=OutcomeConfig(), hover=None):
    """Metrics of one flight as a flat dict of floats (angles in degrees where named _deg);
    of F flights (a record with the flight first, a stacked model and configurations) a
    dict of (F,) arrays. ``outcome`` and ``criteria`` are the class and the broken
    criteria (analysis.outcome.classify): a string and a tuple for one flight, lists of
    them for F.

    ``model`` (LongitudinalModel) gives the weight, the air data and the stall angle
    (``model.aero.alpha0``). Besides the paper's metrics: ``stall_time`` [s], the time
    with |alpha| > alpha0 (each period counted by its starting sample),
    ``alpha_abs_max_deg``; ``altitude_lost`` [m], max(h(0) - h(t), 0); ``sink_rate_max``
    [m/s], the largest dZ/dt (sink over the ground); with a wind series
    ``wind_{x,z}_{min,max}`` [m/s] and ``final_airspeed``; with commanded and actual
    thrust series ``{commanded,actual}_thrust_{min,max}`` [N]. ``final_speed`` and
    ``final_gamma_deg`` are of the inertial velocity (the path's V and Gamma).
    ``hover`` ((V_h [m/s], from [s]), ``hover_of``): the path ends in hover, judged by
    ``hover`` against V_h and the reference's altitude from that time on instead of
    ``level`` (analysis.outcome).
    """
    t, st, r = record.t, record.state, record.ref
    if model.xp is not ARRAY:
        model = stack([model])          # the air data of every sample at once
    y, dy = record.output()
    if record.wind is not None:
        winds = (record.wind[..., 0].T, record.wind[..., 1].T)
    else:
        winds = (0.0, 0.0)
    # Samples along the first axis, flights along the last (the stacked model's).
    air = model.air_data(tuple(st[..., i].T for i in range(6)), winds)
    alpha = record.alpha if record.alpha is not None else air.alpha.T
    gamma, lift, drag = air.flight_path.T, air.lift.T, air.drag.T
    final_speed = np.hypot(st[..., -1, 2], st[..., -1, 3])
    final_gamma = np.arctan2(-st[..., -1, 3], st[..., -1, 2])
    thrust = record.thrust[..., :-1]
    felt = record.actual_thrust if record.actual_thrust is not None else record.thrust
    params = model.params
    weight = params.weight
    h, h_ref = -st[..., 1], -r["Z"]
    upward = (felt * np.sin(st[..., 4]) + lift * np.cos(gamma) - drag * np.sin(gamma))
    upward_ref = _per_flight(params.mass) * (_per_flight(params.gravity) - r["Z_ddot"])
    late = t >= 0.5
    above = np.abs(alpha[..., :-1]) > _per_flight(np.radians(model.aero.alpha0))
    if hover is not None:
        hover = (hover[0], h_ref, hover[1])
    out = outcome_metrics(t, st, alpha, air.speed.T, model.aero.alpha0, VN, outcome, hover)
    out.update(tracking_metrics(t, st, h_ref, tracking))
    out.update({
        "iae_y": _trapezoid(np.linalg.norm(y, axis=-1), t, t_N) / t_N,
        "iae_dy": _trapezoid(np.linalg.norm(dy, axis=-1), t, t_N) / t_N,
        # |e| read as the sum of absolute values: a reading of (V.7), docs/reproduction.md
        "iae_y_l1": _trapezoid(np.abs(y).sum(axis=-1), t, t_N) / t_N,
        "iae_dy_l1": _trapezoid(np.abs(dy).sum(axis=-1), t, t_N) / t_N,
        "vertical_force_margin": np.min((upward - upward_ref)[..., :-1], axis=-1) / weight,
        "max_thrust_over_weight": np.max(thrust, axis=-1) / weight,
        "min_thrust": np.min(thrust, axis=-1),
        "max_thrust": np.max(thrust, axis=-1),
        "alpha_min_deg": np.degrees(np.min(alpha, axis=-1)),
        "alpha_max_deg": np.degrees(np.max(alpha, axis=-1)),
        "alpha_min_after_0_5s_deg": np.degrees(np.min(alpha[..., late], axis=-1)),
        "alpha_max_after_0_5s_deg": np.degrees(np.max(alpha[..., late], axis=-1)),
        "final_speed": final_speed,
        "final_gamma_deg": np.degrees(final_gamma),
        "altitude_change": h[..., -1] - h[..., 0],
        "altitude_lost": np.maximum(np.max(h[..., :1] - h, axis=-1), 0.0),
        "sink_rate_max": np.max(st[..., 3], axis=-1),       # max dZ/dt [m/s], over ground
        "max_position_error": np.max(np.linalg.norm(y, axis=-1), axis=-1),
        "duration": float(t[-1] - t[0]),
        "stall_time": np.sum(np.diff(t) * above, axis=-1),
        "alpha_abs_max_deg": np.degrees(np.max(np.abs(alpha), axis=-1)),
    })
    if record.wind is not None:
        for i, axis in enumerate("xz"):
            out[f"wind_{axis}_min"] = np.min(record.wind[..., i], axis=-1)
            out[f"wind_{axis}_max"] = np.max(record.wind[..., i], axis=-1)
        out["final_airspeed"] = air.speed[-1]
    for name in ("commanded_thrust", "actual_thrust"):
        series = getattr(record, name)
        if series is not None:
            values = series[..., :-1] if name == "commanded_thrust" else series
            out[f"{name}_min"] = np.min(values, axis=-1)
            out[f"{name}_max"] = np.max(values, axis=-1)
    out = {key: _value(value) for key, value in out.items()}
    if st.ndim == 2:
        out["outcome"], out["criteria"] = classify(out)
    else:
        out["outcome"], out["criteria"] = (list(x) for x in zip(
            *classify_flights(out, st.shape[0])))
    return out


def scenario_metrics(record, scenario):
    """flight_metrics of a flight of ``scenario``: the plant's aircraft and aerodynamics
    (weight, air data, stall angle), the path's t_N and V_N (and V_h of a
    back-transition), and the scenario's ``tracking`` and ``outcome`` sections."""
    path = scenario.path
    return flight_metrics(record, scenario.model(), path.t_N, path.VN, scenario.tracking,
                          scenario.outcome, hover_of(path))


def hover_of(path):
    """(V_h [m/s], the time from which hover is judged [s]) of a PathConfig (stacked or
    not) that ends in hover: 0 for a back-transition, the start of the back-transition
    for a mission; None for a take-off."""
    if path.kind == "takeoff":
        return None
    return path.V_h, (path.t_N + path.cruise_time if path.kind == "mission" else 0.0)
