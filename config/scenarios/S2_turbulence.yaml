# S2 in light Dryden turbulence (MIL-HDBK-1797, low altitude; docs/models.md).
base: S2
description: "S2 in light Dryden turbulence at 10 m (W20 = 15 kt), seed 0."
wind:
  dryden:
    enabled: true
    sigma_u: 1.46                # [m/s] rms along X: sigma_w / (0.177 + 0.000823 h)^0.4, h = 32.8 ft
    sigma_w: 0.77                # [m/s] rms along Z: 0.1 W20, W20 = 15 kt (light turbulence)
    L_u: 67.0                    # [m] h / (0.177 + 0.000823 h)^1.2 (h in ft), in m
    L_w: 10.0                    # [m] h: the altitude, 10 m, about where the take-off ends
    airspeed: 10.0               # [m/s] V_t of the forms: between the path's 1 and 15 m/s
simulation:
  seed: 0                        # seed of the turbulence (and of every random stream)
