"""The compiler of the kernels (swqa_core.jit): the cache key covers every kernel's
source, processes that do not compute do not import numba (nor do a few kernel calls
made interpreted), and the kernels are plain Python that flies the compiled numbers."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from swqa_core import jit
from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate

PACKAGE = Path(jit.__file__).resolve().parent


def test_every_module_with_kernels_is_in_the_cache_key():
    using = {str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py")
             if re.search(r"^@kernel\b", p.read_text(), re.MULTILINE)}
    assert using == set(jit.KERNEL_MODULES)


def test_the_cache_key_changes_with_any_kernel_source(tmp_path):
    copy = tmp_path / "swqa_core"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    assert jit.source_digest(copy) == jit.kernel_digest()
    for module in ("jit.py",) + jit.KERNEL_MODULES:
        source = copy / module
        text = source.read_text()
        source.write_text(text + "\n")
        assert jit.source_digest(copy) != jit.kernel_digest(), module
        source.write_text(text)
    (copy / "analysis" / "metrics.py").write_text("# not a kernel module\n")
    assert jit.source_digest(copy) == jit.kernel_digest()


def test_the_cache_directory(monkeypatch, tmp_path):
    tag = jit.kernel_digest()[:16]
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert jit.cache_directory() == tmp_path / f"swqa_core-{tag}"
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    assert jit.cache_directory().name == f"kernels-{tag}"


def test_processes_that_do_not_compute_do_not_import_numba():
    code = ("import sys; import swqa_core.scenario, swqa_core.sim.plant, "
            "swqa_core.sim.simulate, swqa_core.campaign.engine, swqa_core.control.factory; "
            "from swqa_core.scenario import load_scenario; load_scenario('S2_real'); "
            "print('numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def _saved_by(code, **environ):
    """(the array that ``python -c code FILE`` saved to FILE with np.save, its stdout),
    run with ``environ`` added to this environment."""
    target = Path(os.environ.get("TMPDIR", "/tmp")) / f"swqa_jit_{os.getpid()}.npy"
    try:
        out = subprocess.run([sys.executable, "-c", code, str(target)], check=True,
                             env={**os.environ, **environ}, capture_output=True, text=True)
        return np.load(target), out.stdout
    finally:
        target.unlink(missing_ok=True)


def test_a_design_checked_interpreted_loads_no_numba_and_is_the_compiled_design():
    """jit.interpreted (swqa-run's design check and judging): the kernels run as Python
    in that thread, numba is never imported, and the design is the compiled one."""
    sets = ["aircraft.mass=1.7"]
    design = load_scenario("S2", sets=sets).controller_design()
    code = ("import sys, numpy as np; from swqa_core import jit; "
            "from swqa_core.scenario import load_scenario\n"
            "with jit.interpreted():\n"
            f"    d = load_scenario('S2', sets={sets!r}).controller_design()\n"
            "np.save(sys.argv[1], np.concatenate([np.ravel(d.gain), d.margins])); "
            "print('numba' in sys.modules)")
    gains, stdout = _saved_by(code)
    assert stdout.strip() == "False"
    assert np.array_equal(gains, np.concatenate([np.ravel(design.gain), design.margins]))


def test_the_kernels_run_as_python_and_fly_the_compiled_numbers():
    """NUMBA_DISABLE_JIT=1: the same source, interpreted, gives every state and command
    of a short S2_real flight (all plant models) bit for bit."""
    overrides = {"simulation.duration": 0.2}
    compiled = simulate(load_scenario("S2_real", overrides)).record
    code = ("import sys, numpy as np; from swqa_core.scenario import load_scenario; "
            "from swqa_core.sim.simulate import simulate; "
            f"r = simulate(load_scenario('S2_real', {overrides!r})).record; "
            "np.save(sys.argv[1], np.column_stack([r.state, r.thrust, r.moment, r.alpha, "
            "r.wind, r.commanded_thrust, r.actual_thrust]))")
    interpreted, _ = _saved_by(code, NUMBA_DISABLE_JIT="1")
    expected = np.column_stack([compiled.state, compiled.thrust, compiled.moment,
                                compiled.alpha, compiled.wind, compiled.commanded_thrust,
                                compiled.actual_thrust])
    assert np.array_equal(interpreted, expected)
