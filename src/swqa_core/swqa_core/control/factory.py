"""The ``controller`` section of a scenario and ``make_controller``: the law it selects.

    controller:
      law: lq | trim | px4 | ardupilot       # lq: the paper's (IV.1), the default
      airspeed_target: path | final          # the baselines' path setpoints: airspeed
      thrust_full: 31.4                      # [N] the baselines' throttle 1
      px4: {preset: stock | path, VT_F_TRANS_DUR: 5, ...}        # control/px4.py
      ardupilot: {preset: stock | path, Q_TAILSIT_ANGLE: 45, ...} # control/ardupilot.py

Every law is a ``control.base.Controller``: ``reset()``, ``step(t, measured_state, ref)
-> Command``. A baseline's ``preset`` gives each key of its section that the scenario
does not set (``stock``: the autopilot's defaults, the default preset; ``path``: the
tuned set of docs/baselines.md); a key the scenario sets wins.
"""

import functools
from dataclasses import dataclass

from ..errors import ParameterError
from ..schema import ConstraintError, param, section
from .ardupilot import ArduPilotConfig, ArduPilotTailsitterTransition
from .fixed_wing import AIRSPEED_TARGETS
from .px4 import Px4Config, Px4FrontTransition
from .lq_bj import control_law
from .trim import TrimLaw

__all__ = ["ControllerConfig", "make_controller", "LAWS", "BASELINES", "VARIANTS",
           "variant_values", "final_altitude"]

LAWS = ("lq", "trim", "px4", "ardupilot")
BASELINES = ("px4", "ardupilot")
# Labels of a baseline flown with a preset other than its default: "<law>:<preset>".
VARIANTS = ("px4:path", "ardupilot:path")


@dataclass(frozen=True)
class ControllerConfig:
    """The control law flown and the baselines' parameters (docs/baselines.md)."""

    law: str = param("lq", "", "control law: lq (the paper's (IV.1)), trim (open-loop trim), "
                     "px4 or ardupilot (autopilot baselines)", choices=LAWS)
    airspeed_target: str = param("path", "", "baselines' airspeed setpoint with path "
                                 "setpoints: path (V-bar(t) and its rate) or final (VN held)",
                                 choices=AIRSPEED_TARGETS)
    thrust_full: float = param(31.4, "N", "the baselines' full thrust, their normalized "
                               "throttle 1 (2 m g of the 1.6 kg SWQA)", gt=0.0)
    px4: Px4Config = section(Px4Config, "PX4 v1.15 front transition (control/px4.py)")
    ardupilot: ArduPilotConfig = section(ArduPilotConfig, "ArduPlane 4.6 forward "
                                         "transition (control/ardupilot.py)")

    def __post_init__(self):
        """The baselines' thrust limits [N] within the full thrust they normalize by."""
        for law, names in (("px4", ("MPC_THR_MAX", "FW_THR_MAX", "FW_THR_TRIM")),
                           ("ardupilot", ("thrust_max", "THR_MAX", "TRIM_THROTTLE"))):
            for name in names:
                value = getattr(getattr(self, law), name)
                if value > self.thrust_full:
                    key = f"controller.{law}.{name}"
                    raise ConstraintError(f"{key} ({value:g} N) must be at most "
                                          f"controller.thrust_full ({self.thrust_full:g} N)",
                                          (key, "controller.thrust_full"))


def variant_values(label):
    """The scenario values that fly ``label``: a law (``px4``) or a baseline with a preset
    (``px4:path``). ParameterError naming the valid labels otherwise."""
    law, _, preset = label.partition(":")
    if law in LAWS and not preset:
        return {"controller.law": law}
    if label in VARIANTS:
        return {"controller.law": law, f"controller.{law}.preset": preset}
    raise ParameterError(f"law {label!r}: unknown; valid: {', '.join(LAWS + VARIANTS)}")


def final_altitude(scenario):
    """[m] The path's altitude -Z-bar(t_N) at its end: the baselines' fixed-wing target."""
    return _path_end_altitude(scenario.path, scenario.design.aircraft)


@functools.lru_cache(maxsize=32)
def _path_end_altitude(path_config, aircraft):
    """-Z-bar(t_N) [m] of the path of ``path_config`` (computed once per path: the
    position quadrature over 1000 cells costs about as much as a flight's start)."""
    from ..design.reference import ReferencePath
    from ..model.dynamics import LongitudinalModel
    return -ReferencePath(LongitudinalModel(aircraft), path_config).position(path_config.t_N)[1]


def make_controller(scenario, control_period=None, design=None):
    """A fresh (reset) controller of the law ``scenario.controller.law``.

    Parameters
    ----------
    scenario : Scenario.
    control_period : float, s; default 1 / simulation.control_rate.
    design : ControllerDesign for ``lq``, designed from the scenario when omitted.

    The baselines are tuned for the aircraft the controller knows (``design.aircraft``:
    its weight is their hover thrust) and fly to the path's final altitude. On a
    ``back_transition`` path they start in fixed-wing flight and fly their back-transition
    from t = 0; on a ``mission`` they take off, cruise, and are commanded to hover at the
    mission's switch t_S = t_N + cruise_time; on a take-off they never come back.
    """
    if control_period is None:
        control_period = 1.0 / scenario.simulation.control_rate
    c = scenario.controller
    if c.law == "lq":
        return control_law(design or scenario.controller_design(), control_period)
    if c.law == "trim":
        return TrimLaw(control_period)
    law = Px4FrontTransition if c.law == "px4" else ArduPilotTailsitterTransition
    config = c.px4 if c.law == "px4" else c.ardupilot
    path = scenario.path
    back = {"back_transition": 0.0, "mission": path.t_N + path.cruise_time}.get(path.kind)
    return law(config, scenario.design.aircraft, control_period, c.thrust_full,
               final_altitude(scenario), c.airspeed_target, path.VN,
               back_transition_start=back, takes_off=path.kind != "back_transition")
