"""The plant node's own parameters (not a scenario's): how it runs, not what it flies.

Declared once here, as a schema section (swqa_core.schema.param): the node declares them
as ROS parameters by the same loop as the scenario keys (swqa_graph.parameters), and a
bad value stops it with the key, its value and where it came from.
"""

from dataclasses import dataclass

from swqa_core.schema import param

from .arbiter import FAILSAFES, MODES

__all__ = ["PlantSettings"]


@dataclass(frozen=True)
class PlantSettings:
    """``plant_node``'s parameters."""

    mode: str = param("lock_step", "", "lock_step: advance when the answer to the current "
                      "state is in; realtime: on the wall clock", choices=MODES)
    command_timeout: float = param(1.0, "s", "wall time without a valid command before "
                                   "the failsafe applies", gt=0.0)
    failsafe: str = param("hover", "", "after command_timeout: hover (F = m g, Tq = 0) or "
                          "hold (the last valid command)", choices=FAILSAFES)
    realtime_factor: float = param(1.0, "-", "sim seconds per wall second in realtime mode",
                                   gt=0.0)
    expected_state_subscribers: int = param(0, "-", "subscribers of the true plant state to "
                                            "wait for before the first step", ge=0)
    expected_measured_subscribers: int = param(1, "-", "subscribers of the measured state "
                                               "(the controller) to wait for", ge=0)
    expected_clock_subscribers: int = param(0, "-", "subscribers of /clock to wait for "
                                            "before the first step", ge=0)
    wait_for_recorder: bool = param(False, "", "wait for the recorder's ready signal before "
                                    "starting")
    start_timeout: float = param(30.0, "s", "how long to wait for the graph before giving "
                                 "up", gt=0.0)
    start_settle: float = param(0.05, "s", "wait after the graph is complete, so readers "
                                "finish matching too", ge=0.0, lt=60.0)
    report: str = param("", "", "file the node writes its summary to (JSON) when it ends; "
                        "'' for none")
