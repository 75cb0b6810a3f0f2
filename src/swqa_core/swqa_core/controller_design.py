"""Design of the whole controller from a scenario's ``design:`` and ``filter:`` sections.

Gain source ``abar``: ``printed`` designs F on the paper's printed (V.2), which gives the
paper's own F (V.4); ``paper`` or ``jacobian`` design on A-bar = A_qj of that model. The
stability condition (IV.4) is checked on one consistent model (``check_model``): its own
A-bar = A_qj, its P0, and its A_qk, for k = 1..N as in the paper; lambda_0 (hover, t_0)
is reported too but, as in the paper, not required.
"""

from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from .beard_jones import (GAIN_SOURCES, BeardJonesGains, coefficients_from_poles,
                          design_beard_jones, designed_poles)
from .control_law import FRAME_SWITCH_POLICIES, ControlLaw
from .errors import ParameterError
from .linear_model import DESIGN_MODELS, input_matrix, model_matrices
from .lq_design import check_stability, lq_design, stability_margins
from .paper_values import ABAR_V2, BJ_GAINS
from .validation import reject_unknown, require_positive

__all__ = ["DesignConfig", "FilterConfig", "ControllerDesign", "design_controller",
           "ABAR_SOURCES"]

ABAR_SOURCES = ("printed",) + DESIGN_MODELS


@dataclass(frozen=True)
class DesignConfig:
    """LQ design: A-bar source, check model, j, diagonal Q0 (6,) and R (2,)."""

    abar: str = "printed"
    check_model: Optional[str] = None
    j: int = 10
    Q0: tuple = (1.0, 1.0, 1.0, 1.0, 2.0, 2.0)
    R: tuple = (0.05, 1.0)

    def __post_init__(self):
        if self.abar not in ABAR_SOURCES:
            raise ParameterError(f"design.abar {self.abar!r} unknown; valid: {', '.join(ABAR_SOURCES)}")
        model = self.resolved_check_model
        if model not in DESIGN_MODELS:
            raise ParameterError(f"design.check_model {model!r} unknown; "
                                 f"valid: {', '.join(DESIGN_MODELS)}")
        if self.abar != "printed" and model != self.abar:
            raise ParameterError(f"design.check_model {model!r} must equal design.abar "
                                 f"{self.abar!r}: A-bar and A_qk come from one model")
        if len(self.Q0) != 6 or len(self.R) != 2:
            raise ParameterError("design.Q0 needs 6 diagonal entries and design.R needs 2")
        for i, v in enumerate(self.Q0):
            require_positive(f"design.Q0[{i}]", v)
        for i, v in enumerate(self.R):
            require_positive(f"design.R[{i}]", v)
        if isinstance(self.j, bool) or not isinstance(self.j, int) or self.j < 0:
            raise ParameterError(f"design.j must be an interval index >= 0, got {self.j!r}")

    @property
    def resolved_check_model(self):
        if self.check_model is not None:
            return self.check_model
        return "jacobian" if self.abar == "printed" else self.abar

    @classmethod
    def from_mapping(cls, data, source=None):
        data = dict(data or {})
        reject_unknown(data, ("abar", "check_model", "j", "Q0", "R"), source, section="design")
        for key in ("Q0", "R"):
            if key in data:
                data[key] = tuple(data[key])
        return cls(**data)


@dataclass(frozen=True)
class FilterConfig:
    """Beard-Jones filter: on/off, poles (rho_x, rho_z, r), gain source, frame switch policy."""

    enabled: bool = False
    rho_x: float = 4.25
    rho_z: float = 5.51
    r: float = 6.0
    gains: str = "derived"
    frame_switch: str = "keep"

    def __post_init__(self):
        if not isinstance(self.enabled, bool):
            raise ParameterError(f"filter.enabled must be true or false, got {self.enabled!r}")
        for name in ("rho_x", "rho_z", "r"):
            require_positive(f"filter.{name}", getattr(self, name))
        if self.gains not in GAIN_SOURCES:
            raise ParameterError(f"filter.gains {self.gains!r} unknown; valid: {', '.join(GAIN_SOURCES)}")
        if self.frame_switch not in FRAME_SWITCH_POLICIES:
            raise ParameterError(f"filter.frame_switch {self.frame_switch!r} unknown; "
                                 f"valid: {', '.join(FRAME_SWITCH_POLICIES)}")

    @classmethod
    def from_mapping(cls, data, source=None):
        data = dict(data or {})
        reject_unknown(data, ("enabled", "rho_x", "rho_z", "r", "gains", "frame_switch"),
                       source, section="filter")
        return cls(**data)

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

    @property
    def gain(self):
        return self.design.gain

    def control_law(self, control_period):
        """A fresh ControlLaw stepper (filter state zero) with this design."""
        return ControlLaw(self.gain, control_period,
                          self.bj_filter if self.filter_config.enabled else None,
                          self.filter_config.frame_switch)


def design_controller(path, config=DesignConfig(), filter_config=FilterConfig(), enforce=True):
    """Design F, check (IV.4) for k = 1..N, and design the Beard-Jones filter.

    Raises DesignError naming the k that violates (IV.4) when ``enforce`` is true.
    """
    b = input_matrix(path.model.params)
    n = len(path.partition) - 1
    if config.j > n:
        raise ParameterError(f"design.j = {config.j} is beyond the partition (N = {n})")
    q0, r = np.diag(config.Q0), np.diag(config.R)
    models = model_matrices(path, config.resolved_check_model)
    check = lq_design(models[config.j], b, q0, r)
    design = lq_design(ABAR_V2, b, q0, r) if config.abar == "printed" else check
    margins = stability_margins(check, models)
    if enforce:
        check_stability(margins[1:], first_k=1)
    fc = filter_config
    bj = design_beard_jones(design.abar, b, design.gain, fc.coefficients(),
                            poles=designed_poles(fc.rho_x, fc.rho_z, fc.r),
                            tolerance=1e-6 if fc.gains == "derived" else 1e-2)
    return ControllerDesign(design, check, config.resolved_check_model, margins, bj,
                            config, filter_config)
