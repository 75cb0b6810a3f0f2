"""The plant of one scenario over one control period: the function the offline simulator
and the plant node both call, so the two fly the same numbers."""

from ..model.disturbance import Disturbance
from ..model.dynamics import rk4_hold

__all__ = ["PlantSimulator", "initial_state"]


def initial_state(ref0):
    """On the reference at t = 0 (reading 12): position, velocity, pitch and pitch rate."""
    return (ref0.X, ref0.Z, ref0.X_dot, ref0.Z_dot, ref0.theta, ref0.theta_rate)


class PlantSimulator:
    """State (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt), the scenario's disturbance and
    actuator limits, RK4 at the plant rate with the command held over a control period."""

    def __init__(self, scenario, state, model=None):
        sim = scenario.simulation
        self.model = model or scenario.model()
        disturbance = Disturbance(scenario.disturbance)
        self.disturbance = disturbance if disturbance.active else None
        self.actuators = scenario.actuators
        self.step = 1.0 / sim.plant_rate
        self.substeps = sim.substeps
        self.state = tuple(float(v) for v in state)

    def disturbance_at(self, t):
        """(dx, dz) [m/s^2] at t."""
        return self.disturbance(t) if self.disturbance is not None else (0.0, 0.0)

    def advance(self, t, thrust, moment):
        """Hold (thrust [N], moment [N m]) from t over one control period; return the applied
        command (after the limits) and whether the limits clipped it."""
        thrust, moment, clipped = self.actuators.apply(thrust, moment)
        self.state = rk4_hold(self.model, self.state, t, thrust, moment, self.disturbance,
                              self.step, self.substeps)
        return thrust, moment, clipped
