# S2 through one 1 - cosine discrete gust in the middle of the transition (docs/models.md).
base: S2
description: "S2 through a 1 - cosine gust: 3 m/s head wind and 1.5 m/s downdraft at t = 2-3 s."
wind:
  gust:
    amplitude: [-3.0, 1.5]       # [m/s] peak air velocity [A_x, A_z], earth axes, Z down: air
                                 #       moving back (a head gust) and down (a downdraft); about
                                 #       a 10 kt gust, "moderate" for a small UAV near the ground
    start: 2.0                   # [s] mid-transition, V about 5 m/s: the gust is a large share
                                 #     of the airspeed there
    length: 1.0                  # [s] T: at V ~ 5 m/s a gust some 5 m long, a few wing spans
