"""Controller-neutral metrics of a transition: what any law's flight can be judged by,
whether or not it tracks the paper's path (swqa-compare, docs/baselines.md).

With altitude h = -Z, airspeed V = |(dX/dt, dZ/dt)| and path angle Gamma of the inertial
velocity (still air; with wind the plant's air data differ, these do not):

- ``altitude_lost``: max(h(0) - h(t), 0) over the flight [m] (analysis.metrics);
- ``time_to_level``: the first t from which, to the end, |V - VN| <= ``speed_band`` and
  |Gamma| < ``gamma_band`` (NaN if the flight never settles) [s]; ``distance_to_level``
  the X travelled by then (NaN likewise) [m];
- ``thrust_integral``: the integral of F dt over the applied periods [N s] (an energy
  proxy: rotor power grows with thrust);
- ``max_thrust_over_weight``, ``min_thrust`` [N], ``alpha_abs_max_deg``, ``stall_time``
  [s] above aero.alpha0, ``final_speed`` [m/s], ``final_gamma_deg`` and ``no_fall``, as
  in analysis.metrics (the project's criterion, against the reference path), with the
  margins to its three limits (``MARGIN_KEYS``).
"""

import math

import numpy as np

from .metrics import scenario_metrics

__all__ = ["transition_metrics", "SPEED_BAND", "GAMMA_BAND_DEG", "NEUTRAL_KEYS", "MARGIN_KEYS"]

SPEED_BAND = 0.5        # [m/s] around the final speed VN
GAMMA_BAND_DEG = 2.0    # [deg] level flight

# The metrics of a comparison table, in its order.
NEUTRAL_KEYS = ("no_fall", "altitude_lost", "alpha_abs_max_deg", "stall_time",
                "time_to_level", "distance_to_level", "thrust_integral",
                "max_thrust_over_weight", "min_thrust", "final_speed", "final_gamma_deg")
# ... and why the no-fall verdict is what it is (margins to its limits, analysis.metrics).
MARGIN_KEYS = ("no_fall_altitude_margin", "no_fall_climb_rate_margin",
               "no_fall_start_altitude_margin")


def _settled_from(ok):
    """Index of the first sample from which ``ok`` holds to the end, or None."""
    if not ok[-1]:
        return None
    bad = np.flatnonzero(~ok)
    return 0 if bad.size == 0 else int(bad[-1]) + 1


def transition_metrics(record, scenario, speed_band=SPEED_BAND, gamma_band_deg=GAMMA_BAND_DEG):
    """The controller-neutral metrics (module docstring) of a FlightRecord of ``scenario``,
    as a flat dict."""
    base = scenario_metrics(record, scenario)
    st, t = record.state, record.t
    speed = np.hypot(st[:, 2], st[:, 3])
    gamma = np.degrees(np.arctan2(-st[:, 3], st[:, 2]))
    settled = _settled_from((np.abs(speed - scenario.path.VN) <= speed_band)
                            & (np.abs(gamma) < gamma_band_deg))
    applied = record.thrust[:-1]
    out = {key: base[key] for key in NEUTRAL_KEYS + MARGIN_KEYS if key in base}
    out.update(
        time_to_level=float(t[settled]) if settled is not None else math.nan,
        distance_to_level=float(st[settled, 0] - st[0, 0]) if settled is not None else math.nan,
        thrust_integral=float(np.sum(applied * np.diff(t))))
    return {key: out[key] for key in NEUTRAL_KEYS + MARGIN_KEYS}
