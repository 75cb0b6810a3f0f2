"""The open-loop trim baseline: the reference trim and no feedback (u = 0 in (IV.1)).

    F = F-bar(t),  Tq = Tq-bar(t)      of (II.7)-(II.10), read from the ReferenceSample

Without feedback the SWQA does not follow the path (in S1 it pitches over and falls);
that is the point of the baseline. The command has one part, ``trim``; its phase is
``open_loop``. It is the compiled step of control.lq_bj (``control_step``) of a law of
kind OPEN_LOOP, so the compiled closed loop flies it too. swqa_controller's
trim_controller node answers the same numbers.
"""

import numpy as np

from .base import Controller
from .lq_bj import (COMMAND_SIZE, LAW, LAW_STATE, OPEN_LOOP, _control_step, command_of,
                    load_kernel, reference_row)

__all__ = ["TrimLaw"]


class TrimLaw(Controller):
    """Answers every state with the reference trim (F-bar [N], Tq-bar [N m]); no state.
    ``record`` (1,) LAW of kind OPEN_LOOP and ``state`` (1,) LAW_STATE are what the
    kernel takes."""

    def __init__(self, control_period):
        self.control_period = float(control_period)
        self.record = np.zeros(1, dtype=LAW)
        self.record[0]["kind"] = OPEN_LOOP
        self.state = np.zeros(1, dtype=LAW_STATE)
        self._out = np.empty(COMMAND_SIZE)
        load_kernel(self.record)

    def reset(self):
        """Nothing to reset: the law has no state."""

    def step(self, t, measured_state, ref):
        _control_step(self.record, self.state, np.asarray(measured_state, dtype=float),
                      reference_row(ref), self._out)
        return command_of(self._out, ref, OPEN_LOOP)
