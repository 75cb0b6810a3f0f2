"""The ``controller`` section of a scenario and ``make_controller``: the law it selects.

    controller:
      law: lq | trim | px4 | ardupilot       # lq: the paper's (IV.1), the default
      airspeed_target: path | final          # baselines' fixed-wing airspeed setpoint
      px4: {VT_F_TRANS_DUR: 3.5, ...}        # control/px4.py
      ardupilot: {Q_TAILSIT_RAT_FW: 50, ...} # control/ardupilot.py

Every law is a ``control.base.Controller``: ``reset()``, ``step(t, measured_state, ref)
-> Command``.
"""

from dataclasses import dataclass

from ..schema import param, section
from .ardupilot import ArduPilotConfig, ArduPilotTailsitterTransition
from .fixed_wing import AIRSPEED_TARGETS
from .px4 import Px4Config, Px4FrontTransition
from .trim import TrimLaw

__all__ = ["ControllerConfig", "make_controller", "LAWS"]

LAWS = ("lq", "trim", "px4", "ardupilot")


@dataclass(frozen=True)
class ControllerConfig:
    """The control law flown and the baselines' parameters (docs/baselines.md)."""

    law: str = param("lq", "", "control law: lq (the paper's (IV.1)), trim (open-loop trim), "
                     "px4 or ardupilot (autopilot-style baselines)", choices=LAWS)
    airspeed_target: str = param("path", "", "baselines' fixed-wing airspeed setpoint: path "
                                 "(V-bar(t) and its rate) or final (VN held)",
                                 choices=AIRSPEED_TARGETS)
    px4: Px4Config = section(Px4Config, "PX4-style front transition (control/px4.py)")
    ardupilot: ArduPilotConfig = section(ArduPilotConfig, "ArduPilot-style forward "
                                         "transition (control/ardupilot.py)")


def make_controller(scenario, control_period=None, design=None):
    """A fresh (reset) controller of the law ``scenario.controller.law``.

    Parameters
    ----------
    scenario : Scenario.
    control_period : float, s; default 1 / simulation.control_rate.
    design : ControllerDesign for ``lq``, designed from the scenario when omitted.

    The baselines are tuned for the aircraft the controller knows (``design.aircraft``:
    mass and gravity for the hover thrust and the energy law).
    """
    if control_period is None:
        control_period = 1.0 / scenario.simulation.control_rate
    c = scenario.controller
    if c.law == "lq":
        return (design or scenario.controller_design()).control_law(control_period)
    if c.law == "trim":
        return TrimLaw(control_period)
    if c.law == "px4":
        return Px4FrontTransition(c.px4, scenario.design.aircraft, control_period,
                                  c.airspeed_target, scenario.path.VN)
    return ArduPilotTailsitterTransition(c.ardupilot, scenario.design.aircraft, control_period,
                                         c.airspeed_target, scenario.path.VN)
