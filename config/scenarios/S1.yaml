# Scenario 1 of the paper (section V-A): state feedback only, no disturbance.
# Every key not written here takes its schema default, which is the paper's value:
# `swqa-scenario keys` lists them all (docs/scenarios.md), `swqa-scenario show S1` prints
# this scenario resolved, with where each value comes from.
description: "State feedback (IV.5) designed on the printed (V.2); no disturbance."
aircraft:                        # the real aircraft (paper section II); the design model
  mass: 1.6                      # [kg]        follows it unless design.aircraft says otherwise
  inertia_y: 0.048               # [kg m^2]
  air_density: 1.2               # [kg/m^3]
  aero: {CL0: 0.1875, CL1: 0.0660, CD0: 0.0212, CD1: 0.0014, CD2: 0.0004,
         CM0: -0.0134, CM1: 0.0092}  # per degree, as printed
path:
  t_N: 5.0                       # [s] transition time
  V0: 1.0                        # [m/s]
  VN: 15.0                       # [m/s]
  N: 10                          # sub-intervals of the partition
  partition_exponent: "475/1918" # t_k = t_N (k/N)^e
  trim: small_angle              # small_angle (II.8) | exact (II.6)
  pitch_rate: paper              # paper (dTheta/dt := dGamma/dt) | exact
design:
  abar: printed                  # printed (V.2) | paper | jacobian
  check_model: auto              # (IV.4) check: auto (jacobian for printed, else abar) | paper | jacobian
  j: 10
  Q0: [1, 1, 1, 1, 2, 2]         # diagonal of Q0 (V.3)
  R: [0.05, 1]                   # diagonal of R (V.3)
filter:
  enabled: false
disturbance:
  type: none
simulation:
  plant_rate: 1000.0             # [Hz] RK4 step
  control_rate: 200.0            # [Hz] controller period, command held between
  duration: 5.0                  # [s]
