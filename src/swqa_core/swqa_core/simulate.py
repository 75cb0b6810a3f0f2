"""Offline closed-loop simulation: RK4 at the plant rate, the command held over each
control period (zero-order hold), the controller stepped at the control rate.

Plant and controller share one clock: tick n is at t_n = n / control_rate. The plant
advance over one period, ``PlantSimulator.advance``, is the very function the plant node
calls, and the controller is the very ControlLaw object the controller node steps.
"""

from dataclasses import dataclass

import numpy as np

from .dynamics import rk4_hold
from .metrics import REF_FIELDS, FlightRecord

__all__ = ["PlantSimulator", "initial_state", "simulate", "SimulationResult"]


def initial_state(ref0):
    """On the reference at t = 0 (reading 12): position, velocity, pitch and pitch rate."""
    return (ref0.X, ref0.Z, ref0.X_dot, ref0.Z_dot, ref0.theta, ref0.theta_rate)


class PlantSimulator:
    """The plant of one scenario: state, held command, disturbance, actuator limits."""

    def __init__(self, model, disturbance, limits, plant_rate, control_rate, state):
        self.model = model
        self.disturbance = disturbance if disturbance.active else None
        self.limits = limits
        self.step = 1.0 / plant_rate
        self.substeps = int(round(plant_rate / control_rate))
        self.state = tuple(float(v) for v in state)

    def advance(self, t, thrust, moment):
        """Hold (thrust [N], moment [N m]) from t over one control period; return the applied
        command (after limits) and whether the limits clipped it."""
        thrust, moment, clipped = self.limits.apply(thrust, moment)
        self.state = rk4_hold(self.model, self.state, t, thrust, moment, self.disturbance,
                              self.step, self.substeps)
        return thrust, moment, clipped


@dataclass
class SimulationResult:
    record: FlightRecord
    outputs: list          # ControlOutput per tick
    clipped: np.ndarray    # (n,) bool: actuator limits active over period n


def simulate(scenario, design=None, path=None, model=None):
    """Fly ``scenario`` offline; returns a SimulationResult with the FlightRecord."""
    model = model or scenario.model()
    path = path or scenario.reference_path(model)
    design = design or scenario.controller_design(path)
    sim = scenario.simulation
    law = design.control_law(1.0 / sim.control_rate)
    n = sim.control_steps
    refs = [path.sample(sim.tick_time(i)) for i in range(n + 1)]
    plant = PlantSimulator(model, scenario.disturbance(), scenario.limits, sim.plant_rate,
                           sim.control_rate, initial_state(refs[0]))
    states, outputs, thrusts, moments, clipped = [], [], [], [], []
    for i in range(n + 1):
        t = sim.tick_time(i)
        states.append(plant.state)
        out = law.step(t, plant.state, refs[i])
        outputs.append(out)
        if i == n:
            thrust, moment = plant.limits.apply(out.thrust, out.moment)[:2]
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
