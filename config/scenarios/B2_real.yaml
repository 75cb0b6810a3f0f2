# B2 with every plant model at once, as S2_real is S2 with them: stall, light turbulence,
# real actuators and sensors (the values of S2_real; docs/models.md).
base: B2
description: "B2 with stall, light turbulence, real actuators and sensors (seed 0)."
aero:
  model: stall                   # as S2_stall
  alpha0: 12.0                   # [deg] stall angle
  M: 50.0                        # [1/rad] steepness of the blend
  x_cp: 0.25                     # [-] flat plate's centre of pressure behind c/4, of c-bar
wind:
  dryden:                        # as S2_turbulence: light, 10 m, W20 = 15 kt
    enabled: true
    sigma_u: 1.46                # [m/s]
    sigma_w: 0.77                # [m/s]
    L_u: 67.0                    # [m]
    L_w: 10.0                    # [m]
    airspeed: 10.0               # [m/s] V_t
actuators:                       # as S2_actuators
  thrust_min: 0.0                # [N]
  thrust_max: 39.24              # [N] 2.5 m g
  moment_max: 2.0                # [N m]
  thrust_rate_max: 200.0         # [N/s]
  moment_rate_max: 50.0          # [N m/s]
  tau_thrust: 0.05               # [s]
  tau_moment: 0.05               # [s]
sensors:                         # as S2_sensors
  # [X m, Z m, dX/dt m/s, dZ/dt m/s, Theta rad, dTheta/dt rad/s]
  noise: [0.02, 0.02, 0.05, 0.05, 0.005, 0.01]
  bias: [0.0, 0.0, 0.0, 0.0, 0.0035, 0.002]
  delay_ticks: 1                 # [control periods] 5 ms
simulation:
  seed: 0                        # seed of the turbulence and the noise
