"""Rates, duration and random seed of a flight: the ``simulation`` section, and the one tick
clock."""

from dataclasses import dataclass

from ..schema import ConstraintError, param

__all__ = ["SimulationConfig"]


@dataclass(frozen=True)
class SimulationConfig:
    """Plant RK4 rate and control rate [Hz], duration [s], random seed; tick n is at
    t_n = n / control_rate."""

    plant_rate: float = param(1000.0, "Hz", "RK4 integration rate of the plant", gt=0.0)
    control_rate: float = param(200.0, "Hz", "control rate; the plant holds each command "
                                "one period", gt=0.0)
    duration: float = param(5.0, "s", "flight time", gt=0.0)
    seed: int = param(0, "", "seed of every random stream of the plant (turbulence, sensor "
                      "noise; swqa_core.model.noise)", ge=0)

    def __post_init__(self):
        ratio = self.plant_rate / self.control_rate
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ConstraintError(
                f"simulation.plant_rate ({self.plant_rate:g}) must be a whole multiple of "
                f"simulation.control_rate ({self.control_rate:g})",
                ("simulation.plant_rate", "simulation.control_rate"))
        steps = self.duration * self.control_rate
        if abs(steps - round(steps)) > 1e-6:
            raise ConstraintError(
                f"simulation.duration ({self.duration:g}) must be a whole number of control "
                f"periods", ("simulation.duration", "simulation.control_rate"))

    @property
    def substeps(self):
        """Plant RK4 steps per control period."""
        return int(round(self.plant_rate / self.control_rate))

    @property
    def control_steps(self):
        return int(round(self.duration * self.control_rate))

    def tick_time(self, n):
        """t_n = n / control_rate [s]: the one formula every process uses for tick n."""
        return n / self.control_rate
