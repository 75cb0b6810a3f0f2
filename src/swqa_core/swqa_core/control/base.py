"""The one controller interface: a stepper with explicit state, flown offline and in the loop.

    law.reset()                                   # back to the state before the first step
    cmd = law.step(t, measured_state, ref)        # one command per control instant t_n

``measured_state`` is the 6-tuple (X [m], Z [m], dX/dt [m/s], dZ/dt [m/s], Theta [rad],
dTheta/dt [rad/s]) the sensors report (earth axes, Z down, Theta from the X axis, nose up
positive); ``ref`` is the ReferenceSample of t. ``cmd`` is a ``Command``: the thrust F [N]
along the body axis and the pitch moment Tq [N m] of (II.1)-(II.2), their named parts,
the law's phase and its diagnostics. Every law is deterministic: two flights after
``reset()`` are identical.
"""

import math
from dataclasses import dataclass

__all__ = ["Command", "Controller", "PhasedLaw", "airspeed", "PHASES", "BASELINE_EDGES"]

# Phases a law reports: ``track`` (the paper's law), ``open_loop`` (trim only); the
# baselines fly ``hover`` -> ``transition`` -> ``fixed_wing``, or ``abort`` (back to hover),
# on a take-off, and ``fixed_wing`` -> ``back_transition`` -> ``hover`` on a back-transition
# path (level flight back to hover).
PHASES = ("track", "open_loop", "hover", "transition", "fixed_wing", "back_transition",
          "abort")

# The baselines' phase machine: {phase: phases it may change to}.
BASELINE_EDGES = {
    "hover": ("transition",),
    "transition": ("fixed_wing", "abort"),
    "fixed_wing": ("back_transition", "abort"),
    "back_transition": ("hover", "fixed_wing"),
    "abort": (),
}


@dataclass(frozen=True)
class Command:
    """One command of a law at one control instant.

    thrust : float, N. Total thrust F along the body axis.
    moment : float, N m. Pitch moment Tq.
    parts : tuple of (name, thrust part [N], moment part [N m]); the parts sum to
        (thrust, moment) to rounding (the contract every law keeps).
    phase : str, one of PHASES.
    details : law-specific diagnostics (a NamedTuple or None), never needed to fly.
    """

    thrust: float
    moment: float
    parts: tuple = ()
    phase: str = ""
    details: object = None

    def part(self, name):
        """(thrust part [N], moment part [N m]) named ``name``; KeyError if absent."""
        for part_name, thrust, moment in self.parts:
            if part_name == name:
                return thrust, moment
        raise KeyError(f"command has no part {name!r}; parts: "
                       f"{', '.join(p[0] for p in self.parts)}")


class Controller:
    """Base of the control laws: explicit state, ``reset()`` and ``step()``.

    A subclass sets ``control_period`` [s] and implements both methods; ``reset()``
    restores the state of a fresh object (a law is built reset).
    """

    control_period = None

    def reset(self):
        raise NotImplementedError

    def step(self, t, measured_state, ref):
        """Command (a ``Command``) for ``measured_state`` at time ``t`` [s] and ``ref``."""
        raise NotImplementedError


class PhasedLaw(Controller):
    """A law flown as a phase machine (the autopilot baselines): the phase, when it began
    and why, one method per phase, and the changes ``BASELINE_EDGES`` allows.

    ``step`` calls ``update_phase(t, measured_state, ref)`` (the subclass's switching
    conditions, which call ``enter``), then the method ``fly_<phase>(t, measured_state,
    ref, elapsed)`` of the phase it is in, with ``elapsed`` [s] since the phase began.
    A subclass implements ``reset_loops`` (its loops and their state), ``update_phase``
    and a ``fly_`` method per phase it reaches. ``transition_commanded(t)`` and
    ``back_transition_commanded(t)`` are the two commands:

    - a take-off (``takes_off``, ``back_transition_start`` None): hover, the transition
      commanded from ``transition_start`` [s] on, never a back-transition;
    - a back-transition path (``takes_off`` False): starts in ``fixed_wing``
      (``initial_phase``), the aircraft trimmed in level flight, the back-transition
      commanded from ``back_transition_start`` on;
    - a whole flight (``takes_off`` and ``back_transition_start`` set): the take-off's
      transition once, then the back-transition from ``back_transition_start`` on, and
      the hover it ends in is held (no second transition).
    """

    edges = BASELINE_EDGES
    initial_phase = "hover"
    back_transition_start = None
    takes_off = True
    transition_start = 0.0

    def set_commands(self, back_transition_start, takes_off):
        """The flight's commands (the class docstring); call before ``reset``."""
        self.back_transition_start = back_transition_start
        self.takes_off = back_transition_start is None if takes_off is None else bool(takes_off)
        self.initial_phase = "hover" if self.takes_off else "fixed_wing"

    def reset(self):
        """The initial phase, no event, every loop reset."""
        self.phase = self.initial_phase
        self.phase_start = 0.0      # [s] time the phase began
        self.event = ""             # why the last phase change happened
        self.transition_flown = False
        self.reset_loops()

    def reset_loops(self):
        raise NotImplementedError

    def enter(self, phase, t, event):
        """Change to ``phase`` at ``t`` [s] because of ``event``; RuntimeError for a change
        the phase machine does not have (a bug of the law)."""
        if phase not in self.edges.get(self.phase, ()):
            raise RuntimeError(f"{type(self).__name__}: no phase change {self.phase} -> "
                               f"{phase}; allowed: {', '.join(self.edges.get(self.phase, ())) or 'none'}")
        self.phase, self.phase_start, self.event = phase, float(t), event
        self.transition_flown = self.transition_flown or phase == "transition"

    def transition_commanded(self, t):
        """True in the hover a take-off starts in, from ``transition_start`` on, until the
        transition begins (the hover after a back-transition is held)."""
        return (self.phase == "hover" and self.takes_off and not self.transition_flown
                and t >= self.transition_start)

    def back_transition_commanded(self, t):
        """True once a back-transition to hover is commanded: from
        ``back_transition_start`` on (never when it is None)."""
        return self.back_transition_start is not None and t >= self.back_transition_start

    def update_phase(self, t, measured_state, ref):
        raise NotImplementedError

    def step(self, t, measured_state, ref):
        self.update_phase(t, measured_state, ref)
        fly = getattr(self, "fly_" + self.phase)
        return fly(t, measured_state, ref, t - self.phase_start)

    def fly_back_transition(self, t, measured_state, ref, elapsed):
        raise NotImplementedError(f"{type(self).__name__}: the back-transition is not "
                                  f"implemented")


def airspeed(state):
    """|(dX/dt, dZ/dt)| [m/s]: the wing's airspeed of a state tuple (no wind)."""
    return math.hypot(state[2], state[3])
