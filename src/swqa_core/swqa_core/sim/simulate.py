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

__all__ = ["simulate", "SimulationResult"]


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
    n = sim.control_steps
    refs = [path.sample(sim.tick_time(i)) for i in range(n + 1)]
    plant = PlantSimulator(scenario, initial_state(refs[0]), model)
    states, measured, outputs, thrusts, moments, periods = [], [], [], [], [], []
    winds, alphas = [], []
    for i in range(n + 1):
        t = sim.tick_time(i)
        states.append(plant.state)
        winds.append(plant.wind_at(t))
        alphas.append(plant.air_data(t).alpha)
        seen = plant.measure(i)
        measured.append(seen)
        out = law.step(t, seen, refs[i])
        outputs.append(out)
        if i == n:
            thrust, moment = plant.actuators.apply(out.thrust, out.moment)[:2]
        else:
            report = plant.advance(t, out.thrust, out.moment)
            periods.append(report)
            thrust, moment = report.thrust, report.moment
        thrusts.append(thrust)
        moments.append(moment)
    modelled = not scenario.actuators.ideal        # limits, rates or lags: record F too
    record = FlightRecord(
        t=np.array([sim.tick_time(i) for i in range(n + 1)]),
        state=np.array(states),
        ref={f: np.array([getattr(r, f) for r in refs]) for f in REF_FIELDS},
        thrust=np.array(thrusts), moment=np.array(moments),
        wind=np.array(winds) if plant.wind is not None else None,
        commanded_thrust=np.array([o.thrust for o in outputs]) if modelled else None,
        actual_thrust=(np.array([periods[0].thrust] + [p.actual_thrust for p in periods])
                       if modelled else None),
        alpha=np.array(alphas))
    return SimulationResult(record, outputs, np.array([p.limited for p in periods]),
                            np.array(measured), periods)
