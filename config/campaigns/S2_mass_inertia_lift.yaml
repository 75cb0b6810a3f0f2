# S2 under +-10 % uncertainty of the mass, the pitch inertia and the lift slope of the
# real aircraft (Monte Carlo). The controller keeps its design on the paper's aircraft:
# a resolved scenario's design.aircraft.* stay the base's, so only the plant changes
# (docs/campaigns.md).
description: "S2 with the plant's mass, I_y and C_L1 drawn uniformly within +-10 % (design unchanged)."
base: S2
# 10 s: the path ends at t_N = 5 s; the next 5 s of level flight let a slower flight
# reach and hold level flight before it is judged (docs/outcomes.md).
overrides: {simulation.duration: 10.0}
flights: 200
seed: 1
chunk: 200
vary:
  aircraft.mass: {uniform: [-0.10, 0.10], relative: true}
  aircraft.inertia_y: {uniform: [-0.10, 0.10], relative: true}
  aircraft.aero.CL1: {uniform: [-0.10, 0.10], relative: true}
