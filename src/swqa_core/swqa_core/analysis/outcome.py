"""The outcome of a flight: did it fall, lose control, fail to reach level flight, or
succeed? Judged from the flown trajectory alone, the same for every control law.

Classes, from worst to best (``OUTCOMES`` lists them best first):

    fell           the aircraft lost altitude: h(t) < h(0) - altitude_loss_max at some t
                   (h = -Z), or, with a start height above ground, h(t) < h(0) - start_height
    lost_control   |dTheta/dt| > pitch_rate_max, Theta outside [pitch_min, pitch_max], a
                   stall that persists (|alpha| > aero.alpha0 for longer than
                   stall_time_max while the airspeed is above stall_speed_min), or the
                   state became non-finite (the flight diverged)
    incomplete     level flight not reached and held for level_dwell by the end (a
                   back-transition: hover not reached and held for hover_dwell)
    success        none of the above
    refused        not flown: the scenario or the design was refused (kept in tables,
                   left out of every rate)

Each criterion has a margin (``<name>_margin``), its distance to its limit in the
criterion's unit (positive: inside), and the time it was first crossed (``<name>_at``,
NaN when never; for ``level`` the last instant a hold could have begun). A flight may break several:
its outcome is the worst class among them, and every broken criterion is listed.

Level flight at a sample: the trailing means over level_window [s] of the airspeed V_a,
the path angle Gamma (inertial: level over the ground) and alpha satisfy

    |V_a - V_N| <= level_speed_band,   |Gamma| <= level_gamma_band,
    level_alpha_min < alpha <= level_alpha_max           (the paper's 0 < alpha <= 10 deg)

``time_to_level`` is the first t_L from which this holds without a break for level_dwell
[s]. The margin of ``level`` is the time to spare, (t_end - level_dwell) - t_L, when it was
reached, else the longest hold minus level_dwell (negative). docs/outcomes.md gives the
reasons for each default.

Hover at a sample (a back-transition's end, in place of level flight; ``hover`` of
outcome_metrics): the trailing means over hover_window [s] of the speed V over the
ground and the pitch Theta, and the altitude h against the path's h-bar, satisfy

    |V - V_h| <= hover_speed_band,  |Theta - 90 deg| <= hover_pitch_band,
    |h - h-bar| <= hover_altitude_band

``time_to_hover`` is the first t_H from which this holds for hover_dwell [s]; the
``hover`` margin is defined as ``level``'s. A take-off is judged by ``level`` (no ``hover``
metrics), a back-transition by ``hover`` (``level`` NaN, not judged).

The functions take a FlightRecord of one flight, or of F flights (the flight first in every
series) with a stacked model and configuration: every value is then an (F,) array.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..criteria import OutcomeConfig, TrackingCriterion

__all__ = ["OutcomeConfig", "TrackingCriterion", "Criterion", "CRITERIA", "OUTCOMES",
           "REFUSED", "SEVERITY", "criteria_of", "OUTCOME_EXIT_CODES", "JUDGING_HORIZON", "outcome_metrics", "tracking_metrics", "classify",
           "classify_flights", "criterion_columns"]

OUTCOMES = ("success", "incomplete", "lost_control", "fell")    # best first
REFUSED = "refused"
SEVERITY = {name: i for i, name in enumerate(OUTCOMES)}
# [s] The horizon comparisons fly (swqa-compare, swqa-latency, the shipped campaigns): the
# path's 5 s and 5 s of level flight after it, so a slower flight can reach level flight.
JUDGING_HORIZON = 10.0
# The exit status of swqa-run and swqa-simulate for each class (2: refused, invalid input).
OUTCOME_EXIT_CODES = {"success": 0, "incomplete": 6, "lost_control": 7, "fell": 8}
DIVERGED = "diverged"


@dataclass(frozen=True)
class Criterion:
    """One criterion: its name (the prefix of its ``_margin`` and ``_at`` metrics), the
    class it breaks, the unit of its margin and what breaking it means."""

    name: str
    outcome: str
    unit: str
    text: str
    paths: tuple = ("takeoff", "back_transition")     # path.kind it judges


CRITERIA = (
    Criterion("altitude_loss", "fell", "m", "altitude below the start by more than "
              "outcome.altitude_loss_max"),
    Criterion("ground", "fell", "m", "touched the ground (outcome.start_height)"),
    Criterion("pitch_rate", "lost_control", "deg/s", "|dTheta/dt| above "
              "outcome.pitch_rate_max"),
    Criterion("pitch_attitude", "lost_control", "deg", "Theta outside [outcome.pitch_min, "
              "outcome.pitch_max]"),
    Criterion("stall", "lost_control", "s", "|alpha| > aero.alpha0 for longer than "
              "outcome.stall_time_max above outcome.stall_speed_min"),
    Criterion("level", "incomplete", "s", "level flight not reached and held for "
              "outcome.level_dwell", ("takeoff",)),
    Criterion("hover", "incomplete", "s", "hover not reached and held for "
              "outcome.hover_dwell", ("back_transition",)),
)
_BY_NAME = {c.name: c for c in CRITERIA}


def criteria_of(kind):
    """The criteria that judge a flight of path.kind ``kind``."""
    return tuple(c for c in CRITERIA if kind in c.paths)


def criterion_columns():
    """The metric names of the criteria: ``<name>_margin`` and ``<name>_at`` each."""
    return tuple(f"{c.name}_{part}" for c in CRITERIA for part in ("margin", "at"))


# -- helpers over the last axis (samples), flights first --------------------------------
def _column(value):
    """A float, or an (F,) array of flights, as a column against (F, n) series."""
    return np.asarray(value, dtype=float)[..., None]


def _first_time(broken, t):
    """The first t where ``broken`` (.., n) holds, NaN where it never does."""
    hit = broken.any(axis=-1)
    index = np.argmax(broken, axis=-1)
    return np.where(hit, t[index], np.nan)


def _run_starts(ok):
    """Index of the first sample of the run of True that each sample of ``ok`` (.., n)
    belongs to (meaningless where ``ok`` is False)."""
    n = ok.shape[-1]
    index = np.broadcast_to(np.arange(n), ok.shape)
    breaks = np.where(ok, 0, index + 1)          # a False sample: the next run starts after
    return np.minimum(np.maximum.accumulate(breaks, axis=-1), max(n - 1, 0))


def _trailing_mean(x, t, window):
    """Mean of ``x`` (.., n) over the samples of the last ``window`` [s] (a scalar) up
    to each sample (fewer at the start); ``x`` itself for a window of 0."""
    dt = t[1] - t[0] if len(t) > 1 else 1.0
    count = int(round(window / dt))
    if count <= 1:
        return x
    total = np.cumsum(x, axis=-1)
    lagged = np.zeros_like(total)
    lagged[..., count:] = total[..., :-count]
    used = np.minimum(np.arange(1, x.shape[-1] + 1), count)
    return (total - lagged) / used


def _level(ok, t, dwell):
    """(time_to_level, margin [s], time of the verdict) of the level condition ``ok``."""
    starts = _run_starts(ok)
    held = np.where(ok, t - t[starts], -np.inf)  # how long each run has lasted at a sample
    reached = held >= _column(dwell) - 1e-9
    got = reached.any(axis=-1)
    first = np.argmax(reached, axis=-1)
    time_to_level = np.where(got, t[np.take_along_axis(starts, first[..., None], -1)[..., 0]],
                             np.nan)
    longest = np.max(np.where(np.isfinite(held), held, 0.0), axis=-1)
    margin = np.where(got, (t[-1] - dwell) - time_to_level, longest - dwell)
    return time_to_level, margin, np.where(got, np.nan, t[-1] - dwell)


def _stall(stalled, t, limit):
    """(margin [s], time first crossed) of the stall criterion: each period i
    [t_i, t_i+1] counted as stalled by its starting sample."""
    periods = stalled[..., :-1]
    starts = _run_starts(periods)
    lasted = np.where(periods, t[1:] - t[starts], 0.0)
    longest = lasted.max(axis=-1) if lasted.shape[-1] else np.zeros(lasted.shape[:-1])
    return _column(limit)[..., 0] - longest, _first_time(lasted > _column(limit), t[1:])


# -- the metrics -----------------------------------------------------------------------
def outcome_metrics(t, state, alpha, airspeed, alpha0, VN, config, hover=None):
    """The criteria's margins and crossing times, ``time_to_level`` and ``diverged_at``.

    Parameters
    ----------
    t : (n+1,) ndarray, s. The samples' times.
    state : (n+1, 6) or (F, n+1, 6) ndarray. (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt), earth
        axes, Z down, SI and radians.
    alpha, airspeed : (n+1,) or (F, n+1) ndarray, rad and m/s. Air-relative.
    alpha0 : float or (F,), deg. The plant's stall angle (aero.alpha0).
    VN : float or (F,), m/s. The level-flight speed of the path.
    config : OutcomeConfig (stacked for F flights).
    hover : None for a take-off; for a path that ends in hover (V_h [m/s], float or
        (F,); h-bar [m], (n+1,) or (F, n+1), the path's altitude; the time [s] from
        which hover counts, float or (F,): a mission starts in hover): ``hover`` is
        judged in place of ``level``.

    Returns
    -------
    dict of floats (one flight) or (F,) arrays: ``<criterion>_margin`` and
    ``<criterion>_at`` for each of CRITERIA (``ground``: NaN without a ground; ``level``
    NaN on a back-transition; ``hover`` only there), ``time_to_level`` (and on a
    back-transition ``time_to_hover``) [s] (NaN if never) and ``diverged_at`` [s] (NaN
    if finite).
    """
    c = config
    h = -state[..., 1]
    drop = h - h[..., :1]
    finite = np.isfinite(state).all(axis=-1)
    out = {"diverged_at": _first_time(~finite, t)}
    out["altitude_loss_margin"] = np.min(drop, axis=-1) + c.altitude_loss_max
    out["altitude_loss_at"] = _first_time(drop < -_column(c.altitude_loss_max), t)
    ground = np.isfinite(np.asarray(c.start_height, dtype=float))
    out["ground_margin"] = np.where(ground, np.min(drop, axis=-1) + c.start_height, np.nan)
    out["ground_at"] = np.where(ground, _first_time(drop < -_column(c.start_height), t),
                                  np.nan)
    rate = np.degrees(np.abs(state[..., 5]))
    out["pitch_rate_margin"] = c.pitch_rate_max - np.max(rate, axis=-1)
    out["pitch_rate_at"] = _first_time(rate > _column(c.pitch_rate_max), t)
    pitch = np.degrees(state[..., 4])
    inside = np.minimum(pitch - _column(c.pitch_min), _column(c.pitch_max) - pitch)
    out["pitch_attitude_margin"] = np.min(inside, axis=-1)
    out["pitch_attitude_at"] = _first_time(inside < 0.0, t)
    stalled = (np.abs(alpha) > np.radians(_column(alpha0))) & (
        airspeed > _column(c.stall_speed_min))
    out["stall_margin"], out["stall_at"] = _stall(stalled, t, c.stall_time_max)
    if hover is not None:
        nan = np.full(state.shape[:-2], np.nan)
        out["time_to_level"] = out["level_margin"] = out["level_at"] = nan
        out["time_to_hover"], out["hover_margin"], out["hover_at"] = _hover(
            t, state, h, hover, c)
        return out
    window = float(np.max(c.level_window))
    if np.any(np.asarray(c.level_window) != window):
        raise ValueError("outcome.level_window must be the same for every stacked flight")
    gamma = np.arctan2(-state[..., 3], state[..., 2])
    speed_m, gamma_m, alpha_m = (_trailing_mean(x, t, window) for x in (airspeed, gamma, alpha))
    level = ((np.abs(speed_m - _column(VN)) <= _column(c.level_speed_band))
             & (np.degrees(np.abs(gamma_m)) <= _column(c.level_gamma_band))
             & (alpha_m > np.radians(_column(c.level_alpha_min)))
             & (alpha_m <= np.radians(_column(c.level_alpha_max))))
    out["time_to_level"], out["level_margin"], out["level_at"] = _level(
        level, t, c.level_dwell)
    return out


def _hover(t, state, h, hover, c):
    """(time_to_hover, margin [s], time of the verdict) of the hover condition."""
    speed_h, h_ref, start = hover
    window = float(np.max(c.hover_window))
    if np.any(np.asarray(c.hover_window) != window):
        raise ValueError("outcome.hover_window must be the same for every stacked flight")
    speed = np.hypot(state[..., 2], state[..., 3])
    speed_m, pitch_m = (_trailing_mean(x, t, window) for x in (speed, state[..., 4]))
    hovering = ((np.abs(speed_m - _column(speed_h)) <= _column(c.hover_speed_band))
                & (np.degrees(np.abs(pitch_m - np.pi / 2.0)) <= _column(c.hover_pitch_band))
                & (np.abs(h - h_ref) <= _column(c.hover_altitude_band))
                & (t >= _column(start) - 1e-9))
    return _level(hovering, t, c.hover_dwell)


def tracking_metrics(t, state, h_ref, criterion):
    """The paper's path-tracking check (not a fall): ``tracking_ok`` and the margins
    ``tracking_altitude_margin`` = min (h - h-bar) + altitude_tolerance [m] and
    ``tracking_sink_rate_margin`` = min (-dZ/dt) + sink_rate_tolerance [m/s], with their
    first crossing times. The climb rate is over the ground, as the path is: in moving
    air a climb rate through the air would count an aircraft that holds its altitude in
    an updraft as sinking (docs/outcomes.md)."""
    below = -state[..., 1] - h_ref + _column(criterion.altitude_tolerance)
    sink = -state[..., 3] + _column(criterion.sink_rate_tolerance)
    alt, rate = np.min(below, axis=-1), np.min(sink, axis=-1)
    return {"tracking_ok": (alt >= 0) & (rate >= 0), "tracking_altitude_margin": alt,
            "tracking_altitude_at": _first_time(below < 0, t),
            "tracking_sink_rate_margin": rate,
            "tracking_sink_rate_at": _first_time(sink < 0, t)}


# -- classes ---------------------------------------------------------------------------
def classify(metrics, k=None):
    """(outcome, broken criteria) of one flight of ``metrics`` (flight ``k`` of arrays):
    the worst class of the criteria whose margin is below 0 (a NaN margin is not judged),
    and their names, worst first; ``diverged`` when the state became non-finite."""
    def value(name):
        v = metrics[name]
        return float(v if k is None else v[k])

    if math.isfinite(value("diverged_at")):
        return "lost_control", (DIVERGED,)
    broken = [c for c in CRITERIA if f"{c.name}_margin" in metrics
              and value(f"{c.name}_margin") < 0.0]
    if not broken:
        return "success", ()
    broken.sort(key=lambda c: -SEVERITY[c.outcome])
    return broken[0].outcome, tuple(c.name for c in broken)


def classify_flights(metrics, count):
    """[(outcome, criteria)] of the ``count`` flights of a dict of (F,) metric arrays."""
    return [classify(metrics, k) for k in range(count)]


def describe(criteria, metrics, k=None):
    """One text per broken criterion: its name, margin with unit and crossing time."""
    out = []
    for name in criteria:
        if name == DIVERGED:
            t = metrics["diverged_at"] if k is None else metrics["diverged_at"][k]
            out.append(f"diverged at t = {float(t):.3f} s")
            continue
        c = _BY_NAME[name]
        margin = metrics[f"{name}_margin"] if k is None else metrics[f"{name}_margin"][k]
        when = metrics[f"{name}_at"] if k is None else metrics[f"{name}_at"][k]
        at = f" at t = {float(when):.3f} s" if math.isfinite(float(when)) else ""
        out.append(f"{name} {float(margin):+.3f} {c.unit}{at}")
    return out
