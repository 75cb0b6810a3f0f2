"""The plant of one scenario over one control period: the function the offline simulator
and the plant node both call, so the two fly the same numbers.

A PlantSimulator owns every model of the plant, built from the scenario: the aircraft
and its aerodynamics (``aircraft``, ``aero``), the wind (``wind``), the disturbance
(``disturbance``), the actuators (``actuators``) and the sensors (``sensors``), with the
random streams of ``simulation.seed``. Per control tick n at t_n, in this order:

    measured = plant.measure(n)                  # what the controller reads at t_n
    report = plant.advance(t_n, thrust, moment)  # hold the answer over [t_n, t_n+1]

Whoever calls them in that order (the offline simulator, the plant node) flies the same
flight, noise and turbulence included. ``swqa_core.batch.stack`` of the PlantSimulators
of F flights (of one structure: the same models on) flies them at once, each number an
(F,) array where the flights differ.
"""

from typing import NamedTuple

from ..batch import SCALAR
from ..model.actuators import ActuatorDynamics
from ..model.disturbance import Disturbance
from ..model.dynamics import rk4_hold
from ..model.sensors import Sensors
from ..model.wind import Wind

__all__ = ["PlantSimulator", "PeriodReport", "initial_state"]


def initial_state(ref0):
    """On the reference at t = 0 (reading 12): position, velocity, pitch and pitch rate."""
    return (ref0.X, ref0.Z, ref0.X_dot, ref0.Z_dot, ref0.theta, ref0.theta_rate)


class PeriodReport(NamedTuple):
    """What one ``advance`` did. Thrust [N], moment [N m].

    The first three are what ``advance`` returned before the actuator models: the held
    command and whether any limit acted (clip or rate).
    """

    thrust: float                  # held over the period (after limits and rate)
    moment: float
    limited: bool                  # any of the four flags below
    commanded_thrust: float        # as asked
    commanded_moment: float
    actual_thrust: float           # what the body feels at the end of the period
    actual_moment: float
    thrust_clipped: bool           # [thrust_min, thrust_max] acted
    moment_clipped: bool           # moment_max acted
    thrust_rate_limited: bool      # thrust_rate_max acted
    moment_rate_limited: bool      # moment_rate_max acted


class PlantSimulator:
    """The plant's state and models; RK4 at the plant rate with the command held over a
    control period.

    ``state`` is the rigid body's (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt); the actuators'
    (F_a, Tq_a) is ``actuator_state``. ``model`` replaces the scenario's plant model
    (``scenario.model()``) when given.
    """

    xp = SCALAR

    def __init__(self, scenario, state, model=None):
        sim = scenario.simulation
        self.model = model or scenario.model()
        disturbance = Disturbance(scenario.disturbance)
        self.disturbance = disturbance if disturbance.active else None
        self.step = 1.0 / sim.plant_rate
        self.substeps = sim.substeps
        self.wind = Wind(scenario.wind, self.step, sim.seed) if scenario.wind.active else None
        self.actuators = scenario.actuators
        self.actuator_dynamics = ActuatorDynamics(scenario.actuators, 1.0 / sim.control_rate)
        self.state = tuple(float(v) for v in state)
        self.sensors = Sensors(scenario.sensors, self.state, sim.seed)

    @property
    def actuator_state(self):
        """(F_a [N], Tq_a [N m]) at the end of the last period; None before the first."""
        return self.actuator_dynamics.actual

    def disturbance_at(self, t):
        """(dx, dz) [m/s^2] at t."""
        return self.disturbance(t) if self.disturbance is not None else (0.0, 0.0)

    def wind_at(self, t):
        """(wx, wz) [m/s] at t, the plant's current time (Wind.at)."""
        return self.wind.at(t) if self.wind is not None else (0.0, 0.0)

    def air_data(self, t):
        """AeroSample of the current state in the wind at t, the plant's current time."""
        return self.model.air_data(self.state, self.wind_at(t))

    def measure(self, n):
        """The measured state of tick n (Sensors.measure of the current state)."""
        return self.sensors.measure(n, self.state)

    def advance(self, t, thrust, moment):
        """Hold the command (thrust [N], moment [N m]) asked at t over one control period,
        through the actuator models; returns a PeriodReport."""
        actuators = self.actuator_dynamics
        f_h, m_h, f_clip, m_clip, f_rate, m_rate = actuators.hold(thrust, moment)
        winds = self.wind.stages(t, self.substeps) if self.wind is not None else None
        lag = actuators.lag_start()
        if lag is None:
            self.state = rk4_hold(self.model, self.state, t, f_h, m_h, self.disturbance,
                                  self.step, self.substeps, winds)
            actuators.settle(None)
        else:
            out = rk4_hold(self.model, self.state + lag, t, f_h, m_h, self.disturbance,
                           self.step, self.substeps, winds, actuators.lag_rates)
            self.state = out[:6]
            actuators.settle(out[6:])
        f_a, m_a = actuators.actual
        return PeriodReport(f_h, m_h, f_clip | m_clip | f_rate | m_rate, thrust, moment,
                            f_a, m_a, f_clip, m_clip, f_rate, m_rate)
