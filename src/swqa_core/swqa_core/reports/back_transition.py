"""The generated blocks of docs/back-transition.md: the back-transition (level flight to
hover) under the paper's method.

    python -m swqa_core.reports.back_transition [--update-doc docs/back-transition.md]
                                                [--campaign-dir DIR]

Blocks: ``bt_ends`` (B1's path at its two ends beside the take-off's S1 at its ends),
``bt_partition`` (the partition of B1 and how its exponent was chosen), ``bt_table1``
(the (IV.4) margins of B1, as the paper's Table I), ``bt_level_table`` (the same of the
level deceleration ``LEVEL``), ``bt_family`` (other path angles, durations and hover
speeds: refused, or their partition's exponent and margins), ``bt_flights`` (B1, B2,
B2_real offline, two variants, and the whole flight M1), ``bt_baselines`` (B1, B2,
B2_real and M1 flown by the stock autopilot baselines px4 and ardupilot, offline) and
``bt_campaign`` (the 200 flights of B2_real_turbulence_noise), ``bt_baseline_campaign``
(the same 200 flights flown by each stock baseline), ``bt_px4_falls`` (the flights of
stock PX4 among them that fell). The campaigns' result directories
are kept in docs/back-transition/campaigns/<law> (``make docs`` passes ``--campaign-dir``;
a campaign found whole there is read, not flown again), pruned to their tables.

The exponent e of the partition is chosen as the paper's 475/1918 satisfies (IV.4): the
largest e, to three decimals, with lambda_k* > 0 for every checked k (``exponent_root``
finds the e* where the smallest checked lambda_k* crosses 0; 475/1918 = 0.2477 lies just
below the take-off's e* = 0.2490 on the check model).
"""

import argparse
import dataclasses
import math
import sys
import tempfile
from pathlib import Path

import numpy as np

from ..analysis.docblocks import markdown_table, print_blocks, update_blocks
from ..analysis.metrics import scenario_metrics
from ..analysis.outcome import OUTCOMES
from ..control.factory import make_controller, variant_values
from ..campaign.parallel import run_stored_campaign
from ..campaign.report import rate_text, summary
from ..campaign.results import CampaignDirectory
from ..campaign.spec import load_campaign
from ..design.controller_design import checked_intervals
from ..design.linear_model import model_matrices
from ..design.lq_design import lq_design, stability_margins
from ..errors import DesignError
from ..scenario import load_scenario
from ..sim.simulate import simulate

__all__ = ["SCENARIO", "FLIGHTS", "FAMILY", "CAMPAIGN", "exponent_root", "margins_of",
           "ends_rows", "partition_rows", "table1_rows", "family_rows", "flight_rows",
           "baseline_rows", "phase_entry", "campaign_rows", "baseline_campaign",
           "baseline_campaign_rows", "campaign_specs", "fly_campaigns", "campaign_blocks",
           "fall_rows",
           "blocks", "main"]

SCENARIO = "B1"
# The level deceleration nearest to hover that has a trim: Gamma_end = 0 down to 4 m/s
# over 30 s (to 3 m/s or below alpha-bar passes 90 deg; in 20 s or less F-bar < 0), with
# the exponent the (IV.4) rule gives it (e* = 0.2456).
LEVEL = {"path.gamma_end": 0.0, "path.t_N": 30.0, "path.V_h": 4.0,
         "path.partition_exponent": 0.245}
# (label, scenario, overrides) flown offline.
FLIGHTS = (("B1", "B1", {}), ("B2", "B2", {}), ("B2_real", "B2_real", {}),
           ("B2_real without (V.6)", "B2_real", {"disturbance.type": "none"}),
           ("B1, level deceleration to 4 m/s in 30 s", "B1",
            {**LEVEL, "simulation.duration": 35.0}),
           ("M1 (whole flight, 25 s)", "M1", {}))
# (gamma_end [deg], t_N [s], V_h [m/s]) of the paths of the family, on B1's other keys.
FAMILY = ((90.0, 10.0, 1.0), (60.0, 10.0, 1.0), (45.0, 10.0, 1.0), (30.0, 10.0, 1.0),
          (0.0, 10.0, 1.0), (90.0, 5.0, 1.0), (90.0, 8.0, 1.0),
          (0.0, 30.0, 1.0), (0.0, 30.0, 3.0), (0.0, 20.0, 4.0), (0.0, 30.0, 4.0))
CAMPAIGN = "B2_real_turbulence_noise"
# The scenarios and the baselines (stock) of ``bt_baselines``.
BASELINE_SCENARIOS = ("B1", "B2", "B2_real", "M1")
BASELINE_LAWS = ("px4", "ardupilot")


def margins_of(scenario):
    """(lambda_k* on the check model (N+1,), the checked k (range)) of a scenario's design."""
    design = scenario.controller_design(enforce=False)
    return design.margins, checked_intervals(scenario.path)


def _smallest_checked(name, overrides, e):
    margins, ks = margins_of(load_scenario(name, {**overrides,
                                                  "path.partition_exponent": e}))
    return float(np.min(margins[ks.start:ks.stop]))


def exponent_root(name, overrides=None, low=0.02, high=1.0):
    """e* in [low, high] where the smallest checked lambda_k* of scenario ``name`` (with
    ``overrides``) crosses 0, by bisection to 1e-6; None when it is not positive at
    ``low``; ``high`` when it stays positive."""
    overrides = overrides or {}
    f = lambda e: _smallest_checked(name, overrides, e)    # noqa: E731
    if not f(low) > 0.0:
        return None
    if f(high) > 0.0:
        return high
    while high - low > 1e-6:
        mid = 0.5 * (low + high)
        if f(mid) > 0.0:
            low = mid
        else:
            high = mid
    return low


def _chosen(root):
    """The exponent to three decimals at or below e* (the smallest checked margin > 0)."""
    return math.floor(root * 1000.0) / 1000.0


def _deg(x):
    return f"{math.degrees(x):.3f}"


def ends_rows():
    """B1's trim at t = 0 and t_N beside S1's (the take-off) at t_N and 0."""
    b1, s1 = load_scenario(SCENARIO), load_scenario("S1")
    pb, ps = b1.reference_path(), s1.reference_path()
    b_start, b_end = pb.sample(0.0), pb.sample(b1.path.t_N)
    s_level, s_hover = ps.sample(s1.path.t_N), ps.sample(0.0)
    quantities = (("V-bar [m/s]", "speed", "{:.4f}"),
                  ("dV-bar/dt [m/s^2]", "speed_rate", "{:.4f}"),
                  ("Gamma-bar [deg]", "gamma", None),
                  ("dGamma-bar/dt [deg/s]", "gamma_rate", None),
                  ("alpha-bar [deg]", "alpha", None),
                  ("Theta-bar [deg]", "theta", None),
                  ("F-bar [N]", "thrust", "{:.4f}"),
                  ("Tq-bar [N m]", "moment", "{:.5f}"))
    rows = []
    for label, field, fmt in quantities:
        cells = [getattr(r, field) for r in (b_start, s_level, b_end, s_hover)]
        text = [(_deg(v) if fmt is None else fmt.format(v)) for v in cells]
        rows.append([label, *text])
    return markdown_table(["quantity", "B1 t = 0 (level)", "S1 t = t_N (level)",
                           f"B1 t = t_N = {b1.path.t_N:g} s (hover)", "S1 t = 0 (hover)"],
                          rows)


def partition_rows():
    """B1's t_k and the exponents: B1's e* and chosen e, S1's e* and 475/1918."""
    b1, s1 = load_scenario(SCENARIO), load_scenario("S1")
    path = b1.reference_path()
    lines = markdown_table(["k", *range(len(path.partition))],
                           [["t_k [s]", *(f"{t:.4f}" for t in path.partition)]])
    ks_b, ks_s = checked_intervals(b1.path), checked_intervals(s1.path)
    return lines + [""] + markdown_table(
        ["path", "e* (smallest checked lambda_k* = 0)", "e flown", "checked k"],
        [["B1 (back-transition)", f"{exponent_root(SCENARIO):.4f}",
          f"{b1.path.partition_exponent:.4f}", f"{ks_b.start}..{ks_b.stop - 1}"],
         ["S1 (take-off)", f"{exponent_root('S1'):.4f}",
          f"{s1.path.partition_exponent:.4f} (475/1918)", f"{ks_s.start}..{ks_s.stop - 1}"]])


def table1_rows(overrides=None):
    """(IV.4) of B1 (with ``overrides``) on both design models, A-bar = A_qj (j = 0) of
    each (as Table I on A_q10)."""
    b1 = load_scenario(SCENARIO, overrides)
    path = b1.reference_path()
    design = b1.controller_design(path, enforce=False)
    ks = checked_intervals(b1.path)
    q0, r = np.diag(b1.design.Q0), np.diag(b1.design.R)
    paper_models = model_matrices(path, "paper")
    paper = lq_design(paper_models[b1.design.j], design.check.b, q0, r)
    paper_margins = stability_margins(paper, paper_models)
    rows = []
    for k, tk in enumerate(path.partition):
        ref = path.sample(tk)
        label = f"{k}" if k in ks else f"{k} (end, not in (IV.4))"
        rows.append([label, f"{tk:.4f}", f"{ref.speed:.3f}", f"{math.degrees(ref.gamma):.2f}",
                     f"{math.degrees(ref.theta):.2f}", f"{design.margins[k]:.4f}",
                     f"{paper_margins[k]:.4f}"])
    return markdown_table(["k", "t_k [s]", "V-bar [m/s]", "Gamma-bar [deg]",
                           "Theta-bar [deg]", f"lambda_k* ({design.check_model}, checked)",
                           "lambda_k* (paper model)"], rows)


def family_rows():
    """The paths of the family: refused (why, where), or e*, e and the margins."""
    rows = []
    for gamma_end, t_n, v_h in FAMILY:
        overrides = {"path.gamma_end": gamma_end, "path.t_N": t_n, "path.V_h": v_h}
        head = [f"{gamma_end:g}", f"{t_n:g}", f"{v_h:g}"]
        try:
            root = exponent_root(SCENARIO, overrides, high=3.0)
        except DesignError as exc:
            text = str(exc).removeprefix("infeasible path: ").split(" (path.kind")[0]
            rows.append([*head, "refused: " + text, "-", "-", "-"])
            continue
        if root is None:
            rows.append([*head, "no e: lambda_k* <= 0 at e = 0.02", "-", "-", "-"])
            continue
        e = _chosen(root)
        sc = load_scenario(SCENARIO, {**overrides, "path.partition_exponent": e})
        margins, ks = margins_of(sc)
        checked = margins[ks.start:ks.stop]
        end = sc.reference_path().sample(t_n)
        rows.append([*head, f"designed; at t_N Theta-bar {math.degrees(end.theta):.1f} deg, "
                     f"F-bar {end.thrust:.2f} N", f"{root:.4f} / {e:.3f}",
                     f"{np.min(checked):.4f} (k = {ks.start + int(np.argmin(checked))})",
                     f"{margins[sc.path.N]:.4f}"])
    return markdown_table(["gamma_end [deg]", "t_N [s]", "V_h [m/s]", "path", "e* / e",
                           "min checked lambda_k*", "lambda_N (end)"], rows)


def _flight(name, overrides):
    sc = load_scenario(name, overrides)
    return scenario_metrics(simulate(sc).record, sc)


def flight_rows():
    """B1, B2, B2_real (and B2_real without the disturbance), offline."""
    rows = []
    for label, name, overrides in FLIGHTS:
        m = _flight(name, overrides)
        hover = m["time_to_hover"]
        rows.append([label, m["outcome"] + (f" ({', '.join(m['criteria'])})"
                                            if m["criteria"] else ""),
                     f"{hover:.2f}" if math.isfinite(hover) else "never",
                     f"{m['iae_y']:.4f}", f"{m['iae_dy']:.4f}", f"{m['min_thrust']:.3f}",
                     f"{m['max_thrust_over_weight']:.3f}", f"{m['alpha_abs_max_deg']:.1f}",
                     f"{m['stall_time']:.2f}", f"{m['final_speed']:.3f}",
                     f"{m['final_gamma_deg']:.2f}", f"{m['altitude_change']:.2f}"])
    return markdown_table(["flight", "outcome", "time to hover [s]", "IAE y [m]",
                           "IAE dy [m/s]", "min F [N]", "max F/W", "max abs alpha [deg]",
                           "abs alpha > alpha0 [s]", "final V [m/s]", "final Gamma [deg]",
                           "altitude change [m]"], rows)


def phase_entry(result, phase, after=None):
    """'t (why)' of the first step in ``phase`` [s] (after the first step in ``after``,
    when given) of a baseline's flight ``result``; 'never' when it does not come."""
    phases = [c.phase for c in result.outputs]
    start = phases.index(after) if after in phases else (0 if after is None else len(phases))
    for k in range(start, len(phases)):
        if phases[k] == phase:
            return f"{result.record.t[k]:.3f} ({result.outputs[k].details.event or 'start'})"
    return "never"


def baseline_rows():
    """B1, B2, B2_real and the whole flight M1 flown offline by each stock baseline: the
    outcome, when the law flew in fixed-wing (M1: after its take-off's transition) and
    when it reached the hover after its back-transition, and why, the time to hover (the
    ``hover`` criterion), the altitude lost and changed, the final speed over the
    ground."""
    rows = []
    for name in BASELINE_SCENARIOS:
        for law in BASELINE_LAWS:
            sc = load_scenario(name, variant_values(law))
            controller = make_controller(sc)
            res = simulate(sc, law=controller)
            m = scenario_metrics(res.record, sc)
            hover = m["time_to_hover"]
            # a back-transition path starts in fixed-wing (trimmed level flight)
            fixed_wing = ("0.000 (start)" if controller.initial_phase == "fixed_wing"
                          else phase_entry(res, "fixed_wing"))
            rows.append([name, law, m["outcome"] + (f" ({', '.join(m['criteria'])})"
                                                    if m["criteria"] else ""),
                         fixed_wing,
                         phase_entry(res, "hover", after="back_transition"),
                         f"{hover:.2f}" if math.isfinite(hover) else "never",
                         f"{m['altitude_lost']:.2f}", f"{m['altitude_change']:.2f}",
                         f"{m['final_speed']:.3f}"])
    return markdown_table(["scenario", "law", "outcome", "fixed-wing from [s] (why)",
                           "hover phase from [s] (why)", "time to hover [s]",
                           "altitude lost [m]", "altitude change [m]", "final V [m/s]"], rows)


def _reasons(s):
    """'criterion count, ...' of a campaign summary's broken criteria, most first."""
    return ", ".join(f"{k} {v}" for k, v in sorted(s["reasons"].items(),
                                                   key=lambda kv: (-kv[1], kv[0])))


def campaign_rows(directory):
    """The rates of the campaign flown into ``directory``, Wilson 95 % intervals."""
    s = summary(directory)
    reasons = _reasons(s)
    return markdown_table(["campaign", "flown", *OUTCOMES],
                          [[CAMPAIGN, s["flown"], *(rate_text(s["rates"][c])
                                                    for c in OUTCOMES)]]) + [
        "", f"Broken criteria (a flight may break several): {reasons}."]


def baseline_campaign(law):
    """CAMPAIGN flown by ``law`` (a stock baseline): the same draws (its seed and vary),
    the law's values added to its overrides."""
    spec = load_campaign(CAMPAIGN)
    return dataclasses.replace(spec, name=f"{spec.name}_{law}",
                               overrides={**spec.overrides, **variant_values(law)})


def baseline_campaign_rows(root):
    """The rates of CAMPAIGN flown by each stock baseline into ``root``/<law>, Wilson 95 %
    intervals."""
    root = Path(root)
    rows, reasons = [], []
    for law in BASELINE_LAWS:
        s = summary(root / law)
        rows.append([law, s["flown"], *(rate_text(s["rates"][c]) for c in OUTCOMES)])
        reasons.append(f"{law}: {_reasons(s)}")
    return markdown_table([f"{CAMPAIGN} flown by", "flown", *OUTCOMES], rows) + [
        "", "Broken criteria (a flight may break several): " + "; ".join(reasons) + "."]


def campaign_specs():
    """{law: the CampaignSpec it flies}: CAMPAIGN by the paper's law (``lq``, as the file
    says), and by each stock baseline."""
    return {"lq": load_campaign(CAMPAIGN), **{law: baseline_campaign(law)
                                             for law in BASELINE_LAWS}}


def fly_campaigns(root):
    """Fly each of ``campaign_specs()`` into ``root``/<law>
    (campaign.parallel.run_stored_campaign: one found whole there is not flown again)."""
    for law, spec in campaign_specs().items():
        run_stored_campaign(spec, Path(root) / law)


def fall_rows(root, law="px4"):
    """The flights of ``law``'s stored campaign (``root``/<law>) that fell: when the
    altitude first went more than outcome.altitude_loss_max below the start, how far it
    went, the turbulence intensities of the draw, and the paper's law's outcome on the
    same draw (``root``/lq); then the median intensities of the fallen and of all."""
    table = CampaignDirectory(Path(root) / law).table().to_pydict()
    paper = CampaignDirectory(Path(root) / "lq").table().to_pydict()
    fell = [i for i, o in enumerate(table["outcome"]) if o == "fell"]
    keys = ("wind.dryden.sigma_u", "wind.dryden.sigma_w")
    rows = [[table["flight"][i], f"{table['altitude_loss_at'][i]:.2f}",
             f"{table['altitude_lost'][i]:.2f}",
             *(f"{table[k][i]:.3f}" for k in keys), paper["outcome"][i]] for i in fell]
    if not fell:
        return [f"No flight of {law} fell."]

    def median(k, index):
        return f"{np.median([table[k][i] for i in index]):.3f}"
    everyone = range(len(table["flight"]))
    return markdown_table(["flight", "altitude loss crossed at [s]", "altitude lost [m]",
                           "sigma_u [m/s]", "sigma_w [m/s]", "lq on the same draw"], rows) + [
        "", f"Median sigma_u / sigma_w: of the {len(fell)} that fell "
            f"{median(keys[0], fell)} / {median(keys[1], fell)} m/s, of all "
            f"{len(table['flight'])} {median(keys[0], everyone)} / "
            f"{median(keys[1], everyone)} m/s."]


def campaign_blocks(root):
    """``bt_campaign``, ``bt_baseline_campaign`` and ``bt_px4_falls`` from the tables
    stored in ``root``."""
    root = Path(root)
    return {"bt_campaign": campaign_rows(root / "lq"),
            "bt_baseline_campaign": baseline_campaign_rows(root),
            "bt_px4_falls": fall_rows(root)}


def blocks(root):
    """{block name: lines} of docs/back-transition.md; the campaigns flown into ``root``
    (``fly_campaigns``: those already there are read, not flown again)."""
    fly_campaigns(root)
    return {"bt_ends": ends_rows(), "bt_partition": partition_rows(),
            "bt_table1": table1_rows(), "bt_level_table": table1_rows(LEVEL),
            "bt_family": family_rows(),
            "bt_flights": flight_rows(), "bt_baselines": baseline_rows(),
            **campaign_blocks(root)}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="back_transition",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--update-doc", help="rewrite the generated blocks of this file")
    parser.add_argument("--campaign-dir",
                        help="the campaigns' result directories, <dir>/<law> (kept; a "
                             "campaign found whole there is not flown again); default: a "
                             "temporary directory, every campaign flown")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="swqa_back_") as scratch:
        out = blocks(Path(args.campaign_dir or scratch))
    print_blocks(out)
    if args.update_doc:
        update_blocks(args.update_doc, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
