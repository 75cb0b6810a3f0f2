# The back-transition against the disturbance (V.6), with the Beard-Jones filter (IV.7):
# counterpart of S2 (B1 plus S2's filter and disturbance; (V.6) over the path's t_N).
base: B1
description: "Back-transition: state feedback + Beard-Jones filter (IV.7); disturbance (V.6)."
filter:
  enabled: true
  rho_x: 4.25                    # [rad/s] (s + rho_x)^2
  rho_z: 5.51                    # [rad/s] (s + rho_z)^2 (s + r rho_z)^2
  r: 6.0
  gains: derived
  frame_switch: keep
disturbance:
  type: paper                    # (V.6) with t_N = path.t_N = 10 s
  amplitude: [1.5, 0.5]
