# The back-transition, counterpart of S1: from level flight at V_N = 15 m/s (trimmed) back
# to hover (V_h = 1 m/s, Theta = 90 deg), on the take-off's path flown backwards: V-bar
# and Gamma-bar on (V.1)'s cosine, Gamma-bar from 0 up to 90 deg (a climbing
# deceleration). State feedback only, no disturbance (docs/back-transition.md).
base: S1
description: "Back-transition, level flight to hover: state feedback (IV.5); no disturbance."
path:
  kind: back_transition          # takeoff (V.1) | back_transition
  t_N: 10.0                      # [s] t_B: at 5 s the trim thrust falls below 0 (refused)
  VN: 15.0                       # [m/s] level-flight speed at t = 0
  V_h: 1.0                       # [m/s] hover speed at t_N
  gamma_end: 90.0                # [deg] path angle at t_N: 90 climbing, 0 level
  N: 10
  partition_exponent: 0.207      # t_k = t_N (1 - (1 - k/N)^e): the largest e (to 1e-3)
                                 # with lambda_k* > 0 for k = 0..N-1, as 475/1918 for S1
design:
  j: 0                           # A-bar = A_q0: level flight, where the path starts
simulation:
  duration: 15.0                 # [s] the path's 10 s and 5 s of hover after it
outcome:
  hover_dwell: 1.0               # [s] hover held this long (docs/outcomes.md)
