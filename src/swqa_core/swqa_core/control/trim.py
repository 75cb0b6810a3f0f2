"""The open-loop trim baseline: the reference trim and no feedback (u = 0 in (IV.1)).

    F = F-bar(t),  Tq = Tq-bar(t)      of (II.7)-(II.10), read from the ReferenceSample

Without feedback the SWQA does not follow the path (in S1 it pitches over and falls);
that is the point of the baseline. The command has one part, ``trim``; its phase is
``open_loop``. swqa_controller's trim_controller node answers the same numbers.
"""

from ..batch import SCALAR
from .base import Command, Controller

__all__ = ["TrimLaw"]


class TrimLaw(Controller):
    """Answers every state with the reference trim (F-bar [N], Tq-bar [N m]); no state."""

    xp = SCALAR

    def __init__(self, control_period):
        self.control_period = float(control_period)

    def reset(self):
        """Nothing to reset: the law has no state."""

    def step(self, t, measured_state, ref):
        return Command(ref.thrust, ref.moment, (("trim", ref.thrust, ref.moment),),
                       "open_loop")
