"""Controllers side by side: the same scenarios flown by each law, judged by the
controller-neutral metrics (analysis.transition), as tables and overlaid figures.

``compare(laws, scenarios)`` flies every pair offline; ``sensitivity()`` flies the
baselines with one parameter back to the autopilot's default. Both feed the generated
blocks of docs/baselines.md (``blocks``), which swqa-compare rewrites and a test checks.
Every flight lasts JUDGING_HORIZON (10 s): the path's 5 s, then 5 s of level flight, so a
law slower than the path can still reach level flight before it is judged; IAE (V.7)
stays the path's, over [0, t_N].
"""

import math

import numpy as np

from ..scenario import load_scenario
from ..sim.simulate import simulate
from .docblocks import markdown_table
from .outcome import JUDGING_HORIZON
from .transition import transition_metrics

__all__ = ["LAWS", "SCENARIOS", "SENSITIVITY", "fly", "compare", "sensitivity", "blocks",
           "comparison_figure", "figures"]

LAWS = ("lq", "px4", "ardupilot", "trim")
SCENARIOS = ("S1", "S2", "S2_stall", "S2_gust", "S2_real")

# One baseline parameter back to the autopilot's default, or to another telling value
# (law, key under controller.<law>., value): docs/baselines.md says why each departs.
SENSITIVITY = (
    ("px4", "VT_F_TRANS_DUR", 5.0), ("px4", "MPC_Z_VEL_MAX_UP", 3.0),
    ("px4", "FW_T_HRATE_FF", 0.3), ("px4", "FW_T_SPDWEIGHT", 1.0),
    ("px4", "FW_T_PTCH_DAMP", 0.1), ("px4", "FW_P_TC", 0.4), ("px4", "FW_PSP_OFF", 0.0),
    ("px4", "FW_PR_I", 0.5), ("px4", "transition_start", 0.0),
    ("ardupilot", "transition_start", 0.5), ("ardupilot", "transition_start", 1.0),
    ("ardupilot", "transition_start", 2.0), ("ardupilot", "Q_TAILSIT_ANGLE", 60.0),
    ("ardupilot", "Q_TAILSIT_RAT_FW", 30.0), ("ardupilot", "Q_TAILSIT_RAT_FW", 90.0),
    ("ardupilot", "TECS_PITCH_MAX", 15.0), ("ardupilot", "TECS_PITCH_MAX", 30.0),
    ("ardupilot", "Q_WP_SPEED_UP", 2.5), ("ardupilot", "TECS_SPDWEIGHT", 1.0),
    ("ardupilot", "TECS_CLMB_MAX", 5.0), ("ardupilot", "TECS_PTCH_DAMP", 0.3),
    ("ardupilot", "PTCH2SRV_TCONST", 0.5),
)

_COLUMNS = (("outcome", "outcome", None), ("altitude_lost", "alt. lost [m]", "{:.3f}"),
            ("alpha_abs_max_deg", "max abs alpha [deg]", "{:.1f}"),
            ("stall_time", "t above alpha0 [s]", "{:.2f}"),
            ("time_to_level", "t to 15 m/s, level [s]", "{:.2f}"),
            ("distance_to_level", "X used [m]", "{:.1f}"),
            ("thrust_integral", "int F dt [N s]", "{:.1f}"),
            ("max_thrust_over_weight", "max F/W", "{:.2f}"),
            ("min_thrust", "min F [N]", "{:.2f}"), ("final_speed", "final V [m/s]", "{:.2f}"),
            ("final_gamma_deg", "final Gamma [deg]", "{:.2f}"))


def fly(law, scenario, overrides=None):
    """(Scenario, SimulationResult, transition metrics) of ``law`` flying ``scenario``
    (a name, a path or a resolved Scenario) offline, for JUDGING_HORIZON."""
    base = scenario if hasattr(scenario, "flat") else load_scenario(scenario)
    sc = base.with_values({"controller.law": law, "simulation.duration": JUDGING_HORIZON,
                           **(overrides or {})})
    result = simulate(sc, design=None)
    return sc, result, transition_metrics(result.record, sc)


def compare(laws=LAWS, scenarios=SCENARIOS):
    """{(law, scenario name): (Scenario, SimulationResult, metrics)}."""
    return {(law, str(name)): fly(law, name) for name in scenarios for law in laws}


def sensitivity(scenarios=("S1", "S2"), cases=SENSITIVITY):
    """{(law, key, value, scenario name): metrics} of each one-parameter change."""
    return {(law, key, value, name): fly(law, name, {f"controller.{law}.{key}": value})[2]
            for law, key, value in cases for name in scenarios}


def _cell(key, value, fmt):
    if key == "outcome":
        return value
    return "-" if isinstance(value, float) and math.isnan(value) else fmt.format(value)


def table(results):
    """The comparison table (markdown lines) of ``compare``'s results."""
    rows = [[name, law] + [_cell(k, m[k], fmt) for k, _, fmt in _COLUMNS]
            for (law, name), (_, _, m) in results.items()]
    rows.sort(key=lambda r: (r[0], LAWS.index(r[1]) if r[1] in LAWS else 99))
    return markdown_table(["scenario", "law"] + [label for _, label, _ in _COLUMNS], rows)


def sensitivity_table(results):
    """One row per change: the outcome, the time to level flight, the altitude lost and
    the final speed, in each scenario."""
    cases = sorted({(law, key, value) for law, key, value, _ in results},
                   key=lambda c: (SENSITIVITY.index(c) if c in SENSITIVITY else 99))
    names = sorted({name for *_, name in results})
    rows = []
    for law, key, value in cases:
        cells = []
        for name in names:
            m = results[(law, key, value, name)]
            level = m["time_to_level"]
            cells.append(f"{m['outcome']}: level at "
                         + (f"{level:.2f} s" if not math.isnan(level) else "never")
                         + f", lost {m['altitude_lost']:.2f} m, final V "
                         f"{m['final_speed']:.1f} m/s")
        rows.append([law, f"`{key}` = {value:g}"] + cells)
    return markdown_table(["law", "change"] + names, rows)


def blocks(results, sens):
    """The generated blocks of docs/baselines.md."""
    return {"comparison": table(results), "sensitivity": sensitivity_table(sens)}


def comparison_figure(results, name):
    """The matplotlib Figure of scenario ``name``, the laws of ``results`` overlaid:
    altitude vs X (a dot where level flight was reached), airspeed, angle of attack and
    thrust vs t, each law labelled with its outcome."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(12, 8), dpi=100)
    for (law, n), (sc, res, m) in results.items():
        if n != name:
            continue
        r = res.record
        ax = axes[0, 0]
        if law == "lq":
            ax.plot(r.ref["X"], -r.ref["Z"], color="0.6", lw=3, alpha=0.6, label="path")
        label = f"{law}: {m['outcome']}"
        line, = ax.plot(r.state[:, 0], -r.state[:, 1], label=label)
        level = m["time_to_level"]
        if not math.isnan(level):       # where level flight was reached
            at = int(np.argmin(np.abs(r.t - level)))
            ax.plot(r.state[at, 0], -r.state[at, 1], "o", color=line.get_color(), ms=5)
        axes[0, 1].plot(r.t, np.hypot(r.state[:, 2], r.state[:, 3]), label=label)
        axes[1, 0].plot(r.t, np.degrees(r.alpha), label=label)
        axes[1, 1].plot(r.t, r.thrust, label=label)
    titles = (("X [m]", "-Z [m]", "position"), ("t [s]", "V [m/s]", "airspeed"),
              ("t [s]", "alpha [deg]", "angle of attack"), ("t [s]", "F [N]", "thrust"))
    for ax, (xl, yl, title) in zip(axes.ravel(), titles):
        ax.set(xlabel=xl, ylabel=yl, title=f"{name}: {title}")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    axes[1, 0].set_ylim(-45, 60)
    fig.tight_layout()
    return fig


def figures(results, out):
    """One PNG per scenario (``comparison_figure``); returns the paths written."""
    import matplotlib.pyplot as plt
    from pathlib import Path
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name in sorted({n for _, n in results}):
        fig = comparison_figure(results, name)
        path = out / f"compare_{name}.png"
        fig.savefig(path)
        plt.close(fig)
        written.append(path)
    return written
