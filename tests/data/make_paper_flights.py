"""Regenerate paper_flights_5bfd733.npz: the true states of S1, S2 and S3 as the code of
revision 5bfd733 (the last before the plant models) flies them.

    python tests/data/make_paper_flights.py        # from the repository, venv active

The revision is checked out into a temporary git worktree and flown with this
interpreter; each array is float64 (1001, 6): X, Z, dX/dt, dZ/dt, Theta, dTheta/dt at the
control instants t_0..t_1000. tests/test_models.py compares today's defaults with them.
"""

import subprocess
import sys
import tempfile
from pathlib import Path

REVISION = "5bfd733"
HERE = Path(__file__).resolve().parent
OUT = HERE / f"paper_flights_{REVISION}.npz"
FLY = """
import sys
import numpy as np
from swqa_core.scenario import load_scenario
from swqa_core.simulate import simulate
states = {name: np.ascontiguousarray(simulate(load_scenario(name)).record.state)
          for name in ("S1", "S2", "S3")}
np.savez_compressed(sys.argv[1], **states)
"""


def main():
    root = HERE.parents[1]
    with tempfile.TemporaryDirectory(prefix="swqa_ref_") as scratch:
        tree = Path(scratch) / "tree"
        subprocess.run(["git", "-C", str(root), "worktree", "add", "--detach", str(tree),
                        REVISION], check=True, capture_output=True)
        try:
            subprocess.run([sys.executable, "-c", FLY, str(OUT)], check=True,
                           cwd=tree, env={"PYTHONPATH": str(tree / "src" / "swqa_core"),
                                          "PATH": "/usr/bin:/bin"})
        finally:
            subprocess.run(["git", "-C", str(root), "worktree", "remove", "--force",
                            str(tree)], check=True)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
