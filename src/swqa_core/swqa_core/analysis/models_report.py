"""The plant's models in flight: S2 under each model of docs/models.md, and figures.

    python -m swqa_core.analysis.models_report [--update-doc docs/models.md]
                                               [--figures docs/figures]

Flies S2, S2_stall, S2_gust, S2_turbulence, S2_actuators, S2_sensors and S2_real offline,
and S2_turbulence and S2_real again over ten seeds. ``--update-doc`` rewrites the
generated blocks of the document (between ``<!-- BEGIN name -->`` and
``<!-- END name -->``; a test checks they are current); ``--figures`` writes
``models_aero.png``, ``models_dryden.png`` and ``models_flights.png`` there (needs
matplotlib, which the core does not depend on: it is imported only then).
"""

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from ..model.aero import paper_coefficients
from ..model.noise import random_stream
from ..model.wind import DrydenTurbulence
from ..scenario import load_scenario
from ..sim.simulate import simulate
from .docblocks import markdown_table, print_blocks, update_blocks
from .metrics import scenario_metrics

__all__ = ["FLIGHTS", "SEEDS", "compute", "blocks", "figures", "main"]

FLIGHTS = ("S2", "S2_stall", "S2_gust", "S2_turbulence", "S2_actuators", "S2_sensors",
           "S2_real")
SEEDS = tuple(range(10))          # the seed sweep of the random scenarios
_RANDOM = ("S2_turbulence", "S2_real")


def compute():
    """{"flights": {name: (scenario, SimulationResult, metrics)}, "seeds": {name: [metrics
    per seed]}}."""
    flights = {}
    for name in FLIGHTS:
        sc = load_scenario(name)
        res = simulate(sc)
        flights[name] = (sc, res, scenario_metrics(res.record, sc))
    seeds = {}
    for name in _RANDOM:
        seeds[name] = []
        for seed in SEEDS:
            sc = load_scenario(name, {"simulation.seed": seed})
            seeds[name].append(scenario_metrics(simulate(sc).record, sc))
    return {"flights": flights, "seeds": seeds}


def _limited(res):
    """Periods in which each limit acted: clipped F, clipped Tq, rate F, rate Tq."""
    flags = np.array([(p.thrust_clipped, p.moment_clipped, p.thrust_rate_limited,
                       p.moment_rate_limited) for p in res.periods], dtype=bool)
    return flags.sum(axis=0)


def blocks(res):
    """Markdown blocks of docs/models.md, by name."""
    rows = []
    for name, (_, record_res, m) in res["flights"].items():
        thrust = record_res.record.thrust[:-1]
        rows.append([name, f"{m['iae_y']:.4f}", f"{m['iae_dy']:.4f}",
                     m["outcome"], "yes" if m["tracking_ok"] else "NO",
                     f"{m['tracking_altitude_margin']:+.3f}",
                     f"{m['tracking_sink_rate_margin']:+.3f}",
                     f"{m['altitude_loss_margin']:+.3f}",
                     f"{m['alpha_abs_max_deg']:.1f}",
                     f"{max(-m['alpha_min_after_0_5s_deg'], m['alpha_max_after_0_5s_deg']):.1f}",
                     f"{m['stall_time']:.3f}",
                     f"{thrust.min():.2f}", f"{thrust.max():.2f}",
                     f"{m['final_speed']:.3f}", f"{m['final_gamma_deg']:+.2f}"])
    out = {"models_flights": markdown_table(
        ["scenario", "IAE y [m]", "IAE dy [m/s]", "outcome", "tracks the path",
         "altitude vs path [m]", "sink-rate margin [m/s]", "altitude-loss margin [m]",
         "max abs(alpha) [deg]",
         "after 0.5 s [deg]", "abs(alpha) > alpha0 [s]", "min F [N]", "max F [N]", "final V [m/s]",
         "final Gamma [deg]"], rows)}
    rows = []
    for name, (sc, record_res, m) in res["flights"].items():
        wind = (f"[{m['wind_x_min']:+.2f}, {m['wind_x_max']:+.2f}] / "
                f"[{m['wind_z_min']:+.2f}, {m['wind_z_max']:+.2f}]" if "wind_x_min" in m else "-")
        thrust = (f"[{m['commanded_thrust_min']:.2f}, {m['commanded_thrust_max']:.2f}] / "
                  f"[{m['actual_thrust_min']:.2f}, {m['actual_thrust_max']:.2f}]"
                  if "actual_thrust_min" in m else "-")
        f_clip, m_clip, f_rate, m_rate = _limited(record_res)
        error = np.abs(record_res.measured - record_res.record.state).max(axis=0)
        rows.append([name, wind, f"{m['final_airspeed']:.2f}" if "final_airspeed" in m else "-",
                     thrust, f"{f_clip} / {m_clip} / {f_rate} / {m_rate}",
                     f"{error[0]:.3f} / {math.degrees(error[4]):.2f}"])
    out["models_details"] = markdown_table(
        ["scenario", "wind x / z [m/s]", "final airspeed [m/s]",
         "F commanded / actual [N]", "periods clipped F / Tq, rate F / Tq",
         "max measurement error X [m] / Theta [deg]"], rows)
    rows = []
    for name, runs in res["seeds"].items():
        iae = np.array([m["iae_y"] for m in runs])
        margin = np.array([m["tracking_altitude_margin"] for m in runs])
        rows.append([name, f"{len(runs)}",
                     f"{sum(m['outcome'] == 'success' for m in runs)}",
                     f"{sum(m['tracking_ok'] for m in runs)}",
                     f"{np.median(iae):.4f}", f"{iae.max():.4f}", f"{margin.min():+.3f}",
                     f"{max(m['alpha_abs_max_deg'] for m in runs):.1f}",
                     f"{np.median([m['stall_time'] for m in runs]):.3f}"])
    out["models_seeds"] = markdown_table(
        ["scenario", "seeds", "success", "track the path", "median IAE y [m]",
         "max IAE y [m]", "min altitude vs path [m]", "max abs(alpha) [deg]", "median time abs(alpha) > alpha0 [s]"],
        rows)
    return out


def figures(res, directory):
    """Write models_aero.png, models_dryden.png and models_flights.png in ``directory``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scipy.signal import welch

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    sc = load_scenario("S2_stall")
    coef = sc.aircraft.aero.per_radian()
    stall, params = sc.aero.coefficient_function(coef)
    alpha = np.radians(np.linspace(-180.0, 180.0, 1441))
    paper = np.array([paper_coefficients(a, coef) for a in alpha])
    blended = np.array([stall(a, params) for a in alpha])
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for i, (ax, label) in enumerate(zip(axes, ("C_L", "C_D", "C_M"))):
        ax.plot(np.degrees(alpha), paper[:, i], "--", color="tab:blue", label="paper")
        ax.plot(np.degrees(alpha), blended[:, i], color="black", label="stall")
        ax.axvspan(-sc.aero.alpha0, sc.aero.alpha0, color="0.9")
        ax.set(xlabel="alpha [deg]", title=label, xlim=(-180, 180),
               ylim=(-2.5, 2.5) if i < 2 else (-1.0, 1.0))
        ax.grid(alpha=0.3)
    axes[0].legend()
    fig.suptitle(f"Coefficients: paper and stall (alpha0 = {sc.aero.alpha0:g} deg, "
                 f"M = {sc.aero.M:g}/rad, x_cp = {sc.aero.x_cp:g}; shaded |alpha| < alpha0)")
    fig.tight_layout()
    fig.savefig(directory / "models_aero.png", dpi=110)
    plt.close(fig)

    dryden_config = load_scenario("S2_turbulence").wind.dryden
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    # Coarse steps for long series (the discretisation is exact at any step): 97 Welch
    # segments of 4096 s for u, 195 of 205 s for w.
    for comp, (ax, label, dt, duration, nperseg) in enumerate(zip(
            axes, ("u (along X)", "w (along Z)"), (0.5, 0.05), (400000.0, 40000.0), (8192, 4096))):
        turbulence = DrydenTurbulence(dryden_config, dt, random_stream(0, "dryden"))
        series = np.array(turbulence.samples(int(round(duration / dt))))[:, comp]
        f, psd = welch(series, fs=1.0 / dt, nperseg=nperseg)
        omega = 2.0 * np.pi * f[1:]
        form = turbulence.psd(omega)[comp]
        ax.loglog(omega, psd[1:] / (2.0 * np.pi), color="0.6", label="Welch, seed 0")
        ax.loglog(omega, form, color="black", label="Dryden form")
        ax.set(xlabel="omega [rad/s]", ylabel="PSD [(m/s)^2 / (rad/s)]", title=label)
        ax.grid(alpha=0.3, which="both")
        ax.legend()
    fig.suptitle("Sampled Dryden turbulence (light, 10 m) against its form")
    fig.tight_layout()
    fig.savefig(directory / "models_dryden.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    for name, (sc, result, _) in res["flights"].items():
        r = result.record
        style = {"color": "black", "lw": 1.6} if name == "S2" else {"lw": 1.0}
        axes[0, 0].plot(r.t, (-r.state[:, 1]) - (-r.ref["Z"]), label=name, **style)
        axes[0, 1].plot(r.t, np.degrees(r.alpha), **style)
        thrust = r.actual_thrust if r.actual_thrust is not None else r.thrust
        axes[1, 0].plot(r.t, thrust, **style)
        speed = np.hypot(r.state[:, 2], r.state[:, 3])
        ref_speed = np.hypot(r.ref["X_dot"], r.ref["Z_dot"])
        axes[1, 1].plot(r.t, speed - ref_speed, **style)
    alpha0 = res["flights"]["S2"][0].aero.alpha0
    for sign in (1, -1):
        axes[0, 1].axhline(sign * alpha0, color="0.5", ls=":")
    axes[0, 0].set(ylabel="h - h-bar [m]", title="altitude error")
    axes[0, 1].set(ylabel="alpha [deg]", title="angle of attack (plant's air data)",
                   ylim=(-60, 60))
    axes[1, 0].set(xlabel="t [s]", ylabel="F [N]", title="thrust the body feels")
    axes[1, 1].set(xlabel="t [s]", ylabel="V - V-bar [m/s]", title="speed error")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("S2 under each plant model (seed 0)")
    fig.tight_layout()
    fig.savefig(directory / "models_flights.png", dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="models_report", description=__doc__.split("\n\n")[0])
    parser.add_argument("--update-doc", help="rewrite the generated blocks of this markdown file")
    parser.add_argument("--figures", help="write the figures into this directory")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    res = compute()
    out = blocks(res)
    print_blocks(out)
    if args.update_doc:
        update_blocks(args.update_doc, out)
    if args.figures:
        figures(res, args.figures)
    print(f"\n(computed in {time.perf_counter() - started:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
