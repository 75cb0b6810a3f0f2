"""The report of a campaign result directory: markdown and figures, made for decisions.

    outcome rates    k of n flown flights per class (analysis.outcome: success,
                     incomplete, lost_control, fell), with the Wilson score interval at
                     95 %: (p + z^2/2n -+ z sqrt(p (1 - p)/n + z^2/4n^2)) / (1 + z^2/n),
                     p = k/n, z = 1.959964; for a class with no event, the one-sided 95 %
                     upper bound 1 - 0.05^(1/n) (Clopper-Pearson). Refused flights (the
                     scenario or the design refused before flying) are counted apart and
                     left out of every rate.
    reasons          how often each criterion broke (a flight may break several)
    per bin          the rates per bin of each varied key: quartiles of a continuous key,
                     each value of a grid or a choice (of a vector scaled as a whole, its
                     first varying element)
    failed flights   every flight that did not succeed, with its outcome, the criteria it
                     broke (margin and crossing time) and its varied values
    per criterion    the five flights closest to (or furthest beyond) each criterion's
                     limit, ranked by that criterion's margin alone (margins of different
                     criteria have different units and are never mixed)
    distributions    percentiles 0, 5, 25, 50, 75, 95, 100 of the margins and metrics
    sensitivity      Spearman's rank correlation of each numeric varied key with each
                     margin, with its 95 % interval from Fisher's z (standard error
                     1.06 / sqrt(n - 3), Fieller, Hartley and Pearson 1957)
    figures          histograms of each varied key for successful and failed flights;
                     the 5-95 / 25-75 / 50 % bands of h - h(0), h - h-bar and alpha along
                     the flight; the two keys most correlated with failure, coloured by
                     outcome

``write_report(DIR)`` writes DIR/report.md and DIR/report_*.png; ``summary(DIR)`` gives
the numbers (what swqa-campaign prints and docs/campaigns.md shows).
"""

import math
import os
from pathlib import Path

import numpy as np

from ..analysis.docblocks import markdown_table
from ..analysis.outcome import CRITERIA, OUTCOMES, REFUSED
from .engine import SERIES, SERIES_STEP
from .results import CampaignDirectory

__all__ = ["wilson_interval", "upper_bound_no_events", "ranks", "rank_correlation", "summary",
           "summary_lines", "rates_table", "write_report", "figures", "REPORT_METRICS",
           "Z95", "rate", "rate_text", "mcnemar_exact"]

Z95 = 1.959963984540054
# The metrics of the distributions table, with units.
REPORT_METRICS = (
    ("altitude_loss_margin", "m"), ("pitch_rate_margin", "deg/s"),
    ("pitch_attitude_margin", "deg"), ("stall_margin", "s"), ("level_margin", "s"),
    ("time_to_level", "s"), ("tracking_altitude_margin", "m"),
    ("tracking_sink_rate_margin", "m/s"), ("iae_y", "m"), ("altitude_lost", "m"),
    ("alpha_abs_max_deg", "deg"), ("stall_time", "s"), ("min_thrust", "N"),
    ("max_thrust", "N"), ("final_speed", "m/s"), ("final_gamma_deg", "deg"))
_PERCENTILES = (0, 5, 25, 50, 75, 95, 100)
_TEXT = ("outcome", "criteria", "reasons", "tracking_ok")
_BINS = 4


def wilson_interval(k, n, z=Z95):
    """(lo, hi) of the Wilson score interval of k successes in n trials (n >= 1)."""
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def upper_bound_no_events(n, confidence=0.95):
    """The one-sided upper bound of a probability with 0 events in n trials:
    1 - (1 - confidence)^(1/n) (Clopper-Pearson; about 3/n at 95 %)."""
    return 1.0 - (1.0 - confidence) ** (1.0 / n)


def ranks(x):
    """The ranks 1..n of the (n,) array ``x``, tied values sharing the mean of their
    ranks (scipy.stats.rankdata's "average"; numpy here: scipy.stats costs a process 1.1 s
    to import, longer than a campaign of 1000 flights takes to fly)."""
    x = np.asarray(x)
    order = np.argsort(x, kind="stable")
    ordered = x[order]
    first = np.r_[True, ordered[1:] != ordered[:-1]]      # a run of equal values starts
    starts = np.flatnonzero(first)
    ends = np.r_[starts[1:], len(x)]
    out = np.empty(len(x))
    out[order] = ((starts + 1 + ends) / 2.0)[np.cumsum(first) - 1]
    return out


def rank_correlation(x, y):
    """Spearman's rho of two (n,) arrays and its 95 % interval (Fisher's z, standard
    error 1.06 / sqrt(n - 3)): (rho, lo, hi); NaNs when either is constant or n < 4."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    if len(x) < 4 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return math.nan, math.nan, math.nan
    rho = float(np.corrcoef(ranks(x), ranks(y))[0, 1])
    z, half = math.atanh(max(min(rho, 1 - 1e-15), -1 + 1e-15)), Z95 * 1.06 / math.sqrt(len(x) - 3)
    return rho, math.tanh(z - half), math.tanh(z + half)


def mcnemar_exact(b, c):
    """Two-sided exact McNemar p-value of ``b`` and ``c`` discordant pairs (the flights
    one of two designs saves and the other loses): twice the binomial(b + c, 1/2) tail
    at min(b, c), at most 1; 1 without a discordant pair."""
    n = b + c
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, i) for i in range(min(b, c) + 1)) / 2.0 ** n
    return min(1.0, 2.0 * tail)


def rate(k, n):
    """{count, n, rate, interval, upper} of k events in n flown flights (upper: the
    one-sided 95 % bound, when k = 0)."""
    if n == 0:
        return {"count": k, "n": 0, "rate": math.nan, "interval": (math.nan, math.nan),
                "upper": math.nan}
    return {"count": k, "n": n, "rate": k / n, "interval": wilson_interval(k, n),
            "upper": upper_bound_no_events(n) if k == 0 else None}


def _columns(directory):
    """(spec, {column: array}, varied numeric columns, varied other columns, the
    CampaignDirectory (its ``series()``: the figures' bands), {varied column: its
    Distribution kind}). The numbers need only the table: a directory pruned to its
    tables (chunks/*.parquet) has them all."""
    out = CampaignDirectory(directory)
    spec, base, _ = out.open()
    table = out.table().to_pydict()
    data = {k: np.array(v, dtype=object if k in _TEXT else None) for k, v in table.items()}
    kinds = {c: d.kind for d in spec.vary for c in d.columns(base.flat())}
    numeric = [c for c in kinds if np.issubdtype(np.asarray(table[c]).dtype, np.number)]
    other = [c for c in kinds if c not in numeric]
    return spec, data, numeric, other, out, kinds


def _bins(values, kind):
    """[(label, mask)] of the bins of one varied key's values over the flown flights:
    each value of a grid or a choice, else the quartiles."""
    if kind in ("grid", "choice") or not np.issubdtype(values.dtype, np.number):
        labels = sorted({_fmt(v) for v in values})
        texts = np.array([_fmt(v) for v in values], dtype=object)
        return [(label, texts == label) for label in labels]
    edges = np.unique(np.quantile(values, np.linspace(0, 1, _BINS + 1)))
    out = []
    for i in range(len(edges) - 1):
        last = i == len(edges) - 2
        mask = (values >= edges[i]) & ((values <= edges[i + 1]) if last else
                                       (values < edges[i + 1]))
        out.append((f"[{_fmt(edges[i])}, {_fmt(edges[i + 1])}{']' if last else ')'}", mask))
    return out


def summary(directory):
    """The numbers of the report (module docstring), as a dict: ``flights``, ``flown``,
    ``refused`` (count) and ``refusals`` {why: count}; ``rates`` {class: _rate};
    ``reasons`` {criterion: count}; ``bins`` {key: [(label, {class: _rate})]};
    ``failed`` [rows]; ``ranking`` {criterion: [rows]}; ``percentiles`` {metric: [..]};
    ``sensitivity`` {margin: {key: (rho, lo, hi)}}; ``influential`` (up to two keys)."""
    spec, data, numeric, other, _, kinds = _columns(directory)
    n = len(data["flight"])
    outcome = data["outcome"]
    flew = outcome != REFUSED
    flown = int(flew.sum())
    refusals = {}
    for reasons in data["reasons"][~flew]:
        kind = reasons.split(":")[0]
        refusals[kind] = refusals.get(kind, 0) + 1
    rates = {c: rate(int((outcome[flew] == c).sum()), flown) for c in OUTCOMES}
    reasons = {}
    for criteria in data["criteria"][flew]:
        for name in filter(None, criteria.split(",")):
            reasons[name] = reasons.get(name, 0) + 1
    distinct = []       # one column of a vector scaled as a whole; none that is constant
    for c in numeric:
        values = data[c].astype(float)
        if np.ptp(values) > 0 and all(abs(rank_correlation(values, data[r])[0]) < 1 - 1e-12
                                      for r in distinct):
            distinct.append(c)
    bins = {}
    for c in distinct + other:
        rows = []
        for label, mask in _bins(data[c][flew], kinds[c]):
            got = outcome[flew][mask]
            rows.append((label, {k: rate(int((got == k).sum()), int(mask.sum()))
                                 for k in OUTCOMES}))
        bins[c] = rows
    varied = numeric + other
    failed = [{"flight": int(data["flight"][i]), "outcome": outcome[i],
               "reasons": data["reasons"][i], **{c: data[c][i] for c in varied}}
              for i in np.flatnonzero(flew & (outcome != "success"))]
    judged = _judged(data, flew)
    ranking = {}
    for crit in judged:
        margin = data[f"{crit.name}_margin"].astype(float)
        ok = flew & np.isfinite(margin)
        order = np.flatnonzero(ok)[np.argsort(margin[ok], kind="stable")][:5]
        ranking[crit.name] = [{"flight": int(data["flight"][i]), "margin": margin[i],
                               "at": float(data[f"{crit.name}_at"][i]),
                               "outcome": outcome[i], **{c: data[c][i] for c in varied}}
                              for i in order]
    percentiles = {}
    for m, _ in REPORT_METRICS:
        values = data[m][flew].astype(float)
        values = values[np.isfinite(values)]
        percentiles[m] = np.percentile(values, _PERCENTILES).tolist() if values.size else None
    margins = [f"{c.name}_margin" for c in judged]
    sensitivity = {m: {c: rank_correlation(data[c][flew], data[m][flew]) for c in distinct}
                   for m in margins}
    failing = (outcome[flew] != "success").astype(float)
    against_failure = {c: rank_correlation(data[c][flew], failing)[0] for c in distinct}
    ranked = sorted((c for c in distinct if math.isfinite(against_failure[c])),
                    key=lambda c: -abs(against_failure[c]))
    return {"name": spec.name, "description": spec.description, "flights": n,
            "flown": flown, "refused": n - flown, "refusals": refusals, "rates": rates,
            "reasons": reasons, "bins": bins, "failed": failed, "ranking": ranking,
            "percentiles": percentiles, "sensitivity": sensitivity,
            "against_failure": against_failure, "influential": ranked[:2],
            "numeric": numeric, "other": other, "distinct": distinct,
            "criteria": [c.name for c in judged]}


def _judged(data, flew):
    """The criteria that judge the campaign's flights: every criterion of every path, and
    ``level`` or ``hover`` (analysis.outcome.criteria_of) when some flight has its margin."""
    out = []
    for c in CRITERIA:
        column = f"{c.name}_margin"
        if len(c.paths) > 1 or (column in data and np.isfinite(
                data[column][flew].astype(float)).any()):
            out.append(c)
    return out


def _fmt(value):
    if isinstance(value, (bool, np.bool_)) or value is None:
        return str(value)
    if isinstance(value, (float, np.floating)):
        return "nan" if not np.isfinite(value) else f"{value:.4g}"
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return str(value)


def rate_text(r):
    """'k/n = p% [lo - hi]', or with no event 'k/n (< u% at 95 %)'."""
    if not r["n"]:
        return "-"
    if r["count"] == 0:
        return f"0/{r['n']} (< {r['upper']:.1%})"
    lo, hi = r["interval"]
    return f"{r['count']}/{r['n']} = {r['rate']:.1%} [{lo:.1%} - {hi:.1%}]"


def summary_lines(s):
    """The headline lines of a summary (swqa-campaign prints them)."""
    lines = [f"{s['name']}: {s['flights']} flights, {s['flown']} flew"
             + (f", {s['refused']} refused ({_counts(s['refusals'])})" if s["refused"] else "")]
    for c in OUTCOMES:
        lines.append(f"  {c:13s} {rate_text(s['rates'][c])}")
    if s["reasons"]:
        lines.append("reasons: " + _counts(s["reasons"]))
    return lines


def _counts(mapping):
    return ", ".join(f"{k} {v}" for k, v in sorted(mapping.items(), key=lambda kv: -kv[1]))


def rates_table(s):
    """Markdown table of the outcome rates, Wilson 95 % intervals, bounds at no event."""
    rows = []
    for c in OUTCOMES:
        r = s["rates"][c]
        lo, hi = r["interval"]
        bound = f"< {r['upper']:.1%}" if r["upper"] is not None else f"{lo:.1%} - {hi:.1%}"
        rows.append([c, r["count"], f"{r['rate']:.1%}" if r["n"] else "-", bound])
    return markdown_table(["outcome", f"flights of {s['flown']}", "rate",
                           "95 % (Wilson; one-sided bound at 0)"], rows)


def _failed_table(s):
    keys = s["distinct"] + s["other"]
    return markdown_table(["flight", "outcome", "reasons (margin, first crossed)", *keys],
                          [[f["flight"], f["outcome"], f["reasons"],
                            *(_fmt(f[c]) for c in keys)] for f in s["failed"]])


def _ranking_tables(s):
    lines = []
    keys = s["distinct"] + s["other"]
    units = {c.name: c.unit for c in CRITERIA}
    for name, rows in s["ranking"].items():
        if not rows:
            continue
        lines += ["", f"### {name} ({next(c.text for c in CRITERIA if c.name == name)})", ""]
        lines += markdown_table(
            ["flight", f"margin [{units[name]}]", "first crossed [s]", "outcome", *keys],
            [[r["flight"], _fmt(r["margin"]), _fmt(r["at"]), r["outcome"],
              *(_fmt(r[c]) for c in keys)] for r in rows])
    return lines


def _bins_tables(s):
    lines = []
    for key, rows in s["bins"].items():
        lines += ["", f"### {key}", ""]
        lines += markdown_table(["bin", "flights", *OUTCOMES],
                                [[label, rates["success"]["n"],
                                  *(rate_text(rates[c]) for c in OUTCOMES)]
                                 for label, rates in rows])
    return lines


def write_report(directory, prefix="report", figures_dir=None):
    """Write ``prefix``.md and the figures ``prefix``_{keys,distributions,bands,scatter}.png
    into ``directory`` (figures into ``figures_dir`` when given); returns (path of the
    markdown, summary)."""
    directory = Path(directory)
    figures_dir = Path(figures_dir) if figures_dir else directory
    s = summary(directory)
    names = figures(directory, figures_dir, prefix, s)
    lines = [f"# Campaign {s['name']}", "", s["description"], "",
             f"- flights: {s['flights']}, flown: {s['flown']}, refused before flying: "
             f"{s['refused']}" + (f" ({_counts(s['refusals'])})" if s["refused"] else ""),
             "- outcomes (docs/outcomes.md): rates over the flown flights", ""]
    lines += rates_table(s)
    lines += ["", "## Reasons", "",
              "How often each criterion broke (a flight may break several; its outcome is "
              "the worst):", ""]
    lines += markdown_table(["criterion", "breaks", "flights"],
                            [[c.name, c.outcome, s["reasons"].get(c.name, 0)]
                             for c in CRITERIA if c.name in s["criteria"]])
    lines += ["", "## Outcomes per bin of each varied key"] + _bins_tables(s)
    lines += ["", f"## Flights that did not succeed ({len(s['failed'])})", ""]
    lines += _failed_table(s) if s["failed"] else ["none"]
    lines += ["", "## Closest to each limit", "",
              "Each criterion ranked by its own margin (positive: inside the limit)."]
    lines += _ranking_tables(s)
    lines += ["", "## Distributions", ""]
    empty = [math.nan] * len(_PERCENTILES)
    lines += markdown_table(["metric", "unit", *(f"p{p}" for p in _PERCENTILES)],
                            [[m, unit, *(_fmt(v) for v in s["percentiles"][m] or empty)]
                             for m, unit in REPORT_METRICS])
    if s["distinct"]:
        lines += ["", "## Sensitivity", "",
                  "Spearman's rank correlation of each margin with each varied key, with "
                  "its 95 % interval (Fisher's z):", ""]
        lines += markdown_table(["margin", *s["distinct"]],
                                [[m, *(_rho(s["sensitivity"][m][c]) for c in s["distinct"])]
                                 for m in s["sensitivity"]])
    lines += ["", "## Figures", ""]
    lines += [f"![{n}]({os.path.relpath(figures_dir / n, directory)})" for n in names]
    path = directory / f"{prefix}.md"
    path.write_text("\n".join(lines) + "\n")
    return path, s


def _rho(value):
    rho, lo, hi = value
    return "-" if not math.isfinite(rho) else f"{rho:+.2f} [{lo:+.2f}, {hi:+.2f}]"


_COLOURS = {"success": "tab:green", "incomplete": "tab:orange", "lost_control": "tab:purple",
            "fell": "tab:red"}


def figures(directory, out, prefix, s=None):
    """Write the report's figures into ``out``; returns their file names."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = s or summary(directory)
    spec, data, numeric, other, stored, _ = _columns(directory)
    series = stored.series()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    outcome = data["outcome"]
    flew = outcome != REFUSED
    good = flew & (outcome == "success")
    bad = flew & (outcome != "success")
    names = []

    keys = s["distinct"] + other
    if keys:
        cols = min(3, len(keys))
        rows = math.ceil(len(keys) / cols)
        fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.4 * rows), squeeze=False)
        for ax, key in zip(axes.ravel(), keys):
            if key in s["distinct"]:
                values = data[key].astype(float)
                edges = np.histogram_bin_edges(values[flew], bins=20) if flew.any() else 10
                ax.hist(values[good], bins=edges, color="tab:green", alpha=0.6,
                        label=f"success ({int(good.sum())})")
                ax.hist(values[bad], bins=edges, color="tab:red", alpha=0.6,
                        label=f"not success ({int(bad.sum())})")
            else:
                labels = sorted({_fmt(v) for v in data[key][flew]})
                texts = np.array([_fmt(v) for v in data[key]], dtype=object)
                x = np.arange(len(labels))
                ax.bar(x - 0.2, [(texts[good] == lab).sum() for lab in labels], 0.4,
                       color="tab:green", label="success")
                ax.bar(x + 0.2, [(texts[bad] == lab).sum() for lab in labels], 0.4,
                       color="tab:red", label="not success")
                ax.set_xticks(x, labels, rotation=30, fontsize=7)
            ax.set(title=key, ylabel="flights")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        for ax in axes.ravel()[len(keys):]:
            ax.axis("off")
        fig.suptitle(f"{s['name']}: varied keys, successful and failed flights")
        fig.tight_layout()
        names.append(f"{prefix}_keys.png")
        fig.savefig(out / names[-1], dpi=90)
        plt.close(fig)

    fig, axes = plt.subplots(4, 4, figsize=(15, 11))
    for ax, (m, unit) in zip(axes.ravel(), REPORT_METRICS):
        values = data[m][flew].astype(float)
        values = values[np.isfinite(values)]
        if values.size:
            ax.hist(values, bins=30, color="tab:blue", alpha=0.8)
        if m.endswith("_margin"):
            ax.axvline(0.0, color="tab:red", lw=1)
        ax.set(title=m, xlabel=unit)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{s['name']}: distributions over {int(flew.sum())} flown flights "
                 f"(margins: red line = limit)")
    fig.tight_layout()
    names.append(f"{prefix}_distributions.png")
    fig.savefig(out / names[-1], dpi=90)
    plt.close(fig)

    labels = {"altitude_change": "h - h(0) [m]", "altitude_error": "h - h-bar [m]",
              "alpha_deg": "alpha [deg]"}
    fig, axes = plt.subplots(1, len(SERIES), figsize=(6 * len(SERIES), 4))
    for ax, name in zip(np.atleast_1d(axes), SERIES):
        values = series[name][flew] if len(series[name]) else np.zeros((0, 0))
        if values.size:
            t = np.arange(values.shape[1]) * SERIES_STEP
            p = np.nanpercentile(values, [5, 25, 50, 75, 95], axis=0)
            ax.fill_between(t, p[0], p[4], color="tab:blue", alpha=0.2, label="5-95 %")
            ax.fill_between(t, p[1], p[3], color="tab:blue", alpha=0.4, label="25-75 %")
            ax.plot(t, p[2], color="black", lw=1.2, label="median")
        label = labels.get(name, name)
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
        y = (data[keys[1]].astype(float) if len(keys) > 1
             else data["altitude_loss_margin"].astype(float))
        for c in OUTCOMES:
            mask = flew & (outcome == c)
            if mask.any():
                ax.scatter(x[mask], y[mask], s=12 if c == "success" else 18,
                           color=_COLOURS[c], marker="o" if c == "success" else "x",
                           label=f"{c} ({int(mask.sum())})")
        ax.set(xlabel=keys[0], ylabel=keys[1] if len(keys) > 1 else "altitude_loss_margin",
               title="the keys most correlated with failure")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        names.append(f"{prefix}_scatter.png")
        fig.savefig(out / names[-1], dpi=90)
        plt.close(fig)
    return names
