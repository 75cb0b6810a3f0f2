"""Offline closed-loop simulation: RK4 at the plant rate, the command held over each
control period (zero-order hold), the controller stepped at the control rate.

Plant and controller share one clock: tick n is at t_n = n / control_rate. The plant
advance over one period, ``PlantSimulator.advance``, is the very function the plant node
calls, and the controller is the very stepper object the controller node steps.
"""

from dataclasses import dataclass

import numpy as np

from ..analysis.metrics import REF_FIELDS, FlightRecord
from .plant import PlantSimulator, initial_state

__all__ = ["simulate", "SimulationResult"]


@dataclass
class SimulationResult:
    record: FlightRecord
    outputs: list          # ControlOutput per tick
    clipped: np.ndarray    # (n,) bool: actuator limits active over period n


def simulate(scenario, design=None, path=None, law=None):
    """Fly ``scenario`` offline; returns a SimulationResult with the FlightRecord.

    ``path`` (the reference) and ``design`` are computed from the scenario unless given;
    ``law`` (a stepper with ``step(t, state, ref)``) defaults to the design's control law.
    """
    path = path or scenario.reference_path()
    sim = scenario.simulation
    if law is None:
        design = design or scenario.controller_design(path)
        law = design.control_law(1.0 / sim.control_rate)
    n = sim.control_steps
    refs = [path.sample(sim.tick_time(i)) for i in range(n + 1)]
    plant = PlantSimulator(scenario, initial_state(refs[0]))
    states, outputs, thrusts, moments, clipped = [], [], [], [], []
    for i in range(n + 1):
        t = sim.tick_time(i)
        states.append(plant.state)
        out = law.step(t, plant.state, refs[i])
        outputs.append(out)
        if i == n:
            thrust, moment = plant.actuators.apply(out.thrust, out.moment)[:2]
        else:
            thrust, moment, clip = plant.advance(t, out.thrust, out.moment)
            clipped.append(clip)
        thrusts.append(thrust)
        moments.append(moment)
    record = FlightRecord(
        t=np.array([sim.tick_time(i) for i in range(n + 1)]),
        state=np.array(states),
        ref={f: np.array([getattr(r, f) for r in refs]) for f in REF_FIELDS},
        thrust=np.array(thrusts), moment=np.array(moments))
    return SimulationResult(record, outputs, np.array(clipped))
