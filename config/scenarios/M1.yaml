# A whole flight: hover, the take-off of S1 (5 s), 5 s of cruise at 15 m/s, the
# back-transition of B1 (10 s), hover; reference and design switch at the phase
# boundaries (docs/back-transition.md). Still air, state feedback only, as S1 and B1.
base: S1
description: "Whole flight: hover, take-off, cruise, back-transition, hover; state feedback (IV.5)."
path:
  kind: mission                  # take-off, cruise, back-transition
  t_N: 5.0                       # [s] the take-off (V.1), e = 475/1918 (S1's)
  cruise_time: 5.0               # [s] level flight at VN
  back_time: 10.0                # [s] the back-transition of B1
  back_partition_exponent: 0.207 # B1's e
  V_h: 1.0                       # [m/s]
  gamma_end: 90.0                # [deg]
design:
  j: 10                          # A-bar = A_q10 of the take-off: level flight at VN
simulation:
  duration: 25.0                 # [s] the take-off, cruise, back-transition, 5 s of hover
outcome:
  hover_dwell: 1.0
