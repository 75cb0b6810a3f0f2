"""The compiler of the per-step formulas: numba, with its cache on disk, loaded lazily.

Every per-step formula of the plant (dynamics and RK4, aerodynamics, wind, disturbance,
actuators, sensors) and of the compiled control laws is a plain Python function of
floats and arrays, written once in its own module and marked ``@kernel``. The scalar
path (the nodes' ``PlantSimulator.measure/advance`` and ``law.step``, ``simulate``) and
the batch path (swqa_core.campaign.engine) call the very same kernels, so one flight
computes the same IEEE operations whoever flies it:

    @kernel
    def stall_blend(alpha, alpha0, m): ...      # called from Python or from a kernel

A ``Kernel`` is a proxy of its function. numba is imported, and every kernel given a
numba dispatcher (``njit``: nopython, ``error_model='numpy'`` so that a division by
zero gives inf or nan as in numpy, no fast-math: IEEE operations in source order), only
when the first kernel is called, so a process that never computes (swqa-run, the
recorder, swqa-scenario) does not pay numba's import (0.4 s). A kernel calls another
by its name as usual; numba sees the proxy as the other kernel's dispatcher
(``_numba_type_``). Loops over flights are written ``jit.prange(count)``: numba's
``prange`` once compiled with ``parallel=True``, ``range`` otherwise.

The machine code is cached on disk (``cache_directory``), one entry per kernel and
argument types, keyed by the digest of the sources of every kernel module together
(``KERNEL_MODULES``): numba's own key is the source of the function's own file only, so
a change to a kernel in another file that it calls would leave a stale entry; here any
change to any kernel module recompiles them all. ``python -m swqa_core.cli.kernels`` compiles
or loads every kernel the project calls (``make setup`` runs it), and prints the time.
``NUMBA_DISABLE_JIT=1`` runs the kernels as the Python they are (slow, for debugging
and for tests that patch ``math``). ``with jit.interpreted():`` does so in one thread of
a process that has not compiled them, for a few calls not worth numba's start-up:
swqa-run's design check and judging, and the reference node's path, run that way (the
interpreted kernels give the compiled numbers bit for bit, tests/test_jit.py; what it
saves: docs/design.md, "Lock-step speed").
"""

import contextlib
import functools
import hashlib
import importlib
import os
import shutil
import threading
from pathlib import Path

__all__ = ["kernel", "Kernel", "prange", "compiled", "interpreted", "cache_directory",
           "KERNEL_MODULES", "kernel_digest", "source_digest", "WARM_MARKER", "prune_caches"]

# The modules that define kernels (relative to the package): their sources together
# key the cache. tests/test_jit.py checks that every module using @kernel is listed.
KERNEL_MODULES = (
    "model/aero.py", "model/dynamics.py", "model/disturbance.py", "model/wind.py",
    "model/actuators.py", "model/sensors.py", "control/lq_bj.py", "sim/plant.py",
    "sim/closed_loop.py")

# numba's options for every kernel: nopython, IEEE results of numpy's error model, the
# GIL released (a Dask worker's other threads run meanwhile).
_OPTIONS = {"error_model": "numpy", "nogil": True}
_PACKAGE = Path(__file__).resolve().parent
_KERNELS = []                   # every Kernel, in the order of definition
_lock = threading.Lock()
_compiled = False

prange = range                  # numba.prange once kernels are compiled (module docstring)


class _Interpreted(threading.local):
    depth = 0                   # > 0: within ``interpreted()`` in this thread


_interpreted = _Interpreted()


class Kernel:
    """A per-step formula, compiled by numba on its first call (module docstring).

    Calling it calls the compiled function (or, under NUMBA_DISABLE_JIT, the Python
    function); ``py_func`` is the Python function; ``dispatcher`` the numba dispatcher.
    """

    def __init__(self, function, parallel):
        self.py_func = function
        self.parallel = parallel
        self._dispatcher = None
        functools.update_wrapper(self, function)
        _KERNELS.append(self)

    @property
    def dispatcher(self):
        if self._dispatcher is None:
            compiled()
        return self._dispatcher

    @property
    def _numba_type_(self):
        """What numba types this proxy as inside another kernel: this kernel."""
        from numba.core import types
        return types.Dispatcher(self.dispatcher)

    def __call__(self, *args):
        if self._dispatcher is None and _interpreted.depth:
            return self.py_func(*args)
        return self.dispatcher(*args)

    def __repr__(self):
        return f"<kernel {self.py_func.__module__}.{self.py_func.__qualname__}>"


def kernel(function=None, *, parallel=False):
    """Mark ``function`` as a kernel (module docstring); ``parallel``: its ``jit.prange``
    loops run on numba's threads (the caller sets how many, ``numba.set_num_threads``)."""
    if function is None:
        return functools.partial(kernel, parallel=parallel)
    return Kernel(function, parallel)


def compiled():
    """Import numba and give every kernel its dispatcher (nothing is compiled yet: each
    compiles, or loads from the cache, at its first call with new argument types)."""
    global _compiled, prange
    if _compiled:
        return
    with _lock:
        if _compiled:
            return
        import numba
        for module in KERNEL_MODULES:      # every kernel defined before any is dispatched
            importlib.import_module(_module_name(module))
        if not numba.config.DISABLE_JIT:
            prange = numba.prange
        cache = _cache_class()
        for k in list(_KERNELS):
            dispatcher = numba.njit(parallel=k.parallel, **_OPTIONS)(k.py_func)
            if not numba.config.DISABLE_JIT:
                dispatcher._cache = cache(k.py_func)
            k._dispatcher = dispatcher
        _compiled = True


@contextlib.contextmanager
def interpreted():
    """Meanwhile, in this thread, a kernel runs as its Python function unless the kernels
    are compiled already (module docstring): numba is neither imported nor loaded."""
    _interpreted.depth += 1
    try:
        yield
    finally:
        _interpreted.depth -= 1


def _module_name(path):
    return "swqa_core." + path[:-3].replace("/", ".")


@functools.lru_cache(maxsize=1)
def kernel_digest():
    """The key of the cache: ``source_digest`` of this package."""
    return source_digest(_PACKAGE)


def source_digest(package):
    """SHA-256 (hex) of numba's version and of the sources, in the package directory
    ``package``, of this module (the compiler's options) and of KERNEL_MODULES, in
    their order."""
    from importlib.metadata import version
    digest = hashlib.sha256(version("numba").encode())
    for module in ("jit.py",) + KERNEL_MODULES:
        digest.update(module.encode() + b"\0" + (Path(package) / module).read_bytes())
    return digest.hexdigest()


def cache_directory():
    """Where compiled kernels are kept: ``$NUMBA_CACHE_DIR/swqa_core-<digest>`` when that
    variable is set, else ``<package>/__pycache__/kernels-<digest>`` when the package's
    directory is writable (a source tree or a venv), else
    ``~/.cache/swqa_core/kernels-<digest>``; <digest> is 16 hex digits of
    ``kernel_digest``."""
    tag = kernel_digest()[:16]
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"]) / f"swqa_core-{tag}"
    if os.access(_PACKAGE, os.W_OK):
        return _PACKAGE / "__pycache__" / f"kernels-{tag}"
    return Path.home() / ".cache" / "swqa_core" / f"kernels-{tag}"


@functools.lru_cache(maxsize=1)
def _locator_class():
    """A numba cache locator that puts every kernel in ``cache_directory()`` and stamps
    it with ``kernel_digest()`` (not with the kernel's own file)."""
    from numba.core.caching import _CacheLocator

    directory = cache_directory()

    class KernelLocator(_CacheLocator):
        def __init__(self, py_func, py_file):
            self._lineno = py_func.__code__.co_firstlineno
            # a subdirectory per source directory: model/ and control/ may hold kernels
            # of one name (numba names an entry by file name, function and line)
            self._path = directory / Path(py_file).parent.name

        def get_cache_path(self):
            return str(self._path)

        def get_source_stamp(self):
            return kernel_digest()

        def get_disambiguator(self):
            return str(self._lineno)

        @classmethod
        def from_function(cls, py_func, py_file):
            self = cls(py_func, py_file)
            try:
                self.ensure_cache_path()
            except OSError:
                return None
            return self

    return KernelLocator


@functools.lru_cache(maxsize=1)
def _cache_class():
    """numba's FunctionCache with only the kernel locator (``_locator_class``)."""
    from numba.core.caching import CompileResultCacheImpl, FunctionCache

    class Impl(CompileResultCacheImpl):
        _locator_classes = [_locator_class()]

    class KernelCache(FunctionCache):
        _impl_class = Impl

    return KernelCache


WARM_MARKER = "warm"    # written into the cache directory once every kernel was flown there


def prune_caches(directory):
    """Remove the caches of other sources beside ``directory`` in this package's own
    __pycache__ (never under a shared $NUMBA_CACHE_DIR); returns how many."""
    if directory.parent != _PACKAGE / "__pycache__":
        return 0
    stale = [d for d in directory.parent.glob("kernels-*") if d != directory and d.is_dir()]
    for d in stale:
        shutil.rmtree(d, ignore_errors=True)
    return len(stale)
