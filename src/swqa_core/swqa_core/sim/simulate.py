"""Offline closed-loop simulation: RK4 at the plant rate, the command held over each
control period (zero-order hold), the controller stepped at the control rate.

Plant and controller share one clock: tick n is at t_n = n / control_rate. At each tick
the controller answers the measured state (``PlantSimulator.measure``, the true state
unless the scenario's sensors say otherwise) and the plant holds the answer over the
period (``PlantSimulator.advance``): the very calls the plant node makes, and the
controller is the very stepper object the controller node steps.
"""

from dataclasses import dataclass

import numpy as np

from ..analysis.metrics import REF_FIELDS, FlightRecord
from ..control.factory import make_controller
from .plant import PlantSimulator, initial_state

__all__ = ["simulate", "fly", "reference_samples", "SimulationResult"]


@dataclass
class SimulationResult:
    record: FlightRecord   # the true states
    outputs: list          # controller output per tick
    clipped: np.ndarray    # (n,) bool: an actuator limit (clip or rate) acted over period n
    measured: np.ndarray   # (n+1, 6) the states the controller read
    periods: list          # PeriodReport per period (n)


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
    return fly(plant, law, refs, sim, modelled=not scenario.actuators.ideal)


def reference_samples(path, simulation):
    """The ReferenceSample of each tick t_0..t_n of ``simulation`` on ``path``."""
    return [path.sample(simulation.tick_time(i)) for i in range(simulation.control_steps + 1)]


def fly(plant, law, refs, simulation, modelled, flights=None):
    """The closed loop: at each tick the law answers the measured state, the plant holds
    the answer over the period (the order of the plant node's calls). Returns the
    SimulationResult.

    Parameters
    ----------
    plant : PlantSimulator at tick 0; law : a reset control law (control.base).
    refs : ReferenceSample per tick (``reference_samples``).
    simulation : SimulationConfig (the tick clock).
    modelled : bool, record the commanded and the actual thrust (actuators not ideal).
    flights : None for one flight; F for a stacked plant and law (swqa_core.batch): each
        series of the record then has the flight first, (F, n+1, ...), ``clipped`` is
        (F, n), and the per-tick objects are not kept (``outputs``, ``measured`` and
        ``periods`` are None: F flights of them would not fit in memory).
    """
    n = simulation.control_steps
    xp = plant.xp
    keep = flights is None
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
        if keep:
            measured.append(seen)
            outputs.append(out)
        if i == n:
            thrust, moment = plant.actuators.apply(out.thrust, out.moment, xp)[:2]
        else:
            report = plant.advance(t, out.thrust, out.moment)
            if keep:
                periods.append(report)
            if i == 0:
                actual.append(report.thrust)
            actual.append(report.actual_thrust)
            limited.append(report.limited)
            thrust, moment = report.thrust, report.moment
        thrusts.append(thrust)
        moments.append(moment)
    record = FlightRecord(
        t=np.array([simulation.tick_time(i) for i in range(n + 1)]),
        state=_series(states, flights),
        ref={f: _reference_series([getattr(r, f) for r in refs]) for f in REF_FIELDS},
        thrust=_series(thrusts, flights), moment=_series(moments, flights),
        wind=_series(winds, flights) if plant.wind is not None else None,
        commanded_thrust=_series(commanded, flights) if modelled else None,
        actual_thrust=_series(actual, flights) if modelled else None,
        alpha=_series(alphas, flights))
    return SimulationResult(record, outputs if keep else None, _series(limited, flights),
                            _series(measured, None) if keep else None,
                            periods if keep else None)


def _series(samples, flights):
    """The samples of each tick as one array: (n, ...) for one flight; for F stacked
    flights, whose samples hold floats (equal for all) or (F,) arrays, (F, n, ...)."""
    if flights is None:
        return np.array(samples)
    shape = (flights,)

    def columns(sample):
        if isinstance(sample, tuple):
            return np.array([np.broadcast_to(v, shape) for v in sample])
        return np.broadcast_to(sample, shape)

    out = np.array([columns(sample) for sample in samples])
    return np.ascontiguousarray(np.moveaxis(out, -1, 0))


def _reference_series(values):
    """One reference field over the ticks: (n,) when the flights share the reference,
    (F, n) when they do not (stacked ReferenceSamples of several designs)."""
    out = np.array(values)
    return out.T.copy() if out.ndim == 2 else out
