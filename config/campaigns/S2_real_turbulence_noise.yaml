# S2_real (stall, Dryden turbulence, real actuators and sensors) over many realisations
# of the turbulence and the sensor noise (each flight its own simulation.seed), with the
# turbulence intensities and the sensor noise levels drawn within +-50 % (Monte Carlo).
description: "S2_real: a new turbulence and noise realisation per flight; sigma_u, sigma_w and the sensor noise within +-50 %."
base: S2_real
# 10 s: the path ends at t_N = 5 s; the next 5 s of level flight let a slower flight
# reach and hold level flight before it is judged (docs/outcomes.md).
overrides: {simulation.duration: 10.0}
flights: 200
seed: 3
chunk: 200
vary:
  wind.dryden.sigma_u: {uniform: [-0.5, 0.5], relative: true}
  wind.dryden.sigma_w: {uniform: [-0.5, 0.5], relative: true}
  sensors.noise: {uniform: [-0.5, 0.5], relative: true}     # scales all six channels
