"""The record of a flight: the samples at the control instants that every metric, report
and replay check reads (swqa_core.analysis.metrics), whether the flight was flown offline,
in a campaign or read back from a bag."""

import typing
from dataclasses import dataclass

import numpy as np

__all__ = ["FlightRecord", "REF_FIELDS"]

# Reference fields a FlightRecord carries (names of ReferenceSample attributes).
REF_FIELDS = ("X", "Z", "X_dot", "Z_dot", "Z_ddot", "theta", "theta_rate", "frame_angle",
              "alpha", "thrust", "moment", "lift", "drag")


@dataclass
class FlightRecord:
    """Samples at the control instants t_0..t_n.

    t (n+1,) [s]; state (n+1, 6) true plant states; ref {field: (n+1,)} for REF_FIELDS;
    thrust, moment (n+1,) [N], [N m]: the command answering each state, as held by the
    actuators (the last one is never applied). Optional series (None: not recorded):
    wind (n+1, 2) [m/s] the wind (w_x, w_z) at each sample (None: still air);
    commanded_thrust (n+1,) [N] as the controller asked; actual_thrust (n+1,) [N] what the
    body felt at each sample (the actuator model's output); alpha (n+1,) [rad] the plant's
    own angle of attack. A record of F flights has the flight first: state (F, n+1, 6),
    thrust (F, n+1), ...; t and ref are the flights' common clock and reference.
    """

    t: np.ndarray
    state: np.ndarray
    ref: dict
    thrust: np.ndarray
    moment: np.ndarray
    wind: typing.Optional[np.ndarray] = None
    commanded_thrust: typing.Optional[np.ndarray] = None
    actual_thrust: typing.Optional[np.ndarray] = None
    alpha: typing.Optional[np.ndarray] = None

    def output(self):
        """y = [x^, z^] (n+1, 2) and dy/dt (n+1, 2) in each sample's frame (III.10)
        ((F, n+1, 2) for F flights)."""
        r = self.ref
        c, s = np.cos(r["frame_angle"]), np.sin(r["frame_angle"])
        st = self.state
        ex, ez = st[..., 0] - r["X"], st[..., 1] - r["Z"]
        evx, evz = st[..., 2] - r["X_dot"], st[..., 3] - r["Z_dot"]
        y = np.stack([c * ex - s * ez, s * ex + c * ez], axis=-1)
        dy = np.stack([c * evx - s * evz, s * evx + c * evz], axis=-1)
        return y, dy
