"""swqa-reproduce: JSON contents, run time, and the report's generated blocks are current."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.paper_values import EIG_V5, F_V4, TABLE_I
from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate
from swqa_core.analysis.docblocks import stale_blocks
from swqa_core.analysis.reproduce import blocks

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("repro") / "r.json"
    proc = subprocess.run([sys.executable, "-m", "swqa_core.analysis.reproduce", "--json", str(out)],
                          capture_output=True, text=True, check=True)
    return json.loads(out.read_text()), proc.stdout


def test_json_contents(reproduced):
    r = reproduced[0]
    assert len(r["partition"]) == 11
    for model in ("paper", "jacobian"):
        assert len(r["abar"][model]) == 6 and all(len(row) == 6 for row in r["abar"][model])
        assert len(r["table1"][model]) == 10
    assert len(r["F"]) == 2 and len(r["F"][0]) == 6
    assert max(abs(a - b) / abs(b) for a, b in zip(sum(r["F"], []), F_V4.ravel())) < 1e-3
    eig = [complex(*e) for e in r["closed_loop_eigenvalues"]]
    assert all(min(abs(e - p) for e in eig) < 0.01 for p in EIG_V5)
    assert max(abs(a - b) for a, b in zip(r["table1"]["paper"], TABLE_I)) <= 0.02
    assert set(r["bj_gains"]) == {"k11", "k12", "k21", "k22", "k23", "k24"}
    assert len(r["filter_eigenvalues"]) == 6
    committed = json.loads((ROOT / "docs" / "reproduction.json").read_text())["table2"]
    for name in ("S1", "S2", "S3"):
        row = r["table2"][name]
        sc = load_scenario(name)
        flown = scenario_metrics(simulate(sc).record, sc)
        for key in ("iae_y", "iae_dy", "iae_y_l1", "iae_dy_l1", "max_thrust_over_weight",
                    "min_thrust", "alpha_min_deg", "alpha_max_deg", "final_speed",
                    "final_gamma_deg"):
            assert row[key] == flown[key], (name, key)          # what the flight gives
            # and what docs/reproduction.json holds, to another machine's last bits
            assert row[key] == pytest.approx(committed[name][key], rel=1e-9, abs=1e-12), \
                (name, key)
        assert row["outcome"] == committed[name]["outcome"] == "success"


def test_printout_has_every_table(reproduced):
    for name in ("abar", "gain", "eig", "table1", "bj", "table2", "variants"):
        assert f"## {name}" in reproduced[1]


def test_report_blocks_are_current(reproduced):
    stale = stale_blocks(ROOT / "docs" / "reproduction.md", blocks(reproduced[0]))
    assert not stale, f"docs/reproduction.md blocks {stale} are stale: run make reproduce"
