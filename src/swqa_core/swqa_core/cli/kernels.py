"""``python -m swqa_core.cli.kernels``: compile every kernel into the on-disk cache, or
load it from there (``--if-needed``: nothing to do when the cache of these sources is
warm). ``make setup`` runs it once, so that no node or test compiles at start-up.

It flies a short flight of every plant model and compiled law, offline and in a batch,
and makes the scalar calls of the nodes and of the design: every argument type the
project uses is compiled (swqa_core.jit keeps the cache).
"""

import math
import sys
import time

from ..control.lq_bj import control_law, incremental_state
from ..jit import WARM_MARKER, cache_directory, compiled, prune_caches
from ..model.aero import paper_coefficients, stall_blend, stall_coefficients
from ..model.dynamics import rk4_hold, wrap_angle
from ..scenario import load_scenario
from ..sim.closed_loop import fly_flights, reference_rows
from ..sim.plant import PlantSimulator, initial_state
from ..sim.simulate import simulate

__all__ = ["warm_up", "fly_every_kernel", "main"]


def fly_every_kernel():
    """Compile (or load) every kernel with the argument types the project calls it with:
    a short flight of every plant model under the lq and trim laws offline and in a
    batch (serial and parallel), and the scalar calls of the nodes and of the design."""
    short = {"simulation.duration": 0.02}
    for name, law in (("S2_real", "lq"), ("S2", "lq"), ("S2_real", "trim")):
        sc = load_scenario(name, {**short, "controller.law": law})
        record = simulate(sc).record
        sc.model().air_data(tuple(record.state[:, i] for i in range(6)),    # the metrics'
                            (record.wind[:, 0], record.wind[:, 1]) if record.wind is not None
                            else (0.0, 0.0))
    sc = load_scenario("S2_real", short)
    path = sc.reference_path()
    refs = [path.sample(sc.simulation.tick_time(i)) for i in range(sc.simulation.control_steps + 1)]
    rows = reference_rows(refs)
    design = sc.controller_design(path)
    for threads in (1, 2):
        plants = [PlantSimulator(sc, initial_state(refs[0])) for _ in range(2)]
        fly_flights(plants, [control_law(design, 0.005)] * 2, [rows] * 2,
                    sc.simulation.control_rate, threads=threads)
    plant = PlantSimulator(sc, initial_state(refs[0]))          # the plant node's calls
    law = control_law(design, 0.005)                              # the controller node's
    for n in range(2):
        t = sc.simulation.tick_time(n)
        command = law.step(t, plant.measure(n), refs[n])
        plant.advance(t, command.thrust, command.moment)
        plant.air_data(t), plant.wind_at(t), plant.disturbance_at(t)
        plant.wind.stages(t, 1), plant.wind.deterministic(t)
    plant.actuators.apply(1.0, 0.0)
    model = sc.design_model()
    model.forces(1.0, 0.1), model.force_derivatives(1.0, 0.1)
    model.derivative(plant.state, 1.0, 0.0)
    rk4_hold(model, plant.state, 0.0, 1.0, 0.0, None, 1e-3, 1)
    incremental_state(plant.state, refs[0])
    wrap_angle(math.pi), stall_blend(0.1, 0.2, 50.0)
    coef = sc.aircraft.aero.per_radian()
    paper_coefficients(0.1, coef), stall_coefficients(0.1, (coef, 0.2, 50.0, 0.25))


def warm_up():
    """Compile (or load from the cache) every kernel with the argument types the project
    calls it with: fly a short flight of every plant model and compiled law offline, in
    a batch and through the scalar calls of the nodes. Returns the wall time [s]."""
    started = time.perf_counter()
    fly_every_kernel()
    return time.perf_counter() - started


def main(argv=None):
    import argparse
    parser = argparse.ArgumentParser(
        prog="python -m swqa_core.cli.kernels",
        description="Compile every kernel into the on-disk cache (or load it from there).")
    parser.add_argument("--if-needed", action="store_true",
                        help="do nothing if warm_up has filled the cache of these sources")
    args = parser.parse_args(argv)
    marker = cache_directory() / WARM_MARKER
    if args.if_needed and marker.is_file():
        print(f"swqa_core kernels: cached in {cache_directory()}")
        return 0
    started = time.perf_counter()
    compiled()
    warm_up()
    marker.parent.mkdir(parents=True, exist_ok=True)
    marker.write_text("")
    stale = prune_caches(cache_directory())
    print(f"swqa_core kernels: {time.perf_counter() - started:.1f} s to compile or load "
          f"every kernel, cache {cache_directory()}"
          + (f" ({stale} caches of earlier sources removed)" if stale else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
