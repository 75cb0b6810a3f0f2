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

__all__ = ["Command", "Controller", "airspeed", "PHASES"]

# Phases a law reports: ``track`` (the paper's law), ``open_loop`` (trim only); the
# baselines fly ``hover`` -> ``transition`` -> ``fixed_wing``, or ``abort`` (back to hover).
PHASES = ("track", "open_loop", "hover", "transition", "fixed_wing", "abort")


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


def airspeed(state):
    """|(dX/dt, dZ/dt)| [m/s]: the wing's airspeed of a state tuple (no wind)."""
    return math.hypot(state[2], state[3])
