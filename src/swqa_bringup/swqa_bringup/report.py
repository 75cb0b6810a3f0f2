"""swqa-report: the paper's Fig. 2 and Fig. 3 from one or more bags, and a metrics table.

    swqa-report bags/S1 bags/S2 bags/S3 --out docs/figures [--labels S1 S2 S3]

Reads the bags with the mcap library (no ROS) and writes, in ``--out``:
  fig2a_position.png       -Z vs X, with the reference -Z-bar vs X-bar
  fig2b_output.png         ||y|| vs X-bar,  y = [x^, z^]
  fig2c_output_rate.png    ||dy/dt|| vs X-bar
  fig2d_pitch_error.png    theta = Theta - Theta-bar vs X-bar
  fig3a_forces.png         weight, thrust, lift, drag vs X-bar
  fig3b_pitch_moment.png   nominal Tq-bar and applied Tq vs X-bar
  fig3c_alpha.png          nominal alpha-bar and actual alpha vs X-bar, with +-alpha0
                           (aero.alpha0) where the stall model is on
  fig3d_actuators_wind.png with an actuator model: commanded and actual thrust; with
                           wind: w_x and w_z (an empty panel says neither is on)
  fig2.png, fig3.png       the panels side by side
  metrics.md, metrics.json the flight metrics of each bag (swqa_core.metrics)
One line style per bag, as in the paper (dashed red, dash-dotted blue, solid black, ...).
Each flight's outcome (docs/outcomes.md) is in its legend entry of (a); where a criterion
was broken, (a) and the alpha panel mark the instant it was first crossed.
"""

import argparse
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from swqa_bag.bag_reader import read_bag  # noqa: E402
from swqa_bringup.bag_flight import bag_scenario, flight_record  # noqa: E402
from swqa_core.analysis.metrics import scenario_metrics  # noqa: E402
from swqa_core.errors import SwqaError  # noqa: E402
from swqa_graph import names as topics  # noqa: E402

__all__ = ["main", "load_flight", "PANELS"]

STYLES = [("tab:red", "--"), ("tab:blue", "-."), ("black", "-"), ("tab:green", ":"),
          ("tab:purple", (0, (5, 1, 1, 1))), ("tab:orange", (0, (1, 1)))]
PANELS = ("fig2a_position", "fig2b_output", "fig2c_output_rate", "fig2d_pitch_error",
          "fig3a_forces", "fig3b_pitch_moment", "fig3c_alpha", "fig3d_actuators_wind")


def load_flight(bag, scenario_spec=None):
    """Series of one bag for the figures, and its metrics (from the bag's own scenario)."""
    contents = read_bag(bag)
    scenario = bag_scenario(contents, scenario=scenario_spec)
    name = scenario.name
    model = scenario.model()
    record = flight_record(contents, scenario)
    metrics = scenario_metrics(record, scenario)
    crossings = [(name, metrics[f"{name}_at"]) for name in metrics["criteria"]
                 if math.isfinite(metrics.get(f"{name}_at", math.nan))]
    states = sorted(contents.messages[topics.PLANT_STATE], key=lambda m: m.sequence)
    commands = {m.sequence: m for m in contents.messages.get(topics.COMMAND, [])}
    y, dy = record.output()
    theta = np.array([math.remainder(a - b, 2 * math.pi)
                      for a, b in zip(record.state[:, 4], record.ref["theta"])])
    return {
        "name": name, "metrics": metrics, "weight": model.params.weight, "t": record.t,
        "crossings": crossings,
        "x_ref": record.ref["X"], "x": record.state[:, 0],
        "h": -record.state[:, 1], "h_ref": -record.ref["Z"],
        "y": np.linalg.norm(y, axis=1), "dy": np.linalg.norm(dy, axis=1), "theta": theta,
        "thrust": record.thrust, "lift": np.array([m.lift for m in states]),
        "drag": np.array([m.drag for m in states]),
        "moment_ref": record.ref["moment"],
        "moment": np.array([commands[m.sequence].pitch_moment if m.sequence in commands
                            else np.nan for m in states]),
        "alpha_ref": np.degrees(record.ref["alpha"]),
        "alpha": np.degrees([m.angle_of_attack for m in states]),
        "alpha0": scenario.aero.alpha0 if scenario.aero.model == "stall" else None,
        "commanded_thrust": record.commanded_thrust, "actual_thrust": record.actual_thrust,
        "wind": record.wind,
    }


def _mark_crossings(ax, flight, x, y, color):
    """A cross and the criterion's name where each broken criterion was first crossed."""
    for criterion, when in flight["crossings"]:
        k = int(np.argmin(np.abs(flight["t"] - when)))
        ax.plot(x[k], y[k], "X", color=color, ms=8, mec="black", mew=0.6)
        ax.annotate(f"{criterion} {when:.2f} s", (x[k], y[k]), textcoords="offset points",
                    xytext=(5, 5), fontsize=7, color=color)


def _panel(ax, name, flights, labels):
    for i, (f, label) in enumerate(zip(flights, labels)):
        color, style = STYLES[i % len(STYLES)]
        xr = f["x_ref"]
        if name == "fig2a_position":
            if i == 0:
                ax.plot(xr, f["h_ref"], color="0.6", lw=3, alpha=0.6, label="reference")
            ax.plot(f["x"], f["h"], color=color, ls=style,
                    label=f"{label}: {f['metrics']['outcome']}")
            _mark_crossings(ax, f, f["x"], f["h"], color)
            ax.set(xlabel="X [m]", ylabel="-Z [m]", title="(a) position in the vertical plane")
        elif name == "fig2b_output":
            ax.plot(xr, f["y"], color=color, ls=style, label=label)
            ax.set(xlabel="X-bar [m]", ylabel="||y|| [m]", title="(b) norm of the output y")
        elif name == "fig2c_output_rate":
            ax.plot(xr, f["dy"], color=color, ls=style, label=label)
            ax.set(xlabel="X-bar [m]", ylabel="||dy/dt|| [m/s]", title="(c) norm of dy/dt")
        elif name == "fig2d_pitch_error":
            ax.plot(xr, np.degrees(f["theta"]), color=color, ls=style, label=label)
            ax.set(xlabel="X-bar [m]", ylabel="theta [deg]", title="(d) incremental pitch angle")
        elif name == "fig3a_forces":
            if i == 0:
                ax.plot(xr, np.full_like(xr, f["weight"]), color="tab:red", ls=":", label="weight")
            ax.plot(xr, f["thrust"], color=color, ls="-", label=f"thrust {label}")
            ax.plot(xr, f["lift"], color=color, ls="-.", label=f"lift {label}")
            ax.plot(xr, f["drag"], color=color, ls="--", label=f"drag {label}")
            ax.set(xlabel="X-bar [m]", ylabel="force [N]", title="(a) weight, thrust, lift, drag")
        elif name == "fig3b_pitch_moment":
            ax.plot(xr, f["moment_ref"], color=color, ls=":", label=f"nominal {label}")
            ax.plot(xr, f["moment"], color=color, ls="-", lw=0.8, label=f"applied {label}")
            ax.set(xlabel="X-bar [m]", ylabel="pitch moment [N m]", title="(b) pitch moment input")
        elif name == "fig3c_alpha":
            ax.plot(xr, f["alpha_ref"], color=color, ls=":", label=f"nominal {label}")
            ax.plot(xr, f["alpha"], color=color, ls="-", lw=0.8, label=f"actual {label}")
            _mark_crossings(ax, f, xr, f["alpha"], color)
            if f["alpha0"] is not None:
                for sign in (1, -1):
                    ax.axhline(sign * f["alpha0"], color=color, ls="--", lw=0.6,
                               label=f"+-alpha0 {label}" if sign > 0 else None)
            ax.set(xlabel="X-bar [m]", ylabel="alpha [deg]", title="(c) angle of attack")
        elif name == "fig3d_actuators_wind":
            if f["commanded_thrust"] is not None:
                ax.plot(xr, f["commanded_thrust"], color=color, ls=":", label=f"commanded F {label}")
                ax.plot(xr, f["actual_thrust"], color=color, ls="-", lw=0.8, label=f"actual F {label}")
            if f["wind"] is not None:
                ax.plot(xr, f["wind"][:, 0], color=color, ls="--", label=f"w_x {label}")
                ax.plot(xr, f["wind"][:, 1], color=color, ls="-.", label=f"w_z (down) {label}")
            ax.set(xlabel="X-bar [m]", ylabel="thrust [N] / wind [m/s]",
                   title="(d) actuators and wind (where a model is on)")
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)


def write_figures(flights, labels, out):
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name in PANELS:
        fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=110)
        _panel(ax, name, flights, labels)
        fig.tight_layout()
        fig.savefig(out / f"{name}.png")
        plt.close(fig)
        written.append(out / f"{name}.png")
    for combo, names, shape in (("fig2", PANELS[:4], (2, 2)), ("fig3", PANELS[4:], (2, 2))):
        fig, axes = plt.subplots(*shape, figsize=(12, 8), dpi=100)
        for ax, name in zip(np.ravel(axes), names):
            _panel(ax, name, flights, labels)
        fig.tight_layout()
        fig.savefig(out / f"{combo}.png")
        plt.close(fig)
        written.append(out / f"{combo}.png")
    return written


def metrics_table(flights, labels):
    keys = list(flights[0]["metrics"])
    lines = ["| metric | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
    for key in keys:
        cells = []
        for f in flights:
            v = f["metrics"][key]
            if isinstance(v, (tuple, list)):
                cells.append(", ".join(v) or "-")
            else:
                cells.append(str(v) if isinstance(v, (bool, str)) else f"{v:.6g}")
        lines.append(f"| {key} | " + " | ".join(cells) + " |")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-report", description=__doc__.split("\n\n")[0])
    parser.add_argument("bags", nargs="+")
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--labels", nargs="+", help="one label per bag (default: scenario)")
    parser.add_argument("--scenario", help="read every bag against this scenario instead of "
                        "the one it stores (bags of the old layout)")
    args = parser.parse_args(argv)
    try:
        flights = [load_flight(b, args.scenario) for b in args.bags]
    except (SwqaError, OSError, ValueError, KeyError) as exc:
        print(f"swqa-report: {exc}", file=sys.stderr)
        return 2
    labels = args.labels or [f["name"] for f in flights]
    if len(labels) != len(flights):
        print("swqa-report: give one label per bag", file=sys.stderr)
        return 2
    out = Path(args.out)
    written = write_figures(flights, labels, out)
    (out / "metrics.md").write_text("\n".join(metrics_table(flights, labels)) + "\n")
    (out / "metrics.json").write_text(json.dumps(
        {label: f["metrics"] for label, f in zip(labels, flights)}, indent=2))
    for path in written:
        print(path)
    print(out / "metrics.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
