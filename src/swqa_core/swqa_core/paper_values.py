"""Numbers printed in the paper, for comparison only: nothing computes from them except
the ``printed`` gain source, which designs on the printed (V.2) as the paper did."""

import numpy as np

__all__ = ["ABAR_V2", "F_V4", "EIG_V5", "TABLE_I", "TABLE_II", "BJ_GAINS", "BJ_POLES",
           "PAPER_SCENARIOS"]

# (V.2): A-bar = A_q10 of the paper's model.
ABAR_V2 = np.array([
    [0, 1, 0, 0, 0, 0],
    [0, -0.062, 0, 0.619, -0.4863, 0],
    [0, 0, 0, 1, 0, 0],
    [0, -0.9689, 0, -6.4664, -96.614, 0],
    [0, 0, 0, 0, 0, 1],
    [0, -0.5151, 0, -5.621, -5.5862, 0],
], dtype=float)

# (V.4): the state feedback gain F.
F_V4 = np.array([
    [4.4318, 5.6952, -0.5995, 0.1878, -1.5491, -0.0438],
    [-0.134, -0.073, -0.991, -0.6647, 12.748, 1.7955],
])

# (V.5), read as sigma(A-bar - B F) (reading 8).
EIG_V5 = np.array([-29.214, -2.6677, -0.9599, -1.0586, -6.7967 + 4.9845j, -6.7967 - 4.9845j])

# Table I: lambda_k* for k = 1..10.
TABLE_I = np.array([0.01, 0.34, 0.55, 0.68, 0.76, 0.82, 0.86, 0.87, 0.78, 1.0])

# Table II: IAE of y and of dy/dt.
TABLE_II = {"S1": {"iae_y": 0.03144, "iae_dy": 0.0432},
            "S2": {"iae_y": 0.2762, "iae_dy": 0.5699}}

# Beard-Jones coefficients as printed (rounded) and the poles they are meant to place.
BJ_GAINS = {"k11": 8.5, "k12": 18.06, "k21": 77.14, "k22": 1852.0, "k23": 14052.0,
            "k24": 33182.0}
BJ_POLES = {"rho_x": 4.25, "rho_z": 5.51, "r": 6.0}

# The paper's two flights, as the keys they change from the schema defaults (the
# defaults are the paper's aircraft, path, design and rates). Table II applies to a flight
# only when its resolved scenario is one of these (analysis.summary.paper_scenario).
PAPER_SCENARIOS = {
    "S1": {},
    "S2": {"filter.enabled": True, "disturbance.type": "paper",
           "disturbance.amplitude": (1.5, 0.5)},
}
