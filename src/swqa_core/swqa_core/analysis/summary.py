"""Plain-text summary of flight metrics: the outcome first (class, then each criterion
with its margin), then the metrics, beside the paper's Table II where it applies."""

import math

from ..paper_values import PAPER_SCENARIOS, TABLE_II
from .outcome import CRITERIA, OUTCOMES

__all__ = ["format_metrics", "format_outcome", "paper_scenario"]

# Keys that do not change a flight: its labels and how it is judged.
_NOT_FLOWN = ("name", "description", "tracking.", "outcome.")
_CLASS_TITLES = {"fell": "fell", "lost_control": "lost control", "incomplete": "incomplete"}

_ROWS = (
    ("iae_y", "IAE of y = [x^, z^] (V.7)", "m", "{:.5f}"),
    ("iae_dy", "IAE of dy/dt (V.7)", "m/s", "{:.5f}"),
    ("iae_y_l1", "  same, |e| = |x^| + |z^|", "m", "{:.5f}"),
    ("iae_dy_l1", "  same, |e| = |dx^| + |dz^|", "m/s", "{:.5f}"),
    ("tracking_ok", "tracks the path (tracking.*)", "", "{}"),
    ("tracking_altitude_margin", "  altitude margin vs reference", "m", "{:+.4f}"),
    ("tracking_sink_rate_margin", "  sink-rate margin", "m/s", "{:+.4f}"),
    ("vertical_force_margin", "  min (U - U-bar) / (m g)", "-", "{:+.4f}"),
    ("altitude_lost", "altitude lost", "m", "{:.4f}"),
    ("max_thrust_over_weight", "max thrust / weight", "-", "{:.4f}"),
    ("min_thrust", "min thrust", "N", "{:.4f}"),
    ("alpha_min_deg", "alpha min", "deg", "{:.3f}"),
    ("alpha_max_deg", "alpha max", "deg", "{:.3f}"),
    ("alpha_min_after_0_5s_deg", "alpha min after 0.5 s", "deg", "{:.3f}"),
    ("alpha_max_after_0_5s_deg", "alpha max after 0.5 s", "deg", "{:.3f}"),
    ("alpha_abs_max_deg", "max |alpha|", "deg", "{:.3f}"),
    ("stall_time", "time with |alpha| > alpha0 (aero.alpha0)", "s", "{:.3f}"),
    ("commanded_thrust_min", "commanded thrust min", "N", "{:.4f}"),
    ("commanded_thrust_max", "commanded thrust max", "N", "{:.4f}"),
    ("actual_thrust_min", "actual thrust min (actuators)", "N", "{:.4f}"),
    ("actual_thrust_max", "actual thrust max (actuators)", "N", "{:.4f}"),
    ("wind_x_min", "wind w_x min", "m/s", "{:+.3f}"),
    ("wind_x_max", "wind w_x max", "m/s", "{:+.3f}"),
    ("wind_z_min", "wind w_z min (down +)", "m/s", "{:+.3f}"),
    ("wind_z_max", "wind w_z max (down +)", "m/s", "{:+.3f}"),
    ("final_airspeed", "final airspeed", "m/s", "{:.4f}"),
    ("final_speed", "final V", "m/s", "{:.4f}"),
    ("final_gamma_deg", "final Gamma", "deg", "{:.4f}"),
    ("altitude_change", "altitude change", "m", "{:.4f}"),
)


def _flown(flat):
    return {k: v for k, v in flat.items() if not k.startswith(_NOT_FLOWN)}


def paper_scenario(scenario):
    """"S1" or "S2" when ``scenario`` flies exactly one of the paper's flights (every key
    that changes the flight as the paper has it), else None."""
    from ..scenario import load_scenario
    flown = _flown(scenario.flat())
    for name, changes in PAPER_SCENARIOS.items():
        if _flown(load_scenario({}, overrides=changes).flat()) == flown:
            return name
    return None


def format_outcome(metrics):
    """The outcome lines: ``outcome: <class>`` (with the broken criteria), then each
    criterion's margin (unit; '<' marks a broken one) and crossing time, by class."""
    broken = metrics.get("criteria", ())
    lines = [f"outcome: {metrics['outcome']}" + (f" ({', '.join(broken)})" if broken else "")
             + " (docs/outcomes.md)"]
    if "diverged" in broken:
        lines.append(f"  diverged at t = {metrics['diverged_at']:.3f} s")
    for outcome in reversed(OUTCOMES[1:]):
        cells = []
        for c in (c for c in CRITERIA if c.outcome == outcome):
            margin = metrics.get(f"{c.name}_margin", math.nan)
            if not math.isfinite(margin):
                continue
            when = metrics.get(f"{c.name}_at", math.nan)
            cells.append(f"{c.name} {margin:+.3f} {c.unit}" + (" <" if margin < 0 else "")
                         + (f" at {when:.3f} s" if math.isfinite(when) else ""))
        if outcome == "incomplete":
            hover = math.isfinite(metrics.get("hover_margin", math.nan))
            ttl = metrics.get("time_to_hover" if hover else "time_to_level", math.nan)
            cells.append(("time to hover " if hover else "time to level ")
                         + (f"{ttl:.3f} s" if math.isfinite(ttl) else "never"))
        lines.append(f"  {_CLASS_TITLES[outcome] + ':':14s} " + ", ".join(cells))
    return lines


def format_metrics(metrics, scenario=None):
    """Lines of the outcome (``format_outcome``) and of a metric table; the paper's value
    and our relative difference beside it only when ``scenario`` is one of the paper's
    flights (``paper_scenario``)."""
    paper_name = paper_scenario(scenario) if scenario is not None else None
    head = format_outcome(metrics) if "outcome" in metrics else []
    if paper_name is None:
        lines = head + [f"{'metric':34s} {'value':>12s}  unit"]
        for key, label, unit, fmt in _ROWS:
            if key in metrics:
                lines.append(f"{label:34s} {_text(metrics[key], fmt):>12s}  {unit}")
        return lines
    paper = TABLE_II[paper_name]
    lines = head + [f"{'metric':34s} {'ours':>12s} {'paper ' + paper_name:>10s} {'diff':>8s}  unit"]
    for key, label, unit, fmt in _ROWS:
        if key not in metrics:
            continue
        value = metrics[key]
        ref = paper.get(key, paper.get(key.removesuffix("_l1")))
        if ref is not None:
            diff = f"{(value - ref) / ref:+.1%}"
            lines.append(f"{label:34s} {_text(value, fmt):>12s} {ref:>10.5f} {diff:>8s}  {unit}")
        else:
            lines.append(f"{label:34s} {_text(value, fmt):>12s} {'':>10s} {'':>8s}  {unit}")
    return lines


def _text(value, fmt):
    return ("yes" if value else "NO") if isinstance(value, bool) else fmt.format(value)
