# S2 flown on measured states: an IMU/GNSS-like navigation solution with noise, bias and
# one control period of delay (docs/models.md).
base: S2
description: "S2 on noisy, biased measurements, one tick (5 ms) late."
sensors:
  # [X m, Z m, dX/dt m/s, dZ/dt m/s, Theta rad, dTheta/dt rad/s]
  noise: [0.02, 0.02, 0.05, 0.05, 0.005, 0.01]    # rms: RTK-GNSS/EKF position 2 cm, velocity
                                                  # 5 cm/s, attitude 0.3 deg, MEMS gyro with
                                                  # vibration 0.6 deg/s
  bias: [0.0, 0.0, 0.0, 0.0, 0.0035, 0.002]       # attitude 0.2 deg (mounting), gyro 0.1 deg/s
  delay_ticks: 1                 # [control periods] 5 ms: the estimator's latency
simulation:
  seed: 0                        # seed of the noise (and of every random stream)
