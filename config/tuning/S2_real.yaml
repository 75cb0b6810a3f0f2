# The paper's design tuned for P(success) on the real aircraft: S2_real (stall, Dryden
# turbulence, real actuators and sensors) with the plant's mass, I_y and C_L1 within
# +-10 %, the turbulence intensities and the sensor noise within +-50 %, each flight its
# own turbulence and noise realisation; the controller designed on the paper's aircraft.
# docs/tuning.md: the method, the result and how it does on held-out flights.
description: "S2_real under mass, I_y and C_L1 +-10 %, turbulence sigma and sensor noise +-50 %: the design for P(success)."
base: S2_real
# 10 s, as the shipped campaigns fly: the path ends at t_N, the rest is level flight in
# which a slower flight can still reach level flight before it is judged (docs/outcomes.md).
overrides: {simulation.duration: 10.0}
vary:
  aircraft.mass: {uniform: [-0.10, 0.10], relative: true}
  aircraft.inertia_y: {uniform: [-0.10, 0.10], relative: true}
  aircraft.aero.CL1: {uniform: [-0.10, 0.10], relative: true}
  wind.dryden.sigma_u: {uniform: [-0.5, 0.5], relative: true}
  wind.dryden.sigma_w: {uniform: [-0.5, 0.5], relative: true}
  sensors.noise: {uniform: [-0.5, 0.5], relative: true}     # scales all six channels
training: {flights: 1000, seed: 21}      # every candidate flies these 1000 flights
validation: {flights: 1000, seed: 22, chunk: 250}    # held out: never seen by the search
search:
  # (IV.3): Q0 and R scaled together give the same F and the same sign of every
  # lambda_k*, so R[1] stays 1 and the other seven weights are relative to it.
  design.Q0[0]: {bounds: [0.1, 10.0], log: true}
  design.Q0[1]: {bounds: [0.1, 10.0], log: true}
  design.Q0[2]: {bounds: [0.1, 10.0], log: true}
  design.Q0[3]: {bounds: [0.1, 10.0], log: true}
  design.Q0[4]: {bounds: [0.2, 20.0], log: true}
  design.Q0[5]: {bounds: [0.2, 20.0], log: true}
  design.R[0]: {bounds: [0.005, 0.5], log: true}
  filter.rho_x: {bounds: [1.0, 20.0], log: true}        # [rad/s]
  filter.rho_z: {bounds: [1.0, 20.0], log: true}        # [rad/s]
  filter.r: {bounds: [1.5, 20.0], log: true}
  path.t_N: {bounds: [3.0, 8.0]}                         # [s]
  path.partition_exponent: {bounds: [0.1, 1.0], log: true}
objective:
  secondary: {metric: iae_y, goal: min}    # [m] mean IAE of y (V.7) over the flown flights
# sigma0: 0.1 of each range per step (a factor 1.6 on a weight). The paper's design lies
# at the edge of (IV.4) (lambda_1* = 0.006, and lambda_min(Q0) = 1 is shared by four
# weights): most of the first candidates are refused, which costs no flight, and the
# graded score of a refusal leads the search back inside.
optimiser: {method: cma, seed: 1, sigma0: 0.1}           # 11 candidates per generation
budget: {evaluations: 121}                 # 11 generations
sensitivity: {step: 0.2}
