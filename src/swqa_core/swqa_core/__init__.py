"""swqa_core: the SWQA take-off of Aguillon et al. (ECC 2021) as a ROS-free library.

Model (II.1)-(II.2), path and trim (V.1), (II.7)-(II.10), incremental models (III.13),
LQ design (IV.3)-(IV.5) with the stability condition (IV.4), Beard-Jones filter (IV.7),
the control law as a stepper, an offline RK4 simulator and flight metrics. Imports numpy,
scipy and PyYAML only.
"""

from .errors import DesignError, ParameterError, SwqaError
from .params import AircraftParams, load_aircraft
from .dynamics import LongitudinalModel
from .reference import PathConfig, ReferencePath, ReferenceSample
from .controller_design import design_controller
from .control_law import ControlLaw
from .scenario import load_scenario
from .simulate import simulate
from .metrics import flight_metrics

__all__ = ["SwqaError", "ParameterError", "DesignError", "AircraftParams", "load_aircraft",
           "LongitudinalModel", "PathConfig", "ReferencePath", "ReferenceSample",
           "design_controller", "ControlLaw", "load_scenario", "simulate", "flight_metrics"]
