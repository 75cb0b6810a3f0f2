"""swqa-reproduce: the paper's printed numbers beside ours, with relative errors.

    swqa-reproduce [--json PATH] [--update-doc docs/reproduction.md]

Every value is computed here; the paper's are only read for comparison
(swqa_core.paper_values). ``--update-doc`` rewrites the generated blocks of the
reproduction report (between ``<!-- BEGIN name -->`` and ``<!-- END name -->``).
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from ..design.beard_jones import coefficients_from_poles, design_beard_jones
from ..design.linear_model import input_matrix, model_matrices
from ..design.lq_design import lq_design, stability_margins
from .docblocks import markdown_table, print_blocks, update_blocks
from .metrics import scenario_metrics
from ..paper_values import ABAR_V2, BJ_GAINS, BJ_POLES, EIG_V5, F_V4, TABLE_I, TABLE_II
from ..scenario import load_scenario
from ..sim.simulate import simulate

__all__ = ["compute", "main"]

_ENTRIES = [(1, 1), (1, 3), (1, 4), (3, 1), (3, 3), (3, 4), (5, 1), (5, 3), (5, 4)]

# Variants of a scenario that show the effect of each reading (name, scenario, overrides).
VARIANTS = [
    ("S1 as the paper (default)", "S1", {}),
    ("S1, exact trim (II.6)", "S1", {"path.trim": "exact"}),
    ("S1, exact pitch rate d(G+a)/dt", "S1", {"path.pitch_rate": "exact"}),
    ("S1, gains on the jacobian model", "S1", {"design.abar": "jacobian"}),
    ("S1, rho = 1.184 kg/m^3", "S1", {"aircraft.air_density": 1.184}),
    ("S1, control at 1 kHz", "S1", {"simulation.control_rate": 1000.0}),
    ("S2 as the paper (default)", "S2", {}),
    ("S2, printed filter gains", "S2", {"filter.gains": "printed"}),
    ("S2, filter rotated at frame switches", "S2", {"filter.frame_switch": "rotate"}),
    ("S2, gains on the jacobian model", "S2", {"design.abar": "jacobian"}),
    ("S2, sign-flipped (V.6)", "S2", {"disturbance.amplitude": [-1.5, -0.5]}),
    ("S3 = S2 without the filter", "S3", {}),
]


def _rel(ours, paper):
    return (ours - paper) / abs(paper) if paper else float("nan")


def _sorted_eig(eig):
    eig = np.asarray(eig)
    return eig[np.lexsort((eig.imag, eig.real))]


def _fly(name, overrides=None):
    sc = load_scenario(name, overrides)
    path = sc.reference_path()
    design = sc.controller_design(path, enforce=False)
    res = simulate(sc, design, path)
    return scenario_metrics(res.record, sc), design


def compute():
    """Every reproduced quantity, as plain Python data (JSON-ready)."""
    s1 = load_scenario("S1")
    model = s1.design_model()
    path = s1.reference_path(model)
    b = input_matrix(model.params)
    q0, r = np.diag(s1.design.Q0), np.diag(s1.design.R)
    out = {"partition": [float(t) for t in path.partition]}
    models = {m: model_matrices(path, m) for m in ("paper", "jacobian")}
    dense = load_scenario("S1", {"aircraft.air_density": 1.184})
    dense_path = dense.reference_path()
    out["abar"] = {m: models[m][10].tolist() for m in models}
    out["abar_rho_1_184"] = model_matrices(dense_path, "paper")[10].tolist()
    printed = lq_design(ABAR_V2, b, q0, r)
    out["F"] = printed.gain.tolist()
    out["riccati_residual"] = printed.riccati_residual
    eig = _sorted_eig(printed.closed_loop_eigenvalues)
    out["closed_loop_eigenvalues"] = [[float(e.real), float(e.imag)] for e in eig]
    out["closed_loop_eigenvalues_plus_bf"] = [
        [float(e.real), float(e.imag)] for e in _sorted_eig(np.linalg.eigvals(ABAR_V2 + b @ printed.gain))]
    out["F_computed"] = {}
    out["table1"] = {}
    out["lambda_0"] = {}
    for m, mats in models.items():
        d = lq_design(mats[10], b, q0, r)
        margins = stability_margins(d, mats)
        out["F_computed"][m] = d.gain.tolist()
        out["table1"][m] = [float(v) for v in margins[1:]]
        out["lambda_0"][m] = float(margins[0])
    gains = coefficients_from_poles(BJ_POLES["rho_x"], BJ_POLES["rho_z"], BJ_POLES["r"])
    out["bj_gains"] = {k: float(v) for k, v in gains.as_dict().items()}
    bj = design_beard_jones(ABAR_V2, b, printed.gain, gains)
    out["filter_eigenvalues"] = [[float(e.real), float(e.imag)] for e in bj.eigenvalues]
    out["table2"] = {}
    keys = ("iae_y", "iae_dy", "iae_y_l1", "iae_dy_l1", "max_thrust_over_weight", "min_thrust", "alpha_min_deg",
            "alpha_max_deg", "alpha_min_after_0_5s_deg", "alpha_max_after_0_5s_deg",
            "final_speed", "final_gamma_deg", "outcome", "altitude_change")
    for name in ("S1", "S2", "S3"):
        metrics, _ = _fly(name)
        out["table2"][name] = {k: metrics[k] for k in keys}
    out["variants"] = []
    for label, name, overrides in VARIANTS:
        metrics, design = _fly(name, overrides)
        out["variants"].append({"label": label, "scenario": name, "overrides": overrides,
                                "min_lambda": float(np.min(design.margins[1:])),
                                **{k: metrics[k] for k in keys}})
    return out


# -- text --------------------------------------------------------------------------
def blocks(res):
    """Markdown blocks of the report, by name."""
    out = {}
    out["partition"] = markdown_table(["k", *range(11)], [["t_k [s]", *(f"{t:.4f}" for t in res["partition"])]])
    rows = []
    for i, j in _ENTRIES:
        p = ABAR_V2[i, j]
        ours = {m: res["abar"][m][i][j] for m in ("paper", "jacobian")}
        dense = res["abar_rho_1_184"][i][j]
        rows.append([f"a{i + 1}{j + 1}", f"{p:g}", f"{ours['paper']:.5g}", f"{_rel(ours['paper'], p):+.2%}",
                     f"{dense:.5g}", f"{_rel(dense, p):+.2%}", f"{ours['jacobian']:.5g}",
                     f"{_rel(ours['jacobian'], p):+.2%}"])
    out["abar"] = markdown_table(["entry", "(V.2)", "paper model", "err", "paper, rho 1.184", "err",
                          "jacobian", "err"], rows)
    f = np.array(res["F"])
    rows = [[f"F[{i + 1},{j + 1}]", f"{F_V4[i, j]:g}", f"{f[i, j]:.5g}", f"{_rel(f[i, j], F_V4[i, j]):+.3%}",
             f"{res['F_computed']['paper'][i][j]:.5g}", f"{res['F_computed']['jacobian'][i][j]:.5g}"]
            for i in range(2) for j in range(6)]
    out["gain"] = markdown_table(["entry", "(V.4)", "on printed (V.2)", "err", "on paper model",
                          "on jacobian model"], rows)
    rows = []
    for e_p, (re_, im) in zip(_sorted_eig(EIG_V5), res["closed_loop_eigenvalues"]):
        rows.append([f"{e_p.real:g}{e_p.imag:+g}j", f"{re_:.5f}{im:+.5f}j", f"{abs(complex(re_, im) - e_p):.2g}"])
    out["eig"] = markdown_table(["(V.5)", "sigma(A-bar - B F), ours", "|diff|"], rows)
    plus = max(e[0] for e in res["closed_loop_eigenvalues_plus_bf"])
    out["eig"].append("")
    out["eig"].append(f"As printed, sigma(A-bar + B F) has max real part {plus:+.3f}: unstable (reading 8).")
    rows = [[k, f"{TABLE_I[k - 1]:.2f}", f"{res['table1']['paper'][k - 1]:.4f}",
             f"{res['table1']['paper'][k - 1] - TABLE_I[k - 1]:+.4f}",
             f"{res['table1']['jacobian'][k - 1]:.4f}"] for k in range(1, 11)]
    rows.append(["0 (hover, not in (IV.4))", "-", f"{res['lambda_0']['paper']:.4f}", "",
                 f"{res['lambda_0']['jacobian']:.4f}"])
    out["table1"] = markdown_table(["k", "Table I", "paper model", "diff", "jacobian model"], rows)
    g = res["bj_gains"]
    rows = [[k, f"{BJ_GAINS[k]:g}", f"{g[k]:.6g}", f"{_rel(g[k], BJ_GAINS[k]):+.3%}"] for k in BJ_GAINS]
    out["bj"] = markdown_table(["coefficient", "printed", "from the poles", "err"], rows)
    out["bj"].append("")
    # Four decimals: the double poles split by ~1e-6 in the last bits of the
    # eigensolver, which differ between machines (the check to 1e-6 is in beard_jones).
    out["bj"].append("eig(A_kappa) = {" + ", ".join(f"{e[0]:.4f}" for e in res["filter_eigenvalues"])
                     + "} (designed: -33.06 x2, -5.51 x2, -4.25 x2)")
    rows = []
    for name in ("S1", "S2", "S3"):
        m = res["table2"][name]
        p = TABLE_II.get(name, {})
        row = [name]
        for key in ("iae_y", "iae_dy"):
            row += [f"{p[key]:.5g}" if p else "-"]
            for variant in (key, key + "_l1"):
                row += [f"{m[variant]:.5f}", f"{_rel(m[variant], p[key]):+.1%}" if p else ""]
        rows.append(row)
    out["table2"] = markdown_table(["scenario", "paper IAE y", "ours (2-norm)", "err", "ours (1-norm)",
                            "err", "paper IAE dy/dt", "ours (2-norm)", "err", "ours (1-norm)",
                            "err"], rows)
    rows = [[v["label"], f"{v['iae_y']:.5f}", f"{v['iae_dy']:.5f}", "NO" if v["outcome"] == "fell" else "yes",
             f"{v['max_thrust_over_weight']:.3f}", f"{v['min_thrust']:.2f}",
             f"{v['alpha_min_after_0_5s_deg']:.2f} / {v['alpha_max_after_0_5s_deg']:.2f}",
             f"{v['alpha_min_deg']:.2f} / {v['alpha_max_deg']:.2f}",
             f"{v['final_speed']:.3f}", f"{v['final_gamma_deg']:.3f}", f"{v['min_lambda']:.4f}"]
            for v in res["variants"]]
    out["variants"] = markdown_table(["flight", "IAE y [m]", "IAE dy [m/s]", "no fall", "max F/W",
                              "min F [N]", "alpha after 0.5 s [deg]", "alpha all [deg]",
                              "final V [m/s]", "final G [deg]", "min lambda_k*"], rows)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-reproduce", description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", help="write every computed value to this JSON file")
    parser.add_argument("--update-doc", help="rewrite the generated blocks of this markdown file")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    res = compute()
    print_blocks(blocks(res))
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1, default=float))
    if args.update_doc:
        update_blocks(args.update_doc, blocks(res))
    print(f"\n(computed in {time.perf_counter() - started:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
