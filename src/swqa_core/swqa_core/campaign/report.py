"""The report of a campaign result directory: markdown and figures.

    no-fall rate     k of n flights, with the Wilson score interval at 95 %:
                     (p + z^2/2n -+ z sqrt(p (1 - p)/n + z^2/4n^2)) / (1 + z^2/n),
                     p = k/n, z = 1.959964 (the 97.5 % point of N(0, 1))
    distributions    percentiles 0, 5, 25, 50, 75, 95, 100 of each metric (flights that
                     flew), and their histograms
    worst flights    lowest no-fall margin (the smallest of its three margins) first,
                     with their varied values and failure reasons
    sensitivity      Spearman's rank correlation of each metric with each numeric varied
                     key (the Pearson correlation of the ranks, ties averaged)
    bands            percentiles 5-95, 25-75 and 50 of h - h-bar and alpha over the flights,
                     along the flight
    scatter          the two keys of largest |rank correlation| with the no-fall margin
                     (of a vector scaled as a whole, one element), each flight coloured by
                     its verdict

``write_report(DIR)`` writes DIR/report.md and DIR/report_*.png; ``summary(DIR)`` gives
the numbers (what swqa-campaign prints and docs/campaigns.md shows).
"""

import math
import os
from pathlib import Path

import numpy as np

from ..analysis.docblocks import markdown_table
from .engine import SERIES
from .results import CampaignDirectory

__all__ = ["wilson_interval", "rank_correlation", "summary", "summary_lines", "worst_table",
           "write_report", "figures", "REPORT_METRICS", "Z95"]

Z95 = 1.959963984540054
# The metrics the report shows (engine.METRICS has them all), with units.
REPORT_METRICS = (
    ("no_fall_margin", "m or m/s"), ("no_fall_altitude_margin", "m"),
    ("no_fall_climb_rate_margin", "m/s"), ("iae_y", "m"), ("altitude_lost", "m"),
    ("alpha_abs_max_deg", "deg"), ("stall_time", "s"), ("min_thrust", "N"),
    ("max_thrust", "N"), ("final_speed", "m/s"), ("final_gamma_deg", "deg"))
_MARGINS = ("no_fall_altitude_margin", "no_fall_climb_rate_margin",
            "no_fall_start_altitude_margin")
_PERCENTILES = (0, 5, 25, 50, 75, 95, 100)


def wilson_interval(k, n, z=Z95):
    """(lo, hi) of the Wilson score interval of k successes in n trials (n >= 1)."""
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def _ranks(x):
    from scipy.stats import rankdata
    return rankdata(x)


def rank_correlation(x, y):
    """Spearman's rho of two (n,) arrays (NaN when either is constant or n < 3)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return math.nan
    return float(np.corrcoef(_ranks(x), _ranks(y))[0, 1])


def _columns(directory):
    """(spec, {column: array}, varied numeric columns, varied other columns, series)."""
    out = CampaignDirectory(directory)
    spec, base, _ = out.open()
    table = out.table().to_pydict()
    data = {k: np.array(v, dtype=object if k == "failure" or k == "no_fall" else None)
            for k, v in table.items()}
    varied = [c for d in spec.vary for c in d.columns(base.flat())]
    numeric = [c for c in varied if np.issubdtype(np.asarray(table[c]).dtype, np.number)]
    other = [c for c in varied if c not in numeric]
    margins = np.array([table[m] for m in _MARGINS], dtype=float)
    data["no_fall_margin"] = np.min(margins, axis=0)
    return spec, data, numeric, other, out.series()


def summary(directory):
    """The numbers of the report: a dict with ``flights``, ``flown`` (flights that flew),
    ``no_fall`` (count), ``rate``, ``interval`` (Wilson 95 %), ``failures`` {reason
    kind: count}, ``percentiles`` {metric: [..]}, ``worst`` [rows], ``sensitivity``
    {metric: {key: rho}}, ``influential`` (up to two keys)."""
    spec, data, numeric, other, _ = _columns(directory)
    n = len(data["flight"])
    verdict = np.array([v is True for v in data["no_fall"]])
    failures = {}
    for reason in data["failure"]:
        if reason:
            kind = reason.split(":")[0].split(" at ")[0]
            failures[kind] = failures.get(kind, 0) + 1
    flew = np.isfinite(data["no_fall_margin"])
    percentiles = {m: (np.percentile(data[m][flew], _PERCENTILES).tolist()
                       if flew.any() and np.isfinite(data[m][flew]).all() else None)
                   for m, _ in REPORT_METRICS}
    order = np.argsort(np.where(flew, data["no_fall_margin"], -np.inf), kind="stable")
    worst = [{"flight": int(data["flight"][i]), "no_fall_margin": data["no_fall_margin"][i],
              **{c: data[c][i] for c in numeric + other}, "failure": data["failure"][i]}
             for i in order[:5]]
    sensitivity = {m: {c: rank_correlation(data[c][flew], data[m][flew]) for c in numeric}
                   for m, _ in REPORT_METRICS}
    ranked = []
    for c in sorted((c for c in numeric if np.isfinite(sensitivity["no_fall_margin"][c])),
                    key=lambda c: -abs(sensitivity["no_fall_margin"][c])):
        if all(abs(rank_correlation(data[c], data[r])) < 1.0 - 1e-12 for r in ranked):
            ranked.append(c)        # not one more element of a vector scaled as a whole
    k = int(verdict.sum())
    return {"name": spec.name, "description": spec.description, "flights": n,
            "flown": int(flew.sum()), "no_fall": k, "rate": k / n,
            "interval": wilson_interval(k, n), "failures": failures,
            "percentiles": percentiles, "worst": worst, "sensitivity": sensitivity,
            "influential": ranked[:2], "numeric": numeric, "other": other}


def _fmt(value):
    if isinstance(value, (bool, np.bool_)) or value is None:
        return str(value)
    if isinstance(value, (float, np.floating)):
        return "nan" if not np.isfinite(value) else f"{value:.4g}"
    return str(value)


def summary_lines(s):
    """The headline lines of a summary (swqa-campaign prints them)."""
    lo, hi = s["interval"]
    lines = [f"{s['name']}: {s['flights']} flights, {s['flown']} flew; no fall "
             f"{s['no_fall']}/{s['flights']} = {s['rate']:.1%} (Wilson 95 %: {lo:.1%} - "
             f"{hi:.1%})"]
    if s["failures"]:
        lines.append("failures: " + ", ".join(f"{k} {v}" for k, v in s["failures"].items()))
    if s["worst"]:
        w = s["worst"][0]
        values = ", ".join(f"{c} = {_fmt(w[c])}" for c in s["numeric"] + s["other"])
        lines.append(f"worst: flight {w['flight']} (no-fall margin "
                     f"{_fmt(w['no_fall_margin'])}; {values}) {w['failure']}".rstrip())
    return lines


def worst_table(s, rows=5):
    """Markdown table of the worst flights."""
    keys = s["numeric"] + s["other"]
    return markdown_table(["flight", "no-fall margin", *keys, "failure"],
                          [[w["flight"], _fmt(w["no_fall_margin"]),
                            *(_fmt(w[c]) for c in keys), w["failure"] or "-"]
                           for w in s["worst"][:rows]])


def write_report(directory, prefix="report", figures_dir=None):
    """Write ``prefix``.md and the figures ``prefix``_{distributions,bands,scatter}.png
    into ``directory`` (figures into ``figures_dir`` when given); returns (path of the
    markdown, summary)."""
    directory = Path(directory)
    figures_dir = Path(figures_dir) if figures_dir else directory
    s = summary(directory)
    names = figures(directory, figures_dir, prefix, s)
    lo, hi = s["interval"]
    lines = [f"# Campaign {s['name']}", "", s["description"], "",
             f"- flights: {s['flights']} ({s['flown']} flew)",
             f"- no fall: {s['no_fall']}/{s['flights']} = {s['rate']:.1%}, Wilson 95 % "
             f"interval {lo:.1%} - {hi:.1%}",
             "- failures: " + (", ".join(f"{k} {v}" for k, v in s["failures"].items())
                               or "none"), "", "## Distributions", ""]
    empty = [math.nan] * len(_PERCENTILES)
    lines += markdown_table(["metric", "unit", *(f"p{p}" for p in _PERCENTILES)],
                            [[m, unit, *(_fmt(v) for v in s["percentiles"][m] or empty)]
                             for m, unit in REPORT_METRICS])
    lines += ["", "## Worst flights", ""] + worst_table(s)
    if s["numeric"]:
        lines += ["", "## Sensitivity (Spearman rank correlation)", ""]
        lines += markdown_table(["metric", *s["numeric"]],
                                [[m, *(_fmt(s["sensitivity"][m][c]) for c in s["numeric"])]
                                 for m, _ in REPORT_METRICS])
    lines += ["", "## Figures", ""]
    lines += [f"![{n}]({os.path.relpath(figures_dir / n, directory)})" for n in names]
    path = directory / f"{prefix}.md"
    path.write_text("\n".join(lines) + "\n")
    return path, s


def figures(directory, out, prefix, s=None):
    """Write the report's figures into ``out``; returns their file names."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = s or summary(directory)
    spec, data, numeric, _, series = _columns(directory)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    flew = np.isfinite(data["no_fall_margin"])
    names = []

    fig, axes = plt.subplots(3, 4, figsize=(14, 8.5))
    for ax, (m, unit) in zip(axes.ravel(), REPORT_METRICS):
        values = data[m][flew]
        values = values[np.isfinite(values)]
        if values.size:
            ax.hist(values, bins=30, color="tab:blue", alpha=0.8)
        ax.set(title=m, xlabel=unit)
        ax.grid(alpha=0.3)
    axes.ravel()[-1].axis("off")
    fig.suptitle(f"{s['name']}: distributions over {int(flew.sum())} flights")
    fig.tight_layout()
    names.append(f"{prefix}_distributions.png")
    fig.savefig(out / names[-1], dpi=90)
    plt.close(fig)

    from .engine import SERIES_STEP
    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    for ax, name, label in zip(axes, SERIES, ("h - h-bar [m]", "alpha [deg]")):
        values = series[name][flew] if len(series[name]) else np.zeros((0, 0))
        if values.size:
            t = np.arange(values.shape[1]) * SERIES_STEP
            p = np.nanpercentile(values, [5, 25, 50, 75, 95], axis=0)
            ax.fill_between(t, p[0], p[4], color="tab:blue", alpha=0.2, label="5-95 %")
            ax.fill_between(t, p[1], p[3], color="tab:blue", alpha=0.4, label="25-75 %")
            ax.plot(t, p[2], color="black", lw=1.2, label="median")
        ax.set(xlabel="t [s]", ylabel=label, title=f"{label.split(' [')[0]} along the flight")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    names.append(f"{prefix}_bands.png")
    fig.savefig(out / names[-1], dpi=90)
    plt.close(fig)

    keys = s["influential"]
    if keys:
        fig, ax = plt.subplots(figsize=(6, 4.5))
        x = data[keys[0]].astype(float)
        y = data[keys[1]].astype(float) if len(keys) > 1 else data["no_fall_margin"]
        ok = np.array([v is True for v in data["no_fall"]])
        ax.scatter(x[ok], y[ok], s=12, color="tab:green", label="no fall")
        ax.scatter(x[~ok], y[~ok], s=14, color="tab:red", marker="x", label="fell or failed")
        ax.set(xlabel=keys[0], ylabel=keys[1] if len(keys) > 1 else "no-fall margin",
               title="the most influential keys")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        names.append(f"{prefix}_scatter.png")
        fig.savefig(out / names[-1], dpi=90)
        plt.close(fig)
    return names
