"""The controller node's own parameters (not a scenario's), as a schema section."""

from dataclasses import dataclass

from swqa_core.schema import param

__all__ = ["ControllerSettings"]


@dataclass(frozen=True)
class ControllerSettings:
    """``controller_node``'s parameters."""

    enforce_stability: bool = param(True, "", "lq: refuse to start when the stability "
                                    "condition (IV.4) fails")
