"""The flights of a campaign chunk, flown at once through swqa_core's one plant, control
law and metrics.

Each flight is its resolved scenario (``Scenario.with_values`` of the base). The flights
whose law is ``lq`` or ``trim`` are grouped by what fixes the shapes of their series
(the tick clock, the sensor delay, whether the wind and the actuator models are on, the
aerodynamic model) and flown BATCH flights per call of the compiled closed loop
(swqa_core.sim.closed_loop): every flight's own PlantSimulator and law, built as a single
run builds them, through the very kernels a single run (``simulate``), the plant node
and the controller node run, so a flight's series are those of its single run bit for
bit. The metrics are ``flight_metrics`` of each batch's FlightRecord (numpy, over its
flights at once). With more than one thread, the compiled calls run on a thread of
their own while this one builds the next batch and evaluates the last's metrics. The
flights of the baselines (``px4``, ``ardupilot``: Python laws) are flown one by one with
``simulate``, through the compiled plant.

The reference path, its samples and the controller design depend on the design model
and the path only; ``DesignCache`` computes each once per distinct value of the keys
they depend on (``design.*``, ``path.*``, ``filter.*``), so a campaign that varies only
the plant designs once. A group flies on ``threads`` threads (default: the
``OMP_NUM_THREADS`` of the environment, which Dask sets to 1 in its workers, else every
core this process may use); a flight never depends on the other flights of its chunk,
nor on the threads.
"""

import os
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from ..analysis.metrics import flight_metrics, hover_of, scenario_metrics
from ..sim.record import REF_FIELDS
from ..analysis.outcome import REFUSED, criterion_columns, describe
from ..batch import stack
from ..control.factory import make_controller
from ..control.lq_bj import REFERENCE
from ..errors import SwqaError
from ..sim.closed_loop import fly_flights as fly_compiled
from ..sim.plant import PlantSimulator, initial_state
from ..sim.simulate import flight_record, reference_samples, simulate

__all__ = ["METRICS", "SERIES", "SERIES_STEP", "DesignCache", "FlightOutcome",
           "fly_flights", "flight_reasons", "series_grid", "default_threads"]

# The metric columns of the result table, in order (flight_metrics' keys; those of the
# wind and actuator models are NaN for the flights without them): the outcome's criteria
# (margin and crossing time each, analysis.outcome), the path-tracking check, the rest.
METRICS = (
    *criterion_columns(), "time_to_level", "time_to_hover", "diverged_at", "tracking_ok",
    "tracking_altitude_margin", "tracking_altitude_at", "tracking_sink_rate_margin",
    "tracking_sink_rate_at", "vertical_force_margin", "iae_y", "iae_dy",
    "iae_y_l1", "iae_dy_l1", "max_position_error", "altitude_lost", "altitude_change", "sink_rate_max",
    "alpha_abs_max_deg", "alpha_min_deg", "alpha_max_deg", "alpha_min_after_0_5s_deg",
    "alpha_max_after_0_5s_deg", "stall_time", "min_thrust", "max_thrust",
    "max_thrust_over_weight", "final_speed", "final_gamma_deg", "final_airspeed",
    "wind_x_min", "wind_x_max", "wind_z_min", "wind_z_max", "commanded_thrust_min",
    "commanded_thrust_max", "actual_thrust_min", "actual_thrust_max")
SERIES = ("altitude_change", "altitude_error", "alpha_deg")   # for the report's bands
SERIES_STEP = 0.02                         # [s] their sampling
_BATCHED_LAWS = ("lq", "trim")


@dataclass
class FlightOutcome:
    """What a chunk gives: per flight (in the order asked) its metrics, outcome and its
    reasons, and the series sampled every SERIES_STEP.

    metrics : {metric: (F,) array} for METRICS (NaN where a flight has none).
    outcome : list of F classes (analysis.outcome.OUTCOMES, or ``refused``).
    criteria : list of F tuples of the broken criteria ('scenario' or 'design' for a
        refused flight).
    reasons : list of F strings: each broken criterion with its margin and crossing time,
        or why the flight was refused; '' for a success.
    series : {name: (F, S) float32 array} for SERIES, NaN for flights that did not fly.
    """

    metrics: dict
    outcome: list
    criteria: list
    reasons: list
    series: dict


class DesignCache:
    """Reference paths, their tick samples, controller designs and laws by the values of
    the keys each depends on; a design that fails its checks is cached as its error."""

    def __init__(self):
        self._paths, self._refs, self._designs, self._columns, self._laws = {}, {}, {}, {}, {}

    @staticmethod
    def path_key(scenario):
        """The design model and the path (their section objects, compared by value):
        what ReferencePath depends on."""
        return (scenario.design.aircraft, scenario.path)

    def path(self, scenario):
        key = self.path_key(scenario)
        if key not in self._paths:
            self._paths[key] = scenario.reference_path()
        return self._paths[key]

    def references(self, scenario):
        """The ReferenceSample of every tick of the scenario's clock."""
        sim = scenario.simulation
        key = (self.path_key(scenario), sim.control_rate, sim.duration)
        if key not in self._refs:
            self._refs[key] = reference_samples(self.path(scenario), sim)
        return self._refs[key]

    def reference_columns(self, scenario):
        """{field: (n+1,) array} of ``references`` (to stack the samples of several)."""
        return self._reference_arrays(scenario)[1]

    def reference_rows(self, scenario):
        """(n+1, 9) the REFERENCE rows of ``references``, what the compiled laws read."""
        return self._reference_arrays(scenario)[2]

    def _reference_arrays(self, scenario):
        refs = self.references(scenario)
        key = id(refs)
        if key not in self._columns:
            columns = self.path(scenario).tick_columns(scenario.simulation)
            self._columns[key] = (refs, columns,
                                  np.column_stack([columns[name] for name in REFERENCE]))
        return self._columns[key]

    def law(self, scenario, design):
        """A reset control law of the scenario's lq (of ``design``) or trim law, shared by
        the flights it is stacked for (``stack`` copies it; it is never stepped)."""
        period = 1.0 / scenario.simulation.control_rate
        key = (id(design), scenario.controller.law, period)
        if key not in self._laws:
            self._laws[key] = (design, make_controller(scenario, period, design=design))
        return self._laws[key][1]

    def design(self, scenario):
        """The ControllerDesign of the scenario's lq law, or the SwqaError it raised."""
        key = (scenario.design, scenario.filter, scenario.path)
        if key not in self._designs:
            try:
                self._designs[key] = scenario.controller_design(self.path(scenario))
            except SwqaError as exc:
                self._designs[key] = exc
        return self._designs[key]


def flight_reasons(criteria, metrics, k=None):
    """'; '-joined text of the broken ``criteria`` of flight ``k`` of ``metrics``: each
    with its margin and the time it was first crossed ('' for none)."""
    return "; ".join(describe(criteria, metrics, k))


def default_threads():
    """The threads a chunk flies on: ``OMP_NUM_THREADS`` when set (Dask sets 1 in its
    workers), else the cores this process may run on."""
    value = os.environ.get("OMP_NUM_THREADS", "")
    if value.strip().isdigit() and int(value) > 0:
        return int(value)
    return len(os.sched_getaffinity(0))


def fly_flights(scenarios, cache=None, grid=None, threads=None):
    """Fly resolved scenarios (a list; an entry may be the error that resolving its
    flight raised) and return their FlightOutcome, in order. ``grid``: the times [s] of
    the series (default: every SERIES_STEP of the first scenario's flight); ``threads``:
    of the compiled closed loop (default ``default_threads()``)."""
    cache = cache if cache is not None else DesignCache()
    threads = default_threads() if threads is None else int(threads)
    valid = [sc for sc in scenarios if not isinstance(sc, Exception)]
    grid = grid if grid is not None else (series_grid(valid[0]) if valid else np.zeros(0))
    count = len(scenarios)
    metrics = {name: np.full(count, np.nan) for name in METRICS}
    verdict = FlightOutcome(metrics, [REFUSED] * count, [()] * count, [""] * count,
                            {name: None for name in SERIES})
    groups = {}
    for i, sc in enumerate(scenarios):
        if isinstance(sc, Exception):
            verdict.criteria[i], verdict.reasons[i] = ("scenario",), f"scenario refused: {sc}"
            continue
        design = None
        if sc.controller.law == "lq":
            design = cache.design(sc)
            if isinstance(design, Exception):
                verdict.criteria[i] = ("design",)
                verdict.reasons[i] = f"design refused: {design}"
                continue
        if sc.controller.law not in _BATCHED_LAWS:
            _store(verdict, [i], _fly_one(sc, cache), grid)
            continue
        sim = sc.simulation
        key = ((sim.plant_rate, sim.control_rate, sim.duration), sc.sensors.delay_ticks,
               sc.wind.active, sc.actuators.ideal, sc.aero.model)
        groups.setdefault(key, []).append((i, sc, design))
    for members in groups.values():
        for indices, flown in _fly_group(members, cache, threads):
            _store(verdict, indices, flown, grid)
    for name in SERIES:
        if verdict.series[name] is None:
            verdict.series[name] = np.full((count, len(grid)), np.nan, dtype=np.float32)
    return verdict


def _fly_one(sc, cache):
    """(metrics dict, record) of one flight of a baseline law."""
    result = simulate(sc, path=cache.path(sc))
    return scenario_metrics(result.record, sc), result.record


def _fly_group(members, cache, threads):
    """Yield (indices, (metrics dict of (B,) arrays, record of the B flights)) of the
    flights of one group, BATCH at a time: each flight's PlantSimulator and law built as a
    single run builds them, each batch flown in one compiled call. With ``threads`` > 1
    the calls run on a thread of their own (their kernels release the GIL) while this
    thread builds the next batch and evaluates the last one's metrics: the two overlap.
    With one thread, one after the other."""
    batches = [members[lo:lo + BATCH] for lo in range(0, len(members), BATCH)]
    with (ThreadPoolExecutor(1) if threads > 1 else _Inline()) as pool:
        flying = []                  # (members, plants, future), in the order submitted
        for batch in batches + [None]:
            if batch is not None:
                plants, laws, rows, rate = _build(batch, cache)
                flying.append((batch, plants, pool.submit(fly_compiled, plants, laws, rows,
                                                          rate, threads=threads)))
            if len(flying) == 2 or batch is None and flying:
                done, plants, future = flying.pop(0)
                yield [m[0] for m in done], _outcome(done, plants, future.result(), cache)


BATCH = 64      # flights per compiled call of a group (the calls and the Python overlap)


class _Inline:
    """An executor that runs what is submitted at once, on this thread."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def submit(self, function, *args, **kwargs):
        future = Future()
        future.set_result(function(*args, **kwargs))
        return future


def _build(members, cache):
    """(plants, laws, reference rows, control rate) of the flights ``members``."""
    scenarios = [m[1] for m in members]
    plants = [PlantSimulator(sc, initial_state(cache.references(sc)[0])) for sc in scenarios]
    laws = [cache.law(sc, m[2]) for sc, m in zip(scenarios, members)]
    rows = [cache.reference_rows(sc) for sc in scenarios]
    return plants, laws, rows, scenarios[0].simulation.control_rate


def _outcome(members, plants, flown, cache):
    """(metrics dict of (B,) arrays, record) of the flown flights ``members``."""
    scenarios = [m[1] for m in members]
    first = scenarios[0]
    sim = first.simulation
    columns = [cache.reference_columns(sc) for sc in scenarios]
    if all(c is columns[0] for c in columns):
        ref = {f: columns[0][f] for f in REF_FIELDS}
    else:
        ref = {f: np.stack([c[f] for c in columns]) for f in REF_FIELDS}
    t = np.array([sim.tick_time(i) for i in range(sim.control_steps + 1)])
    record = flight_record(flown, t, ref, first.wind.active, not first.actuators.ideal)
    with np.errstate(all="ignore"):
        path = stack([sc.path for sc in scenarios])
        out = flight_metrics(record, stack([p.model for p in plants]), path.t_N, path.VN,
                             stack([sc.tracking for sc in scenarios]),
                             stack([sc.outcome for sc in scenarios]),
                             hover_of(path))
    return out, record


def _store(verdict, indices, flown, grid):
    """Write the metrics, outcomes and series of flights ``indices`` into ``verdict``."""
    out, record = flown
    count = len(indices)
    columns = {name: np.broadcast_to(np.asarray(out[name], dtype=float), (count,))
               for name in METRICS if name in out}
    state = record.state.reshape((count,) + record.state.shape[-2:])
    finite = np.isfinite(state).all(axis=(-1, -2))
    outcomes = [out["outcome"]] if isinstance(out["outcome"], str) else out["outcome"]
    criteria = [out["criteria"]] if isinstance(out["outcome"], str) else out["criteria"]
    for j, i in enumerate(indices):
        for name, values in columns.items():
            verdict.metrics[name][i] = values[j]
        verdict.outcome[i], verdict.criteria[i] = outcomes[j], tuple(criteria[j])
        verdict.reasons[i] = flight_reasons(criteria[j], columns, j)
    series = verdict.series
    for name, values in _flight_series(record, count).items():
        if series[name] is None:
            series[name] = np.full((len(verdict.outcome), len(grid)), np.nan, dtype=np.float32)
        for j, i in enumerate(indices):
            series[name][i] = np.interp(grid, record.t, values[j]) if finite[j] else np.nan


def series_grid(scenario):
    """The times [s] of the series of a flight of ``scenario``: every SERIES_STEP."""
    duration = scenario.simulation.duration
    return np.linspace(0.0, duration, int(round(duration / SERIES_STEP)) + 1)


def _flight_series(record, count):
    """{name: (F, n+1)} of SERIES: h - h(0) [m], h - h-bar [m] and alpha [deg]."""
    z = record.state[..., 1].reshape(count, -1)
    z_ref = np.broadcast_to(record.ref["Z"], z.shape)
    alpha = record.alpha.reshape(count, -1)
    return {"altitude_change": -(z - z[:, :1]), "altitude_error": -(z - z_ref),
            "alpha_deg": np.degrees(alpha)}
