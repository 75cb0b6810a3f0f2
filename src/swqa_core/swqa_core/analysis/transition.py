"""Controller-neutral metrics of a transition: what any law's flight can be judged by,
whether or not it tracks the paper's path (swqa-compare, docs/baselines.md).

- ``outcome`` and ``criteria``: the class of the flight and the criteria it broke
  (analysis.outcome, docs/outcomes.md), with each criterion's margin (``MARGIN_KEYS``);
- ``time_to_level``: when level flight was reached and then held (analysis.outcome) [s],
  NaN if never; ``distance_to_level`` the X travelled by then [m];
- ``altitude_lost``: max(h(0) - h(t), 0) over the flight [m] (analysis.metrics);
- ``thrust_integral``: the integral of F dt over the applied periods [N s] (an energy
  proxy: rotor power grows with thrust);
- ``max_thrust_over_weight``, ``min_thrust`` [N], ``alpha_abs_max_deg``, ``stall_time``
  [s] above aero.alpha0, ``final_speed`` [m/s], ``final_gamma_deg`` as in
  analysis.metrics; ``tracking_ok``, the paper's path-tracking check, for reference.
"""

import math

import numpy as np

from .metrics import scenario_metrics
from .outcome import criteria_of

__all__ = ["transition_metrics", "NEUTRAL_KEYS", "MARGIN_KEYS"]

# The metrics of a comparison table, in its order.
NEUTRAL_KEYS = ("outcome", "criteria", "altitude_lost", "alpha_abs_max_deg", "stall_time",
                "time_to_level", "distance_to_level", "thrust_integral",
                "max_thrust_over_weight", "min_thrust", "final_speed", "final_gamma_deg",
                "tracking_ok")
# ... and why the outcome is what it is (the margin of each criterion, analysis.outcome).
MARGIN_KEYS = tuple(f"{c.name}_margin" for c in criteria_of("takeoff"))   # take-offs


def transition_metrics(record, scenario):
    """The controller-neutral metrics (module docstring) of a FlightRecord of ``scenario``,
    as a flat dict."""
    base = scenario_metrics(record, scenario)
    st, t = record.state, record.t
    level = base["time_to_level"]
    if math.isfinite(level):
        at = int(np.argmin(np.abs(t - level)))
        distance = float(st[at, 0] - st[0, 0])
    else:
        distance = math.nan
    out = dict(base, distance_to_level=distance,
               thrust_integral=float(np.sum(record.thrust[:-1] * np.diff(t))))
    return {key: out[key] for key in NEUTRAL_KEYS + MARGIN_KEYS}
