"""The limits a flight is judged by: the scenario's ``outcome`` and ``tracking`` sections.

Declarations only (schema sections, so every key is declared once with its unit, range
and description); analysis.outcome applies them to a flown trajectory, and
docs/outcomes.md gives the reasons for each default. A leaf module: it imports the schema
only, so the scenario can list these sections without reaching up to the analysis.
"""

import math
from dataclasses import dataclass

from .schema import ConstraintError, param

__all__ = ["OutcomeConfig", "TrackingCriterion"]


@dataclass(frozen=True)
class OutcomeConfig:
    """The ``outcome`` section: the limits each class is judged by (docs/outcomes.md)."""

    altitude_loss_max: float = param(1.0, "m", "fell: altitude lost below the start", gt=0.0)
    start_height: float = param(math.inf, "m", "fell: height above ground at the start "
                                "(touching the ground is a fall); inf: no ground", gt=0.0,
                                finite=False)
    pitch_rate_max: float = param(360.0, "deg/s", "lost control: largest |dTheta/dt|", gt=0.0)
    pitch_min: float = param(-45.0, "deg", "lost control: lowest pitch Theta")
    pitch_max: float = param(135.0, "deg", "lost control: highest pitch Theta")
    stall_time_max: float = param(0.5, "s", "lost control: longest stall (|alpha| > "
                                  "aero.alpha0) above stall_speed_min", gt=0.0)
    stall_speed_min: float = param(10.0, "m/s", "lost control: airspeed above which a stall "
                                   "counts (the paper's QFE/AFE boundary, II.3)", ge=0.0)
    level_speed_band: float = param(3.0, "m/s", "level flight: |V_a - V_N| at most", gt=0.0)
    level_gamma_band: float = param(5.0, "deg", "level flight: |Gamma| at most", gt=0.0)
    level_alpha_min: float = param(0.0, "deg", "level flight: alpha above (paper: 0)")
    level_alpha_max: float = param(10.0, "deg", "level flight: alpha at most (paper: 10)")
    level_window: float = param(0.5, "s", "level flight: trailing mean of V_a, Gamma and "
                                "alpha over this time (0: instantaneous)", ge=0.0)
    level_dwell: float = param(0.25, "s", "level flight: held at least this long", ge=0.0)
    hover_speed_band: float = param(1.0, "m/s", "hover (back-transition): |V - V_h| at "
                                    "most, V over the ground", gt=0.0)
    hover_pitch_band: float = param(15.0, "deg", "hover (back-transition): |Theta - 90 deg| "
                                    "at most", gt=0.0)
    hover_altitude_band: float = param(1.0, "m", "hover (back-transition): |h - h-bar| at "
                                       "most, h-bar the path's altitude", gt=0.0)
    hover_window: float = param(0.5, "s", "hover: trailing mean of V and Theta over this "
                                "time (0: instantaneous)", ge=0.0)
    hover_dwell: float = param(1.0, "s", "hover: held at least this long", ge=0.0)

    def __post_init__(self):
        if not self.pitch_min < self.pitch_max:
            raise ConstraintError(
                f"outcome.pitch_min ({self.pitch_min:g}) must be below outcome.pitch_max "
                f"({self.pitch_max:g})", ("outcome.pitch_min", "outcome.pitch_max"))
        if not self.level_alpha_min < self.level_alpha_max:
            raise ConstraintError(
                f"outcome.level_alpha_min ({self.level_alpha_min:g}) must be below "
                f"outcome.level_alpha_max ({self.level_alpha_max:g})",
                ("outcome.level_alpha_min", "outcome.level_alpha_max"))


@dataclass(frozen=True)
class TrackingCriterion:
    """The ``tracking`` section: the paper's path-tracking check (not a fall)."""

    altitude_tolerance: float = param(0.5, "m", "altitude below the reference path at most",
                                      gt=0.0)
    sink_rate_tolerance: float = param(0.5, "m/s", "sink rate over the ground at most (the "
                                       "path never descends)", gt=0.0)
