"""Offline closed-loop simulation: RK4 at the plant rate, the command held over each
control period (zero-order hold), the controller stepped at the control rate.

Plant and controller share one clock: tick n is at t_n = n / control_rate. At each tick
the controller answers the measured state (``PlantSimulator.measure``, the true state
unless the scenario's sensors say otherwise) and the plant holds the answer over the
period (``PlantSimulator.advance``): the very calls the plant node makes, and the
controller is the very stepper object the controller node steps. A compiled law (lq,
trim) flies the whole loop in one kernel call (swqa_core.sim.closed_loop: the same
kernels, in the same order, as those calls); any other law (the px4 and ardupilot
baselines) is stepped from Python, tick by tick, through the same compiled plant.
"""

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .record import REF_FIELDS, FlightRecord
from ..control.factory import make_controller
from ..control.lq_bj import LQ, OPEN_LOOP, REFERENCE, command_of
from .closed_loop import DETAIL_COLUMNS, SERIES_COLUMNS, fly_flights
from .plant import PeriodReport, PlantSimulator, initial_state

__all__ = ["simulate", "fly", "reference_samples", "SimulationResult", "flight_record",
           "compiled_law"]


@dataclass
class SimulationResult:
    record: FlightRecord   # the true states
    outputs: Sequence      # controller output (Command) per tick
    clipped: np.ndarray    # (n,) bool: an actuator limit (clip or rate) acted over period n
    measured: np.ndarray   # (n+1, 6) the states the controller read
    periods: Sequence      # PeriodReport per period (n)


def simulate(scenario, design=None, path=None, law=None, model=None):
    """Fly ``scenario`` offline; returns a SimulationResult with the FlightRecord.

    ``path`` (the reference) and ``design`` (of the lq law) are computed from the scenario
    unless given; ``law`` (a stepper with ``step(t, measured_state, ref)``) defaults to the
    scenario's ``controller.law`` (control.make_controller); ``model`` replaces the
    scenario's plant model.
    """
    path = path or scenario.reference_path()
    sim = scenario.simulation
    if law is None:
        if scenario.controller.law == "lq":
            design = design or scenario.controller_design(path)
        law = make_controller(scenario, 1.0 / sim.control_rate, design=design)
    refs = reference_samples(path, sim)
    plant = PlantSimulator(scenario, initial_state(refs[0]), model)
    return fly(plant, law, refs, sim, modelled=not scenario.actuators.ideal,
               columns=path.tick_columns(sim))


def reference_samples(path, simulation):
    """The ReferenceSample of each tick t_0..t_n of ``simulation`` on ``path`` (a tuple,
    computed once per path and clock: ReferencePath.tick_samples)."""
    return path.tick_samples(simulation)


def compiled_law(law):
    """The kind (OPEN_LOOP, LQ) of a law the compiled closed loop flies, or None."""
    from ..control.lq_bj import ControlLaw
    from ..control.trim import TrimLaw
    if type(law) is ControlLaw:
        return LQ
    if type(law) is TrimLaw:
        return OPEN_LOOP
    return None


def fly(plant, law, refs, simulation, modelled, columns=None):
    """The closed loop: at each tick the law answers the measured state, the plant holds
    the answer over the period (the order of the plant node's calls). Returns the
    SimulationResult.

    Parameters
    ----------
    plant : PlantSimulator at tick 0; law : a reset control law (control.base).
    refs : ReferenceSample per tick (``reference_samples``).
    simulation : SimulationConfig (the tick clock).
    modelled : bool, record the commanded and the actual thrust (actuators not ideal).
    columns : None, or {field: (n+1,) array} of ``refs`` (ReferencePath.tick_columns):
        the record's reference series, computed from ``refs`` otherwise.

    A compiled law flies in one kernel call (module docstring); the plant and the law
    end in the state of the flight's end either way.
    """
    if columns is None:
        columns = {f: np.array([getattr(r, f) for r in refs]) for f in REF_FIELDS}
    kind = compiled_law(law)
    if kind is not None:
        return _fly_compiled(plant, law, kind, refs, columns, simulation, modelled)
    n = simulation.control_steps
    states, measured, outputs, thrusts, moments, periods = [], [], [], [], [], []
    winds, alphas, commanded, actual, limited = [], [], [], [], []
    for i in range(n + 1):
        t = simulation.tick_time(i)
        states.append(plant.state)
        winds.append(plant.wind_at(t))
        alphas.append(plant.air_data(t).alpha)
        seen = plant.measure(i)
        out = law.step(t, seen, refs[i])
        commanded.append(out.thrust)
        measured.append(seen)
        outputs.append(out)
        if i == n:
            thrust, moment = plant.actuators.apply(out.thrust, out.moment)[:2]
        else:
            report = plant.advance(t, out.thrust, out.moment)
            periods.append(report)
            if i == 0:
                actual.append(report.thrust)
            actual.append(report.actual_thrust)
            limited.append(report.limited)
            thrust, moment = report.thrust, report.moment
        thrusts.append(thrust)
        moments.append(moment)
    record = FlightRecord(
        t=_tick_times(simulation), state=np.array(states),
        ref={f: columns[f] for f in REF_FIELDS},
        thrust=np.array(thrusts), moment=np.array(moments),
        wind=np.array(winds) if plant.wind is not None else None,
        commanded_thrust=np.array(commanded) if modelled else None,
        actual_thrust=np.array(actual) if modelled else None,
        alpha=np.array(alphas))
    return SimulationResult(record, outputs, np.array(limited), np.array(measured), periods)


def _tick_times(simulation):
    return np.array([simulation.tick_time(i) for i in range(simulation.control_steps + 1)])


def flight_record(flown, t, ref, windy, modelled, flight=None):
    """The FlightRecord of compiled flights (closed_loop.FlownFlights): of flight
    ``flight`` (an index: series (n+1, ...)), or of all (None: the flight first,
    (F, n+1, ...)). ``t`` (n+1,) the tick times, ``ref`` {field: (n+1,) or (F, n+1)} the
    reference series, ``windy`` / ``modelled`` whether the wind / the commanded and
    actual thrust series are kept."""
    pick = slice(None) if flight is None else flight
    states = flown.states[pick]

    def column(name):
        return flown.series[SERIES_COLUMNS.index(name), pick]

    wind = np.stack([column("wind_x"), column("wind_z")], axis=-1) if windy else None
    return FlightRecord(
        t=t, state=states, ref=ref, thrust=column("thrust"),
        moment=column("moment"), wind=wind,
        commanded_thrust=column("commanded_thrust") if modelled else None,
        actual_thrust=column("actual_thrust") if modelled else None, alpha=column("alpha"))


def _fly_compiled(plant, law, kind, refs, columns, simulation, modelled):
    n = simulation.control_steps
    rows = np.column_stack([columns[name] for name in REFERENCE])
    flown = fly_flights([plant], [law], [rows], simulation.control_rate, details=True,
                        write_back=True)
    record = flight_record(flown, _tick_times(simulation),
                           {f: columns[f] for f in REF_FIELDS}, plant.wind is not None,
                           modelled, flight=0)
    details = flown.details[0]
    columns = dict(zip([name for name, _ in DETAIL_COLUMNS],
                       np.split(details, np.cumsum([size for _, size in DETAIL_COLUMNS])[:-1],
                                axis=1)))
    limited = flown.series[SERIES_COLUMNS.index("limited"), 0, :n] != 0.0
    return SimulationResult(
        record, _Items(n + 1, lambda i: command_of(columns["command"][i], refs[i], kind)),
        limited, np.ascontiguousarray(columns["measured"]),
        _Items(n, lambda i: PeriodReport.from_values(columns["report"][i].tolist())))


class _Items(Sequence):
    """A read-only sequence whose items are made on first access (the Commands and
    PeriodReports of a compiled flight: most callers read none of them)."""

    def __init__(self, count, make):
        self._items = [None] * count
        self._make = make

    def __len__(self):
        return len(self._items)

    def __getitem__(self, index):
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self._items)))]
        if index < 0:
            index += len(self._items)
        if not 0 <= index < len(self._items):
            raise IndexError("index out of range")
        if self._items[index] is None:
            self._items[index] = self._make(index)
        return self._items[index]
