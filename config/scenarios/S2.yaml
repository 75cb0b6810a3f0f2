# Scenario 2 of the paper (section V-B): state feedback + Beard-Jones filter, disturbance (V.6).
name: S2
description: "State feedback + Beard-Jones filter (IV.7); disturbance (V.6) added to (II.1)."
aircraft: aircraft.yaml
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
  check_model: jacobian          # model of the (IV.4) check: paper | jacobian
  j: 10
  Q0: [1, 1, 1, 1, 2, 2]         # diagonal of Q0 (V.3)
  R: [0.05, 1]                   # diagonal of R (V.3)
filter:
  enabled: true
  rho_x: 4.25                    # [rad/s] (s + rho_x)^2
  rho_z: 5.51                    # [rad/s] (s + rho_z)^2 (s + r rho_z)^2
  r: 6.0
  gains: derived                 # derived from the poles | printed (rounded k11..k24)
  frame_switch: keep             # filter state when Theta-bar_k switches: keep | rotate
disturbance:
  type: paper                    # (V.6): [1.5, 0.5] sin(1.1 pi sin(pi t / t_N) + 1) [m/s^2]
  amplitude: [1.5, 0.5]
simulation:
  plant_rate: 1000.0             # [Hz] RK4 step
  control_rate: 200.0            # [Hz] controller period, command held between
  duration: 5.0                  # [s]
