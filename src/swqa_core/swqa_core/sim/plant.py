"""The plant of one scenario over one control period: the function the offline simulator,
the plant node and a campaign's closed loop all call, so they fly the same numbers.

A PlantSimulator owns every model of the plant, built from the scenario: the aircraft
and its aerodynamics (``model``), the wind (``wind``), the disturbance
(``disturbance``), the actuators (``actuator_dynamics``) and the sensors (``sensors``),
with the random streams of ``simulation.seed``. Per control tick n at t_n, in this order:

    measured = plant.measure(n)                  # what the controller reads at t_n
    report = plant.advance(t_n, thrust, moment)  # hold the answer over [t_n, t_n+1]

Whoever calls them in that order (the plant node, the offline loop of a baseline law)
flies the same flight, noise and turbulence included. Both run kernels
(swqa_core.jit): the sensors' ``measure`` and ``advance_period`` of the flight's
``PLANT`` record (every model's constants), its body state (8,) and the models' states;
the compiled closed loop (swqa_core.sim.closed_loop) calls the very same two for each
of its flights, with the normals of the whole flight drawn beforehand (``draws``).
"""

import copy
from typing import NamedTuple

import numpy as np

from ..jit import kernel
from ..model.actuators import ACTUATORS, ActuatorDynamics, hold
from ..model.disturbance import DISTURBANCE, NONE, Disturbance, shape_row
from ..model.dynamics import AIRFRAME, FORCING, rk4_period
from ..model.sensors import SENSORS, Sensors
from ..model.wind import TURBULENCE, WIND, Wind, wind_stages

__all__ = ["PlantSimulator", "PeriodReport", "initial_state", "PLANT", "REPORT",
           "advance_period"]

# The constants of one flight's plant: every model's record, the RK4 step [s], the steps
# per control period, and whether the air moves (``windy``: the wind section is active).
PLANT = np.dtype([("airframe", AIRFRAME), ("disturbance", DISTURBANCE), ("wind", WIND),
                  ("actuators", ACTUATORS), ("sensors", SENSORS), ("step", float),
                  ("substeps", np.int64), ("windy", np.bool_)])
# The fields of a PeriodReport, in order: what ``advance_period`` writes (flags as 0 / 1).
REPORT = ("thrust", "moment", "limited", "commanded_thrust", "commanded_moment",
          "actual_thrust", "actual_moment", "thrust_clipped", "moment_clipped",
          "thrust_rate_limited", "moment_rate_limited")
_FLAGS = {REPORT.index(name) for name in REPORT if name.endswith(("limited", "clipped"))}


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

    @classmethod
    def from_values(cls, values):
        """The report of the REPORT values ``values`` (floats, flags 0 or 1)."""
        return cls(*(bool(v) if i in _FLAGS else v for i, v in enumerate(values)))


# -- the kernels of one period ----------------------------------------------------------
@kernel
def advance_period(plant, y, actuators, turbulence, t, thrust, moment, normals, shapes,
                   forcing, report):
    """Hold the command (thrust [N], moment [N m]) asked at ``t`` [s] over one control
    period: the actuators' limits and rates (``hold``), the wind at the RK4 stages
    (``wind_stages``, advancing the turbulence with ``normals``, 3 per step), the
    disturbance at the stages (amplitude times ``shapes``, the period's ``shape_row``),
    then ``rk4_period`` with the lags.

    Parameters
    ----------
    plant : PLANT record.
    y : (8,) float array, updated: the body (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt) and
        room for the lag state (F_a, Tq_a).
    actuators : ACTUATOR_STATE record, updated.
    turbulence : TURBULENCE record, updated when the wind is turbulent.
    normals : (3 substeps,) float array (unused without turbulence).
    shapes : (1 + 2 substeps,) float array: the disturbance's shapes at the stages
        (unused without a disturbance).
    forcing : (substeps, 12) float array, zeros at first: the stages' FORCING, written
        (the columns of a model that is off stay zero: the caller's scratch).
    report : (11,) float array: the REPORT of the period, written.
    """
    act = plant["actuators"]
    f_h, m_h, f_clip, m_clip, f_rate, m_rate = hold(act, actuators, thrust, moment)
    count = plant["substeps"]
    h = plant["step"]
    if plant["windy"]:
        wind_stages(plant["wind"], turbulence, t, h, normals, forcing[:, 6:])
    d = plant["disturbance"]
    if d["type"] != NONE:
        ax, az = d["amplitude"][0], d["amplitude"][1]
        for i in range(count):
            w0, wm, w1 = shapes[2 * i], shapes[2 * i + 1], shapes[2 * i + 2]
            forcing[i, 0], forcing[i, 1] = ax * w0, az * w0
            forcing[i, 2], forcing[i, 3] = ax * wm, az * wm
            forcing[i, 4], forcing[i, 5] = ax * w1, az * w1
    lagged = act["lagged"]
    if lagged:              # an instantaneous channel starts at its held value
        y[6] = actuators["actual"][0] if act["thrust_lag"] else actuators["held"][0]
        y[7] = actuators["actual"][1] if act["moment_lag"] else actuators["held"][1]
    rk4_period(plant["airframe"], y, f_h, m_h, forcing, h, count, act["lag_rates"], lagged)
    if lagged:
        actuators["actual"][0], actuators["actual"][1] = y[6], y[7]
    else:
        actuators["actual"][0], actuators["actual"][1] = f_h, m_h
    report[0], report[1] = f_h, m_h
    report[2] = 1.0 if (f_clip or m_clip or f_rate or m_rate) else 0.0
    report[3], report[4] = thrust, moment
    report[5], report[6] = actuators["actual"][0], actuators["actual"][1]
    report[7] = 1.0 if f_clip else 0.0
    report[8] = 1.0 if m_clip else 0.0
    report[9] = 1.0 if f_rate else 0.0
    report[10] = 1.0 if m_rate else 0.0


@kernel
def _advance_period(plants, y, actuators, turbulence, t, thrust, moment, normals, shapes,
                    forcing, report):
    plant = plants[0]
    if plant["disturbance"]["type"] != NONE:
        shape_row(plant["disturbance"], t, plant["step"], shapes)
    advance_period(plant, y, actuators[0], turbulence[0], t, thrust, moment, normals, shapes,
                   forcing, report)


class PlantSimulator:
    """The plant's state and models; RK4 at the plant rate with the command held over a
    control period.

    ``state`` is the rigid body's (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt); the actuators'
    (F_a, Tq_a) is ``actuator_state``. ``model`` replaces the scenario's plant model
    (``scenario.model()``) when given. ``record`` is the (1,) PLANT array and ``body``
    the (8,) body state the kernels take.
    """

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
        self.body = np.zeros(8)
        self.body[:6] = [float(v) for v in state]
        self.sensors = Sensors(scenario.sensors, self.state, sim.seed)
        wind = self.wind.record[0] if self.wind is not None else _STILL_AIR
        self.turbulence = self.wind.state if self.wind is not None else \
            np.zeros(1, dtype=TURBULENCE)
        self.record = np.array([(
            self.model.record[0], disturbance.record[0], wind,
            self.actuator_dynamics.record[0], self.sensors.record[0], self.step,
            self.substeps, self.wind is not None)], dtype=PLANT)
        self._report = np.zeros(len(REPORT))
        self._shapes = np.zeros(1 + 2 * self.substeps)
        self._forcing = np.zeros((self.substeps, len(FORCING)))
        _load_kernels(self)

    @property
    def state(self):
        """The body (X, Z, dX/dt, dZ/dt, Theta, dTheta/dt), a tuple of floats."""
        return tuple(self.body[:6].tolist())

    @state.setter
    def state(self, value):
        self.body[:6] = [float(v) for v in value]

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
        normals = (self.wind.turbulence.normals.take_array(3 * self.substeps)
                   if self.wind is not None and self.wind.turbulence is not None
                   else _NO_NORMALS)
        _advance_period(self.record, self.body, self.actuator_dynamics.state,
                        self.turbulence, float(t), float(thrust), float(moment), normals,
                        self._shapes, self._forcing, self._report)
        return PeriodReport.from_values(self._report.tolist())

    def draws(self, periods):
        """(turbulence normals (3 substeps periods,), sensor normals (6 (periods + 1),)):
        what the next ``periods`` periods and ``periods + 1`` measurements use, taken from
        the streams (empty arrays for a model that draws none). The compiled closed loop
        flies a whole flight with them."""
        turbulence = (self.wind.turbulence.normals.take_array(3 * self.substeps * periods)
                      if self.wind is not None and self.wind.turbulence is not None
                      else np.zeros(0))
        noise = (self.sensors.normals.take_array(6 * (periods + 1))
                 if self.sensors.normals is not None else np.zeros(0))
        return turbulence, noise


_kernels_loaded = False


def _load_kernels(plant):
    """Once per process: make the plant node's per-period calls on a copy of ``plant``,
    so that their kernels are loaded (or compiled) at its construction, not in the first
    period of a flight (a real-time plant would be late)."""
    global _kernels_loaded
    if _kernels_loaded:
        return
    _kernels_loaded = True
    scratch = copy.deepcopy(plant)
    scratch.measure(0)
    scratch.advance(0.0, 0.0, 0.0)
    scratch.air_data(0.0), scratch.wind_at(0.0), scratch.disturbance_at(0.0)


_STILL_AIR = np.zeros((), dtype=WIND)
_NO_NORMALS = np.zeros(0)
assert len(REPORT) == 11 and len(FORCING) == 12
