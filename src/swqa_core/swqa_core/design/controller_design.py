"""Design of the whole controller from a scenario's ``design:`` and ``filter:`` sections.

Gain source ``abar``: ``printed`` designs F on the paper's printed (V.2), which gives the
paper's own F (V.4); ``paper`` or ``jacobian`` design on A-bar = A_qj of that model. The
stability condition (IV.4) is checked on one consistent model (``check_model``): its own
A-bar = A_qj, its P0, and its A_qk, for k = 1..N as in the paper; lambda_0 (hover, t_0)
is reported too but, as in the paper, not required. On a back-transition (path.kind) the
path runs the other way, from level flight at t_0 to hover at t_N, and the check is its
mirror: k = 0..N-1, the models of the intervals' frames Theta-bar(t_k) the law flies in;
lambda_N (hover, t_N) is reported, not required (``checked_intervals``).
"""

from dataclasses import dataclass, field

import numpy as np

from .beard_jones import (FRAME_SWITCH_POLICIES, GAIN_SOURCES, BeardJonesGains,
                          coefficients_from_poles, design_beard_jones, designed_poles)
from ..errors import DesignError, ParameterError
from .linear_model import DESIGN_MODELS, input_matrix, model_matrices
from .lq_design import check_stability, lq_design, stability_margins
from ..paper_values import ABAR_V2, BJ_GAINS
from ..model.params import AircraftParams
from ..schema import ConstraintError, param, section

__all__ = ["DesignConfig", "FilterConfig", "ControllerDesign", "design_controller",
           "ABAR_SOURCES", "checked_intervals"]

ABAR_SOURCES = ("printed",) + DESIGN_MODELS


@dataclass(frozen=True)
class DesignConfig:
    """LQ design (IV.2)-(IV.5): A-bar source, check model, j, diagonal Q0 and R, and the
    aircraft model the controller is designed and checked on."""

    abar: str = param("printed", "", "A-bar of the LQ design: printed (V.2), paper or jacobian",
                      choices=ABAR_SOURCES)
    check_model: str = param("auto", "", "model of the stability check (IV.4); auto: "
                             "jacobian for abar printed, else the abar model",
                             choices=("auto",) + DESIGN_MODELS)
    j: int = param(10, "-", "index j of A-bar = A_qj", ge=0)
    Q0: tuple = param((1.0, 1.0, 1.0, 1.0, 2.0, 2.0), "-", "diagonal of Q0 of (IV.3)",
                      length=6, gt=0.0)
    R: tuple = param((0.05, 1.0), "-", "diagonal of R of (IV.3)", length=2, gt=0.0)
    aircraft: AircraftParams = section(
        AircraftParams, "the aircraft as the controller's design model knows it (trim, "
        "gains, the (IV.4) check); each key defaults to the real aircraft's", follows="aircraft")

    def __post_init__(self):
        if self.check_model == "auto":      # resolved here, so a resolved scenario is explicit
            object.__setattr__(self, "check_model",
                               "jacobian" if self.abar == "printed" else self.abar)
        if self.abar != "printed" and self.check_model != self.abar:
            raise ConstraintError(
                f"design.check_model {self.check_model!r} must equal design.abar "
                f"{self.abar!r}: A-bar and A_qk come from one model",
                ("design.check_model", "design.abar"))


@dataclass(frozen=True)
class FilterConfig:
    """Beard-Jones filter (IV.7)-(IV.9): on/off, poles (rho_x, rho_z, r), gains, frame switch."""

    enabled: bool = param(False, "", "Beard-Jones disturbance rejection (IV.7) on or off")
    rho_x: float = param(4.25, "rad/s", "double pole of the x^ subsystem", gt=0.0)
    rho_z: float = param(5.51, "rad/s", "double pole of the z^-theta subsystem", gt=0.0)
    r: float = param(6.0, "-", "ratio of the second double pole, r rho_z", gt=0.0)
    gains: str = param("derived", "", "Beard-Jones coefficients: derived (from the poles) or "
                       "printed (rounded k11..k24)", choices=GAIN_SOURCES)
    frame_switch: str = param("keep", "", "filter state when Theta-bar_k switches: keep or "
                              "rotate", choices=FRAME_SWITCH_POLICIES)

    def coefficients(self):
        if self.gains == "printed":
            return BeardJonesGains(**BJ_GAINS)
        return coefficients_from_poles(self.rho_x, self.rho_z, self.r)


@dataclass(frozen=True)
class ControllerDesign:
    """Everything the control law needs, and the evidence of its checks."""

    design: object           # LQDesign that F comes from
    check: object            # LQDesign on the check model (A-bar = A_qj of that model)
    check_model: str
    margins: np.ndarray      # (N+1,) lambda_k* for k = 0..N on the check model
    bj_filter: object = None
    config: DesignConfig = field(default_factory=DesignConfig)
    filter_config: FilterConfig = field(default_factory=FilterConfig)
    # The law of each control period (its filter discretized once), built by
    # control.lq_bj.control_law, which hands out copies of it.
    laws: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def gain(self):
        return self.design.gain


def checked_intervals(path_config):
    """The k of (IV.4)'s check: 1..N on a take-off (t_0 is hover), 0..N-1 on a
    back-transition (t_N is hover)."""
    n = path_config.N
    return range(0, n) if path_config.kind == "back_transition" else range(1, n + 1)


def design_controller(path, config=DesignConfig(), filter_config=FilterConfig(), enforce=True):
    """Design F, check (IV.4) for k = 1..N, and design the Beard-Jones filter.

    A mission (design.mission.MissionPath) is designed on its first phase, the take-off
    (``margins`` are its), and its back-transition checked with the same design.

    Raises DesignError naming the k that violates (IV.4) when ``enforce`` is true.
    """
    phases = getattr(path, "phases", (path,))
    path = phases[0]                                # a mission: its take-off
    b = input_matrix(path.model.params)
    n = len(path.partition) - 1
    if config.j > n:
        raise ParameterError(f"design.j = {config.j} is beyond the partition (N = {n})")
    q0, r = np.diag(config.Q0), np.diag(config.R)
    models = model_matrices(path, config.check_model)
    check = lq_design(models[config.j], b, q0, r)
    design = lq_design(ABAR_V2, b, q0, r) if config.abar == "printed" else check
    margins = stability_margins(check, models)
    if enforce:
        ks = checked_intervals(path.config)
        check_stability(margins[ks.start:ks.stop], first_k=ks.start)
        for phase in phases[1:]:                        # a mission's back-transition
            ks = checked_intervals(phase.config)
            phase_margins = stability_margins(check, model_matrices(phase, config.check_model))
            try:
                check_stability(phase_margins[ks.start:ks.stop], first_k=ks.start)
            except DesignError as exc:
                raise DesignError(f"{phase.config.kind} phase: {exc}") from None
    fc = filter_config
    bj = design_beard_jones(design.abar, b, design.gain, fc.coefficients(),
                            poles=designed_poles(fc.rho_x, fc.rho_z, fc.r),
                            tolerance=1e-6 if fc.gains == "derived" else 1e-2)
    return ControllerDesign(design, check, config.check_model, margins, bj,
                            config, filter_config)
