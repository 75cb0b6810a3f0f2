# Scenario 2 of the paper (section V-B): scenario 1 plus the Beard-Jones filter (IV.7),
# against the disturbance (V.6) added to (II.1).
base: S1
description: "State feedback + Beard-Jones filter (IV.7); disturbance (V.6) added to (II.1)."
filter:
  enabled: true
  rho_x: 4.25                    # [rad/s] (s + rho_x)^2
  rho_z: 5.51                    # [rad/s] (s + rho_z)^2 (s + r rho_z)^2
  r: 6.0
  gains: derived                 # derived from the poles | printed (rounded k11..k24)
  frame_switch: keep             # filter state when Theta-bar_k switches: keep | rotate
disturbance:
  type: paper                    # (V.6): amplitude sin(1.1 pi sin(pi t / t_N) + 1) [m/s^2]
  amplitude: [1.5, 0.5]
