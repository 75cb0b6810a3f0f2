"""The report of a tuning, made from its record alone (store.RECORD_FILES): markdown
blocks and figures.

    run          the tuning file, the flights, the optimiser, the budget, the wall times
    heldout      each outcome's rate on the held-out flights for the base's (the paper's)
                 design and the tuned one, with Wilson 95 % intervals; the flights one
                 saves and the other loses, McNemar's exact p (paired.py); the same on the
                 training flights, which the search saw
    secondary    the means of the secondary and other metrics on the held-out flights,
                 and the mean paired difference with its 95 % interval
    values       each searched key: bounds, the paper's value and the tuned one
    design       sigma(A-bar - B F), eig(A_kappa) and lambda_k* of (IV.4), k = 0..N, of
                 both designs
    convergence  per generation: the best and the median J (as successes of the training
                 flights), refused candidates, the best so far
    sensitivity  which keys matter: the one-at-a-time profile around the best (each key
                 a step down and up, P(success) and the secondary on the training
                 flights), Spearman's rho of each key's unit coordinate with J over the
                 final population (the last third of the generations, at least two), and
                 the spread the optimiser kept per key, sigma sqrt(C_ii) / sigma0
    figures      convergence; a few held-out flights the tuned design saves, flown again
                 with both designs and overlaid; the profile

``blocks(record)`` gives the blocks, ``write_report(record, out)`` writes report.md and
the figures, ``held_out(record)`` the numbers of the held-out comparison.
"""

import math
import os
from pathlib import Path

import numpy as np
import yaml

from ..analysis.docblocks import markdown_table
from ..analysis.outcome import OUTCOMES
from ..campaign.report import rank_correlation
from .paired import paired_metric, paired_outcomes, rate_text
from .spec import tuning_from_mapping
from .store import read_csv

__all__ = ["Record", "blocks", "held_out", "write_report", "figures", "saved_flights",
           "flight_scenarios", "UNITS"]

UNITS = {"time_to_level": "s", "iae_y": "m", "iae_dy": "m/s", "altitude_lost": "m",
         "alpha_abs_max_deg": "deg", "stall_time": "s", "stall_margin": "s",
         "level_margin": "s", "pitch_rate_margin": "deg/s", "pitch_attitude_margin": "deg",
         "altitude_loss_margin": "m", "max_thrust": "N", "final_airspeed": "m/s"}
_TEXT = ("candidate", "refused")


class Record:
    """The record of a tuning directory (or of a copy of its record files)."""

    def __init__(self, path):
        self.path = Path(path)
        self.stored = yaml.safe_load((self.path / "tuning.yaml").read_text())
        self.result = yaml.safe_load((self.path / "result.yaml").read_text())
        self.candidates = read_csv(self.path / "candidates.csv", text=_TEXT)
        paired_text = lambda p: read_csv(p, text=[c for c in _header(p)  # noqa: E731
                                                  if c.endswith((":outcome", ":criteria"))])
        self.training = paired_text(self.path / "training.csv")
        self.validation = paired_text(self.path / "validation.csv")

    @property
    def spec(self):
        """The TuningSpec of the stored tuning file (its base resolved as stored)."""
        return tuning_from_mapping(self.stored["tuning"], source=str(self.path / "tuning.yaml"))

    @property
    def mapping(self):
        return self.stored["tuning"]

    def base(self):
        """The resolved base scenario (with the overrides) the tuning flew."""
        from ..scenario import load_scenario
        return load_scenario(self.stored["base"])

    def tuned(self):
        """The resolved scenario of the tuned design, as its flights flew it."""
        from ..scenario import load_scenario
        return load_scenario(self.result["tuned_scenario"])

    def search_rows(self):
        """Indices of the candidates of the search (not the profile, not the paper)."""
        return [i for i, g in enumerate(self.candidates["generation"]) if g >= 0]


def _header(path):
    with open(path) as f:
        return f.readline().strip().split(",")


def _secondary(mapping):
    return mapping["objective"]["secondary"]["metric"]


def held_out(record, part="validation"):
    """(paired_outcomes, {metric: paired_metric}) of the paper's and the tuned design on
    the held-out (or the training) flights."""
    table = getattr(record, part)
    outcomes = paired_outcomes(table["paper:outcome"], table["tuned:outcome"])
    metrics = {}
    for name in table:
        if name.startswith("paper:") and not name.endswith((":outcome", ":criteria")):
            m = name.split(":", 1)[1]
            flew = [a != "refused" and b != "refused" for a, b in
                    zip(table["paper:outcome"], table["tuned:outcome"])]
            metrics[m] = paired_metric(np.where(flew, table[name], np.nan),
                                       np.where(flew, table[f"tuned:{m}"], np.nan))
    return outcomes, metrics


def _fmt(value, digits=4):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    if isinstance(value, int):
        return str(value)
    return f"{value:.{digits}g}"


def _minutes(seconds):
    return f"{seconds:.0f} s ({seconds / 60:.1f} min)"


def _complex(pair):
    re, im = pair
    return f"{re:.4f}" if abs(im) < 5e-5 else f"{re:.4f}{im:+.4f}j"


def blocks(record, prefix="tuning"):
    """{block name: lines} of the report (module docstring)."""
    m, r = record.mapping, record.result
    spec = record.spec
    secondary = _secondary(m)
    out = {}
    search = r["search"]
    budget = ", ".join(f"{v:g} {'evaluations' if k == 'evaluations' else 's of wall time'}"
                       for k, v in search["budget"].items() if v is not None)
    wall = r["wall_time"]
    out[f"{prefix}_run"] = markdown_table(["", ""], [
        ["base (with the overrides)", f"{m['base']} {m.get('overrides') or {}}"],
        ["searched keys", f"{len(spec.search)}: {', '.join(k.key for k in spec.search)}"],
        ["training flights", f"{spec.training.total} (seed {spec.training.seed}), the same "
                             f"for every candidate"],
        ["held-out flights", f"{spec.validation.total} (seed {spec.validation.seed})"],
        ["optimiser", f"CMA-ES (pycma {record.stored['optimiser']['cma']}), "
                      f"{search['popsize']} candidates per generation, sigma0 "
                      f"{spec.sigma0:g}, seed {spec.seed}"],
        ["objective", f"P(success), ties broken by the mean {secondary} "
                      f"({spec.goal})"],
        ["budget", budget],
        ["evaluated", f"{search['evaluations']} candidates in {search['generations']} "
                      f"generations; stopped by the {search['stopped']}"],
        ["wall time", f"search {_minutes(wall['search'])}, sensitivity profile "
                      f"{_minutes(wall['sensitivity'])}, validation "
                      f"{_minutes(wall['validation'])}; {search['where']}"],
    ])
    test, metrics = held_out(record)
    train, _ = held_out(record, "training")
    lines = markdown_table(
        ["outcome", f"paper's design ({test['n']} held-out flights)", "tuned design"],
        [[c, rate_text(test["first"][c]), rate_text(test["second"][c])] for c in OUTCOMES])
    lines += ["", f"Paired, on the same {test['n']} held-out flights: the tuned design "
                  f"saves {test['saved']} flights that the paper's design does not fly to "
                  f"success, and loses {test['lost']} that the paper's does; both succeed on "
                  f"{test['both']}, neither on {test['neither']}. McNemar's exact test: "
                  f"p = {test['p']:.3g}."]
    lines += ["", f"On the {train['n']} training flights (which the search saw): paper's "
                  f"design {rate_text(train['first']['success'])}, tuned "
                  f"{rate_text(train['second']['success'])} (saves {train['saved']}, "
                  f"loses {train['lost']}; p = {train['p']:.3g})."]
    out[f"{prefix}_heldout"] = lines
    out[f"{prefix}_secondary"] = markdown_table(
        ["metric (held-out flights)", "unit", "paper's design: mean", "tuned: mean",
         "tuned - paper, mean [95 %]", "pairs"],
        [[f"{name}{' (the secondary)' if name == secondary else ''}", UNITS.get(name, "-"),
          _fmt(s["first"]), _fmt(s["second"]),
          f"{_fmt(s['difference'], 3)} [{_fmt(s['interval'][0], 3)}, "
          f"{_fmt(s['interval'][1], 3)}]", s["n"]]
         for name, s in metrics.items()])
    base = record.base().flat()
    best = r["best"]["values"]
    rows = []
    for key in spec.search:
        tuned = best[key.name][key.index] if key.index is not None else best[key.name]
        rows.append([key.key, f"[{key.lo:g}, {key.hi:g}]", "log" if key.log else "linear",
                     _fmt(key.of(base), 6), _fmt(tuned, 6)])
    out[f"{prefix}_values"] = markdown_table(["key", "bounds", "scale", "paper", "tuned"],
                                             rows)
    out[f"{prefix}_design"] = _design_lines(r["designs"])
    out[f"{prefix}_convergence"] = _convergence_lines(record)
    out[f"{prefix}_sensitivity"] = _sensitivity_lines(record)
    return out


def _design_lines(designs):
    paper, tuned = designs["paper"], designs["tuned"]
    lines = []
    for title, name in (("sigma(A-bar - B F)", "closed_loop"), ("eig(A_kappa)", "filter")):
        a, b = paper[name] or [], tuned[name] or []
        n = max(len(a), len(b))
        lines += markdown_table([title, "paper", "tuned"],
                                [[i + 1, _complex(a[i]) if i < len(a) else "-",
                                  _complex(b[i]) if i < len(b) else "-"] for i in range(n)])
        lines.append("")
    a, b = paper["margins"] or [], tuned["margins"] or []
    n = max(len(a), len(b))
    lines += markdown_table(["k", "lambda_k* paper", "lambda_k* tuned"],
                            [[f"{k}{' (hover, not in (IV.4))' if k == 0 else ''}",
                              f"{a[k]:.4f}" if k < len(a) else "-",
                              f"{b[k]:.4f}" if k < len(b) else "-"] for k in range(n)])
    for label, d in (("paper", paper), ("tuned", tuned)):
        if d["refused"]:
            lines += ["", f"The {label} design is refused: {d['refused']}"]
    return lines


def _generations(record):
    """[(generation, [row indices])] of the search."""
    c = record.candidates
    out = {}
    for i in record.search_rows():
        out.setdefault(c["generation"][i], []).append(i)
    return sorted(out.items())


def _as_counts(value, n):
    return "refused" if value < 0 else f"{math.floor(n * value + 1e-9)}/{n}"


def _convergence_lines(record):
    c = record.candidates
    secondary = f"mean:{_secondary(record.mapping)}"
    n = record.result and c["flights"][0]
    rows, best = [], None
    for g, members in _generations(record):
        top = max(members, key=lambda i: (c["objective"][i], -i))
        if best is None or c["objective"][top] > c["objective"][best]:
            best = top
        median = float(np.median([c["objective"][i] for i in members]))
        refused = sum(bool(c["refused"][i]) for i in members)
        rows.append([g, len(members), _as_counts(c["objective"][top], n),
                     _fmt(c[secondary][top]), _as_counts(median, n), refused,
                     f"{_as_counts(c['objective'][best], n)} ({c['candidate'][best]})",
                     _fmt(c[secondary][best])])
    name = _secondary(record.mapping)
    return markdown_table(["generation", "candidates", "best: successes", f"best: {name}",
                           "median: successes", "refused", "best so far (candidate)",
                           f"best so far: {name}"], rows)


def _final_population(record):
    generations = _generations(record)
    keep = max(2, math.ceil(len(generations) / 3))
    return [i for _, members in generations[-keep:] for i in members], keep


def _sensitivity_lines(record):
    c = record.candidates
    spec = record.spec
    r = record.result
    secondary = f"mean:{spec.secondary}"
    best = c["candidate"].index(r["best"]["candidate"])
    final, keep = _final_population(record)
    flown = [i for i in final if not c["refused"][i]]
    rows = []
    for i, key in enumerate(spec.search):
        cells = []
        for tag in ("-", "+"):
            label = f"s{i:02d}{tag}"
            if label in c["candidate"]:
                j = c["candidate"].index(label)
                cells.append(f"{_fmt(c[key.key][j], 4)}: "
                             + ("refused" if c["refused"][j] else
                                f"{c['successes'][j]}/{c['flights'][j]}, "
                                f"{_fmt(c[secondary][j])}"))
            else:
                cells.append("-")
        rho, lo, hi = rank_correlation([c[f"u:{key.key}"][j] for j in flown],
                                       [c["objective"][j] for j in flown])
        rho_text = "-" if not math.isfinite(rho) else f"{rho:+.2f} [{lo:+.2f}, {hi:+.2f}]"
        spread = r["search"]["spread"][i] / spec.sigma0
        rows.append([key.key, cells[0], cells[1], rho_text, f"{spread:.2f}"])
    step = spec.sensitivity_step
    head = (f"The best (candidate {c['candidate'][best]}): {c['successes'][best]}/"
            f"{c['flights'][best]}, {spec.secondary} {_fmt(c[secondary][best])}. Profile: "
            f"each key {step:g} of its range below and above (unit coordinates), the "
            f"others at the best's, on the training flights. rho: over the final "
            f"population ({len(flown)} flown candidates of the last {keep} generations)."
            if step else "")
    return ([head, ""] if head else []) + markdown_table(
        ["key", "a step down: value: successes, " + spec.secondary,
         "a step up", "Spearman rho with J [95 %]", "spread kept / sigma0"], rows)


# -- flights saved, flown again ---------------------------------------------------------
def flight_scenarios(record, flights, part="validation"):
    """{flight: (paper's Scenario, tuned Scenario)} of flights of the paired table,
    rebuilt from the stored varied values and seed (not from the sampling, so they are
    the flights that were flown whatever the campaign code draws today)."""
    base = record.base()
    flat = base.flat()
    table = getattr(record, part)
    names = list(table)
    varied = names[names.index("seed") + 1:names.index("paper:outcome")]
    tuned = record.tuned()
    out = {}
    for k in flights:
        i = table["flight"].index(k)
        values = {"simulation.seed": int(table["seed"][i])}
        for column in varied:
            name, _, index = column.partition("[")
            value = table[column][i]
            if index:
                vector = list(values.get(name, flat[name]))
                vector[int(index.rstrip("]"))] = value
                values[name] = vector
            else:
                values[name] = value
        source = f"{part} flight {k}"
        out[k] = (base.with_values(values, source=source),
                  tuned.with_values(values, source=source))
    return out


def saved_flights(record, count=3):
    """Up to ``count`` held-out flights the tuned design flies to success and the paper's
    does not: those of the paper's worst outcomes first (fell, lost control, incomplete),
    then in flight order."""
    table = record.validation
    order = {name: i for i, name in enumerate(OUTCOMES)}
    saved = [(-order.get(a, -1), k) for k, a, b in zip(table["flight"],
                                                       table["paper:outcome"],
                                                       table["tuned:outcome"])
             if b == "success" and a in order and a != "success"]
    return [k for _, k in sorted(saved)[:count]]


def figures(record, out, prefix):
    """Write the figures (module docstring) into ``out``; returns their file names."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    c = record.candidates
    spec = record.spec
    names = []

    fig, (ax, low) = plt.subplots(2, 1, figsize=(7.5, 6.4), sharex=True,
                                  gridspec_kw={"height_ratios": [2, 1]})
    n = c["flights"][0]
    secondary = f"mean:{spec.secondary}"
    rows = record.search_rows()
    g = np.array([c["generation"][i] for i in rows])
    p = np.array([c["p_success"][i] if not c["refused"][i] else np.nan for i in rows])
    ax.scatter(g, 100 * p, s=10, color="tab:gray", alpha=0.5, label="candidates (flown)")
    gens = _generations(record)
    best, so_far, med, top_s, so_far_s = [], [], [], [], []
    leader = None
    for _, members in gens:
        top = max(members, key=lambda i: (c["objective"][i], -i))
        if leader is None or c["objective"][top] > c["objective"][leader]:
            leader = top
        best.append(c["p_success"][top] if not c["refused"][top] else np.nan)
        so_far.append(c["p_success"][leader] if not c["refused"][leader] else np.nan)
        top_s.append(c[secondary][top])
        so_far_s.append(c[secondary][leader])
        value = float(np.median([c["objective"][i] for i in members]))
        med.append(math.floor(n * value + 1e-9) / n if value >= 0 else np.nan)
    x = [gen for gen, _ in gens]
    ax.plot(x, 100 * np.array(best), "o-", color="tab:blue", label="best of the generation")
    ax.plot(x, 100 * np.array(med), "s--", color="tab:orange", label="median of the generation")
    ax.plot(x, 100 * np.array(so_far), "-", color="black", lw=2, label="best so far")
    train, _ = held_out(record, "training")
    ax.axhline(100 * train["first"]["success"]["rate"], color="tab:red", ls=":",
               label="paper's design")
    ax.set(ylabel="P(success), training flights [%]",
           title=f"{spec.name}: CMA-ES on {n} training flights")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    low.plot(x, top_s, "o-", color="tab:blue", label="best of the generation")
    low.plot(x, so_far_s, "-", color="black", lw=2, label="best so far")
    if "paper" in c["candidate"]:
        low.axhline(c[secondary][c["candidate"].index("paper")], color="tab:red", ls=":",
                    label="paper's design")
    low.set(xlabel="generation", ylabel=f"mean {spec.secondary} [{UNITS.get(spec.secondary, '-')}]")
    low.grid(alpha=0.3)
    low.legend(fontsize=8)
    fig.tight_layout()
    names.append(f"{prefix}_convergence.png")
    fig.savefig(out / names[-1], dpi=90)
    plt.close(fig)

    flights = saved_flights(record)
    if flights:
        names.append(_flights_figure(record, flights, out / f"{prefix}_flights.png", plt))

    profile = [i for i, label in enumerate(c["candidate"]) if label.startswith("s")]
    if profile:
        fig, ax = plt.subplots(figsize=(7.5, 0.45 * len(spec.search) + 1.5))
        best = c["candidate"].index(record.result["best"]["candidate"])
        deltas = [c["successes"][j] - c["successes"][best] for j in profile
                  if not c["refused"][j]]
        left = min(deltas + [-1]) - 1
        seen = set()
        for i, key in enumerate(spec.search):
            for tag, colour, dy in (("-", "tab:blue", -0.18), ("+", "tab:red", 0.18)):
                label = f"s{i:02d}{tag}"
                if label not in c["candidate"]:
                    continue
                j = c["candidate"].index(label)
                name = f"a step {'down' if tag == '-' else 'up'}"
                if c["refused"][j]:
                    ax.plot([left], [i + dy], "x", color=colour)
                    ax.annotate("refused", (left, i + dy), xytext=(6, -3),
                                textcoords="offset points", fontsize=7, color=colour)
                else:
                    ax.barh(i + dy, c["successes"][j] - c["successes"][best], height=0.34,
                            color=colour, label=name if name not in seen else None)
                    seen.add(name)
        ax.set_yticks(range(len(spec.search)), [k.key for k in spec.search], fontsize=8)
        ax.axvline(0, color="black", lw=0.8)
        ax.set(xlabel="successes - the best's, on the training flights (x: refused)",
               title="one key at a time around the best")
        ax.grid(alpha=0.3, axis="x")
        ax.legend(fontsize=8)
        fig.tight_layout()
        names.append(f"{prefix}_profile.png")
        fig.savefig(out / names[-1], dpi=90)
        plt.close(fig)
    return names


def _flights_figure(record, flights, path, plt):
    from ..sim.simulate import simulate
    scenarios = flight_scenarios(record, flights)
    fig, axes = plt.subplots(4, len(flights), figsize=(4.6 * len(flights), 10),
                             squeeze=False, sharex=True)
    table = record.validation
    for col, k in enumerate(flights):
        i = table["flight"].index(k)
        for label, scenario, style in (("tuned", scenarios[k][1], dict(color="tab:blue")),
                                       ("paper", scenarios[k][0], dict(color="tab:red",
                                                                        ls="--", lw=1.6))):
            rec = simulate(scenario).record
            st = rec.state
            wind = rec.wind if rec.wind is not None else np.zeros((len(rec.t), 2))
            airspeed = np.hypot(st[:, 2] - wind[:, 0], st[:, 3] - wind[:, 1])
            alpha = np.degrees(rec.alpha) if rec.alpha is not None else np.full(len(rec.t),
                                                                               np.nan)
            text = f"{label}: {table[f'{label}:outcome'][i]}"
            axes[0, col].plot(rec.t, -(st[:, 1] - st[0, 1]), label=text, **style)
            axes[1, col].plot(rec.t, alpha, **style)
            axes[2, col].plot(rec.t, airspeed, **style)
            axes[3, col].plot(rec.t, np.degrees(st[:, 4]), **style)
        alpha0 = scenarios[k][0].aero.alpha0
        for sign in (1, -1):
            axes[1, col].axhline(sign * alpha0, color="gray", lw=0.8, ls=":")
        axes[2, col].axhline(scenarios[k][0].outcome.stall_speed_min, color="gray", lw=0.8,
                             ls=":")
        axes[0, col].set_title(f"held-out flight {k}")
        axes[0, col].legend(fontsize=8)
        for row, ylabel in enumerate(("h - h(0) [m]", "alpha [deg] (stall angle dotted)",
                                      "airspeed [m/s]", "Theta [deg]")):
            axes[row, col].set_ylabel(ylabel)
            axes[row, col].grid(alpha=0.3)
        axes[3, col].set_xlabel("t [s]")
    fig.suptitle("held-out flights the tuned design saves: paper's design dashed, tuned solid")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path.name


def write_report(record_dir, out=None, prefix="report"):
    """Write ``prefix``.md and its figures into ``out`` (default: the record's
    directory); returns the path of the markdown."""
    record = Record(record_dir)
    out = Path(out or record_dir)
    names = figures(record, out, prefix)
    parts = blocks(record)
    titles = {"tuning_run": "The run", "tuning_heldout": "On held-out flights",
              "tuning_secondary": "Metrics", "tuning_values": "The tuned values",
              "tuning_design": "Eigenvalues and (IV.4) margins",
              "tuning_convergence": "Convergence", "tuning_sensitivity": "Which keys matter"}
    lines = [f"# Tuning {record.spec.name}", "", record.spec.description, ""]
    for name, body in parts.items():
        lines += [f"## {titles.get(name, name)}", "", *body, ""]
    lines += ["## Figures", ""]
    lines += [f"![{n}]({os.path.relpath(out / n, out)})" for n in names]
    path = out / f"{prefix}.md"
    path.write_text("\n".join(lines) + "\n")
    return path
