# S2 with real actuators: bounded, rate-limited and lagged thrust and pitch moment
# (docs/models.md). Values for this 1.6 kg aircraft (weight m g = 15.7 N).
base: S2
description: "S2 with F in [0, 2.5 m g], |Tq| <= 2 N m, rate limits and 50 ms motor lags."
actuators:
  thrust_min: 0.0                # [N] fixed-pitch propellers on one-way ESCs do not push back
  thrust_max: 39.24              # [N] 2.5 m g: a thrust-to-weight ratio of 2.5, usual for a VTOL
                                 #     tail-sitter (S2 asks at most 1.46 m g)
  moment_max: 2.0                # [N m] differential thrust of the rotor pairs: about 10 N over
                                 #       a 0.2 m arm (S2 asks up to 5.9 N m at the frame switch)
  thrust_rate_max: 200.0         # [N/s] ESC slew: 0 to full thrust in 0.2 s
  moment_rate_max: 50.0          # [N m/s] the same slew on the differential thrust over the
                                 #         0.2 m arm: 200 N/s x 0.2 m = 40 N m/s, rounded up
  tau_thrust: 0.05               # [s] motor and propeller spin-up time constant
  tau_moment: 0.05               # [s] the moment comes from the same motors: the same lag
