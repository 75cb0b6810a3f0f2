"""Aircraft parameters of the SWQA (paper section II): the ``aircraft`` section of a scenario.

Defaults are the paper's aircraft. Units as printed: the aerodynamic slopes are per
degree, converted to per radian in one place (``AeroCoefficients.per_radian``).
"""

import math
from dataclasses import dataclass

from ..schema import param, section

__all__ = ["AeroCoefficients", "AircraftParams", "DEG"]

DEG = math.pi / 180.0


@dataclass(frozen=True)
class AeroCoefficients:
    """Wing of the S5010 airfoil at the quarter chord, slopes per degree as printed:
    ``C_L = CL0 + CL1 a``, ``C_D = CD0 + CD1 a + CD2 a^2``, ``C_M = CM0 + CM1 a``."""

    CL0: float = param(0.1875, "-", "lift coefficient at alpha = 0")
    CL1: float = param(0.0660, "1/deg", "lift slope")
    CD0: float = param(0.0212, "-", "drag coefficient at alpha = 0")
    CD1: float = param(0.0014, "1/deg", "linear drag term")
    CD2: float = param(0.0004, "1/deg^2", "quadratic drag term")
    CM0: float = param(-0.0134, "-", "pitching-moment coefficient at alpha = 0")
    CM1: float = param(0.0092, "1/deg", "pitching-moment slope")

    def per_radian(self):
        """(CL0, CL1, CD0, CD1, CD2, CM0, CM1) with alpha in radians: the one place
        degrees become radians (reading 1 of docs/reproduction.md)."""
        return (self.CL0, self.CL1 / DEG, self.CD0, self.CD1 / DEG, self.CD2 / DEG ** 2,
                self.CM0, self.CM1 / DEG)


@dataclass(frozen=True)
class AircraftParams:
    """Mass, inertia, environment and wing of the SWQA. SI units."""

    mass: float = param(1.6, "kg", "total mass m", gt=0.0)
    inertia_x: float = param(0.058, "kg m^2", "I_x about O_B X_B (unused: longitudinal)", gt=0.0)
    inertia_y: float = param(0.048, "kg m^2", "I_y about O_B Y_B, the pitch axis", gt=0.0)
    inertia_z: float = param(0.052, "kg m^2", "I_z about O_B Z_B (unused: longitudinal)", gt=0.0)
    gravity: float = param(9.81, "m/s^2", "gravity g", gt=0.0)
    air_density: float = param(1.2, "kg/m^3", "air density rho", gt=0.0)
    span: float = param(1.35, "m", "wing span b", gt=0.0)
    aspect_ratio: float = param(6.0, "-", "aspect ratio AR; reference area S = b^2 / AR", gt=0.0)
    mean_chord: float = param(0.165, "m", "mean aerodynamic chord c-bar", gt=0.0)
    cg_location: float = param(0.1, "-", "h: c.g. along c-bar, fraction of c-bar")
    aero_center: float = param(0.25, "-", "h0: aerodynamic center, fraction of c-bar")
    aero: AeroCoefficients = section(AeroCoefficients, "wing coefficients (paper units)")

    @property
    def wing_area(self):
        """Reference area S = b^2 / AR [m^2]."""
        return self.span ** 2 / self.aspect_ratio

    @property
    def weight(self):
        """m g [N]."""
        return self.mass * self.gravity

    @property
    def static_margin_arm(self):
        """c-bar (h - h0) [m]: lever arm of the lift about the c.g. in (II.2)."""
        return self.mean_chord * (self.cg_location - self.aero_center)
