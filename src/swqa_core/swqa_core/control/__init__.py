"""Control laws as steppers with explicit state, flown offline and in the loop alike.

control.base (the interface: Command, Controller), lq_bj (the paper's law), trim (the
open-loop trim), px4 and ardupilot (autopilot-style baselines, sharing loops and
fixed_wing), factory (the ``controller`` section and ``make_controller``).
"""
