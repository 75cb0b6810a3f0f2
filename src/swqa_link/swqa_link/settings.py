"""The link relay's parameters, as a schema section: declared once here, declared as ROS
parameters by the loop of swqa_graph.parameters, checked by the schema. ROS-free."""

from dataclasses import dataclass

from swqa_core.schema import ConstraintError, param

__all__ = ["RelaySettings", "MODES"]

MODES = ("lock_step", "realtime")


@dataclass(frozen=True)
class RelaySettings:
    """``link_relay``'s parameters."""

    input: str = param("", "", "topic to read (absolute or relative name); required")
    output: str = param("", "", "topic to publish the link's deliveries on; required")
    type: str = param("", "", "message type, package/msg/Name; '' for the type of the "
                      "input's publishers")
    mode: str = param("lock_step", "", "lock_step: delay in ticks, no clock; realtime: delay "
                      "in wall seconds", choices=MODES)
    delay_ticks: int = param(0, "ticks", "lock_step: the payload of tick n - k goes out "
                             "under tick n (types without ticks: k messages)", ge=0,
                             le=2 ** 31 - 1)
    delay: float = param(0.0, "s", "realtime: mean one-way delay", ge=0.0)
    jitter: float = param(0.0, "s", "realtime: the delay is uniform in delay +- jitter "
                          "(jitter <= delay)", ge=0.0)
    loss: float = param(0.0, "-", "probability that a message is lost", ge=0.0, le=1.0)
    reorder: bool = param(False, "", "realtime: a message may overtake the ones received "
                          "before it (else the link is FIFO)")
    seed: int = param(0, "", "seed of the loss and jitter draws", ge=0)
    start_timeout: float = param(30.0, "s", "longest wait for a publisher of input and a "
                                 "subscriber of output", gt=0.0)
    report: str = param("", "", "file the node writes its report to (JSON) when it ends; "
                        "'' for none")

    def __post_init__(self):
        for name in ("input", "output"):
            if not getattr(self, name):
                raise ConstraintError(f"{name} is required (a topic name)", (name,))
        if self.mode == "lock_step":
            for name in ("delay", "jitter"):
                if getattr(self, name):
                    raise ConstraintError(f"{name} is a realtime parameter [s]; in lock_step "
                                          f"the delay is delay_ticks", (name, "mode"))
            if self.reorder:
                raise ConstraintError("reorder needs mode realtime (lock-step delivers each "
                                      "message at once: nothing can overtake)",
                                      ("reorder", "mode"))
        else:
            if self.delay_ticks:
                raise ConstraintError("delay_ticks is a lock_step parameter; in realtime the "
                                      "delay is delay [s]", ("delay_ticks", "mode"))
            if self.jitter > self.delay:
                raise ConstraintError(f"jitter ({self.jitter:g} s) must not exceed delay "
                                      f"({self.delay:g} s): a delay is never negative",
                                      ("jitter", "delay"))
