"""The flights of a campaign chunk, flown at once through swqa_core's one plant, control
law and metrics.

Each flight is its resolved scenario (``Scenario.with_values`` of the base). The flights
whose law is ``lq`` or ``trim`` are grouped by what chooses code paths (the tick clock,
``structure`` of their PlantSimulator and law: which models are on) and each group is
flown as one stack (swqa_core.batch.stack): every number of the plant, the law and the
reference an (F,) array where the flights differ, through the very functions a single
offline run calls (``simulate.fly``, ``flight_metrics``). The flights of the baselines
(``px4``, ``ardupilot``: mode logic per flight) are flown one by one with ``simulate``.

The reference path, its samples and the controller design depend on the design model
and the path only; ``DesignCache`` computes each once per distinct value of the keys
they depend on (``design.*``, ``path.*``, ``filter.*``), so a campaign that varies only
the plant designs once. A flight equals ``simulate(its scenario)`` to ~1e-13 (numpy's
SIMD exp and atan2 against the C library's, swqa_core.batch), and never depends on the
other flights of its chunk.
"""

from dataclasses import dataclass, fields

import numpy as np

from ..analysis.metrics import flight_metrics, scenario_metrics
from ..analysis.outcome import REFUSED, criterion_columns, describe
from ..batch import stack, structure
from ..control.factory import make_controller
from ..design.reference import ReferenceSample
from ..errors import SwqaError
from ..sim.plant import PlantSimulator, initial_state
from ..sim.simulate import fly, reference_samples, simulate

__all__ = ["METRICS", "SERIES", "SERIES_STEP", "DesignCache", "FlightOutcome",
           "fly_flights", "flight_reasons", "series_grid"]

# The metric columns of the result table, in order (flight_metrics' keys; those of the
# wind and actuator models are NaN for the flights without them): the outcome's criteria
# (margin and crossing time each, analysis.outcome), the path-tracking check, the rest.
METRICS = (
    *criterion_columns(), "time_to_level", "diverged_at", "tracking_ok",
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
        refs = self.references(scenario)
        key = id(refs)
        if key not in self._columns:
            self._columns[key] = (refs, {f.name: np.array([getattr(r, f.name) for r in refs])
                                         for f in fields(ReferenceSample)})
        return self._columns[key][1]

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


def fly_flights(scenarios, cache=None, grid=None):
    """Fly resolved scenarios (a list; an entry may be the error that resolving its
    flight raised) and return their FlightOutcome, in order. ``grid``: the times [s] of
    the series (default: every SERIES_STEP of the first scenario's flight)."""
    cache = cache if cache is not None else DesignCache()
    valid = [sc for sc in scenarios if not isinstance(sc, Exception)]
    grid = grid if grid is not None else (series_grid(valid[0]) if valid else np.zeros(0))
    count = len(scenarios)
    metrics = {name: np.full(count, np.nan) for name in METRICS}
    verdict = FlightOutcome(metrics, [REFUSED] * count, [()] * count, [""] * count,
                            {name: None for name in SERIES})
    groups, laws = {}, {}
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
        law = cache.law(sc, design)
        plant = PlantSimulator(sc, initial_state(cache.references(sc)[0]))
        sim = sc.simulation
        if id(law) not in laws:
            laws[id(law)] = structure(law)
        key = ((sim.plant_rate, sim.control_rate, sim.duration), sc.actuators.ideal,
               structure(plant), laws[id(law)])
        groups.setdefault(key, []).append((i, sc, plant, law))
    for members in groups.values():
        indices = [m[0] for m in members]
        _store(verdict, indices, _fly_stack(members, cache), grid)
    for name in SERIES:
        if verdict.series[name] is None:
            verdict.series[name] = np.full((count, len(grid)), np.nan, dtype=np.float32)
    return verdict


def _fly_one(sc, cache):
    """(metrics dict, record) of one flight of a baseline law."""
    result = simulate(sc, path=cache.path(sc))
    return scenario_metrics(result.record, sc), result.record


def _fly_stack(members, cache):
    """(metrics dict of (F,) arrays, record of the F flights) of one group."""
    scenarios = [m[1] for m in members]
    first = scenarios[0]
    plant = stack([m[2] for m in members])
    law = stack([m[3] for m in members])
    refs = cache.references(first)
    if any(cache.references(sc) is not refs for sc in scenarios):
        refs = _stacked_references([cache.reference_columns(sc) for sc in scenarios])
    with np.errstate(all="ignore"):
        result = fly(plant, law, refs, first.simulation, not first.actuators.ideal,
                     flights=len(members))
        path = stack([sc.path for sc in scenarios])
        out = flight_metrics(result.record, plant.model, path.t_N, path.VN,
                             stack([sc.tracking for sc in scenarios]),
                             stack([sc.outcome for sc in scenarios]))
    return out, result.record


def _stacked_references(columns):
    """ReferenceSamples per tick whose fields are (F,) arrays, from each flight's
    reference columns (DesignCache.reference_columns)."""
    names = list(columns[0])
    stacked = {name: np.stack([c[name] for c in columns], axis=-1) for name in names}
    ticks = len(stacked[names[0]])
    return [ReferenceSample(**{name: stacked[name][i] for name in names})
            for i in range(ticks)]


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
