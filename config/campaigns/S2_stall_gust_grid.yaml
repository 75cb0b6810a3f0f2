# S2 with the stall model through a 1 - cosine gust (head wind and downdraft in the ratio
# of S2_gust), on a grid of gust amplitudes x start times: where in the transition a gust
# of which strength makes the SWQA fall (docs/campaigns.md).
description: "S2_stall through a 1 - cosine gust: amplitude (A_x, A_z) = k (-1, 0.5) m/s, k = 1..6, x start time 0.5..3.5 s."
base: S2_stall
# 10 s: the path ends at t_N = 5 s; the next 5 s of level flight let a slower flight
# reach and hold level flight before it is judged (docs/outcomes.md).
overrides: {simulation.duration: 10.0}
flights: 1                       # per grid cell: the grid is the whole campaign
seed: 2
vary:
  wind.gust.amplitude:           # [A_x, A_z] m/s, earth axes (Z down)
    grid: [[-1.0, 0.5], [-2.0, 1.0], [-3.0, 1.5], [-4.0, 2.0], [-5.0, 2.5], [-6.0, 3.0]]
  wind.gust.start:               # [s] t_s
    grid: [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5]
