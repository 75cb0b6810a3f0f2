# B2_real (the back-transition with stall, Dryden turbulence, real actuators and sensors,
# and the disturbance (V.6)) over many realisations of the turbulence and the sensor noise
# (each flight its own simulation.seed), the turbulence intensities and the sensor noise
# levels drawn within +-50 % (Monte Carlo): the counterpart of S2_real_turbulence_noise.
description: "B2_real: a new turbulence and noise realisation per flight; sigma_u, sigma_w and the sensor noise within +-50 %."
base: B2_real
# B2_real flies 15 s already: the path's 10 s and 5 s of hover after it.
flights: 200
seed: 3
chunk: 200
vary:
  wind.dryden.sigma_u: {uniform: [-0.5, 0.5], relative: true}
  wind.dryden.sigma_w: {uniform: [-0.5, 0.5], relative: true}
  sensors.noise: {uniform: [-0.5, 0.5], relative: true}     # scales all six channels
