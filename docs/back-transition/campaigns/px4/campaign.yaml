format: 2
campaign:
  name: B2_real_turbulence_noise_px4
  description: 'B2_real: a new turbulence and noise realisation per flight; sigma_u, sigma_w and the sensor
    noise within +-50 %.'
  base: B2_real
  overrides:
    controller.law: px4
  flights: 200
  seed: 3
  chunk: 200
  vary:
    wind.dryden.sigma_u:
      uniform:
      - -0.5
      - 0.5
      relative: true
    wind.dryden.sigma_w:
      uniform:
      - -0.5
      - 0.5
      relative: true
    sensors.noise:
      uniform:
      - -0.5
      - 0.5
      relative: true
version: 0.1.0+git.482cc07-dirty
flights: 200
series:
  step: 0.02
  names:
  - altitude_change
  - altitude_error
  - alpha_deg
base:
  name: B2_real
  description: B2 with stall, light turbulence, real actuators and sensors (seed 0).
  aircraft:
    mass: 1.6
    inertia_x: 0.058
    inertia_y: 0.048
    inertia_z: 0.052
    gravity: 9.81
    air_density: 1.2
    span: 1.35
    aspect_ratio: 6.0
    mean_chord: 0.165
    cg_location: 0.1
    aero_center: 0.25
    aero:
      CL0: 0.1875
      CL1: 0.066
      CD0: 0.0212
      CD1: 0.0014
      CD2: 0.0004
      CM0: -0.0134
      CM1: 0.0092
  aero:
    model: stall
    alpha0: 12.0
    M: 50.0
    x_cp: 0.25
  path:
    t_N: 10.0
    V0: 1.0
    VN: 15.0
    N: 10
    partition_exponent: 0.207
    trim: small_angle
    pitch_rate: paper
    kind: back_transition
    V_h: 1.0
    gamma_end: 90.0
    cruise_time: 5.0
    back_time: 10.0
    back_partition_exponent: 0.207
  design:
    abar: printed
    check_model: jacobian
    j: 0
    Q0:
    - 1.0
    - 1.0
    - 1.0
    - 1.0
    - 2.0
    - 2.0
    R:
    - 0.05
    - 1.0
    aircraft:
      mass: 1.6
      inertia_x: 0.058
      inertia_y: 0.048
      inertia_z: 0.052
      gravity: 9.81
      air_density: 1.2
      span: 1.35
      aspect_ratio: 6.0
      mean_chord: 0.165
      cg_location: 0.1
      aero_center: 0.25
      aero:
        CL0: 0.1875
        CL1: 0.066
        CD0: 0.0212
        CD1: 0.0014
        CD2: 0.0004
        CM0: -0.0134
        CM1: 0.0092
  filter:
    enabled: true
    rho_x: 4.25
    rho_z: 5.51
    r: 6.0
    gains: derived
    frame_switch: keep
  controller:
    law: px4
    airspeed_target: path
    thrust_full: 31.4
    px4:
      preset: stock
      setpoints: autopilot
      transition_start: 0.0
      VT_F_TRANS_DUR: 5.0
      VT_ARSP_TRANS: 10.0
      VT_TRANS_TIMEOUT: 15.0
      VT_QC_T_ALT_LOSS: 20.0
      FW_PSP_OFF: 0.0
      MPC_Z_P: 1.0
      MPC_Z_VEL_P_ACC: 4.0
      MPC_Z_VEL_I_ACC: 2.0
      MPC_Z_VEL_D_ACC: 0.0
      MPC_Z_VEL_MAX_UP: 3.0
      MPC_Z_VEL_MAX_DN: 1.5
      MPC_THR_MIN: 3.77
      MPC_THR_MAX: 31.4
      MC_PITCH_P: 6.5
      MC_PITCHRATE_MAX: 220.0
      MC_PITCHRATE_P: 1.2
      MC_PITCHRATE_I: 1.2
      MC_PITCHRATE_D: 0.002
      MC_PR_INT_LIM: 0.5
      FW_P_TC: 0.4
      FW_P_RMAX_POS: 60.0
      FW_P_RMAX_NEG: 60.0
      FW_PR_P: 0.72
      FW_PR_I: 2.0
      FW_PR_FF: 0.0
      FW_PR_IMAX: 0.5
      FW_P_LIM_MAX: 30.0
      FW_P_LIM_MIN: -30.0
      FW_AIRSPD_TRIM: 15.0
      FW_AIRSPD_MIN: 10.0
      FW_AIRSPD_MAX: 20.0
      FW_T_ALT_TC: 5.0
      FW_T_HRATE_FF: 0.3
      FW_T_TAS_TC: 5.0
      FW_T_CLMB_MAX: 5.0
      FW_T_SINK_MAX: 5.0
      FW_T_SINK_MIN: 2.0
      FW_T_CLMB_R_SP: 3.0
      FW_T_SINK_R_SP: 2.0
      FW_T_VERT_ACC: 7.0
      FW_T_SPDWEIGHT: 1.0
      FW_T_THR_DAMPING: 0.05
      FW_T_THR_INTEG: 0.02
      FW_T_PTCH_DAMP: 0.1
      FW_T_I_GAIN_PIT: 0.1
      FW_T_STE_R_TC: 0.4
      FW_T_SEB_R_FF: 1.0
      FW_T_SPD_STD: 0.2
      FW_T_SPD_DEV_STD: 0.2
      FW_T_SPD_PRC_STD: 0.2
      FW_THR_TRIM: 1.18
      FW_THR_MIN: 0.0
      FW_THR_MAX: 31.4
      FW_THR_SLEW_MAX: 0.0
    ardupilot:
      preset: stock
      setpoints: autopilot
      transition_start: 0.0
      Q_TAILSIT_RAT_FW: 0.0
      Q_TAILSIT_ANGLE: 45.0
      Q_TRANSITION_MS: 5000.0
      Q_A_ANGLE_BOOST: true
      Q_A_INPUT_TC: 0.2
      Q_A_ACCEL_P_MAX: 1100.0
      Q_P_POSZ_P: 1.0
      Q_P_VELZ_P: 5.0
      Q_WP_SPEED_UP: 2.5
      Q_WP_SPEED_DN: 1.5
      thrust_min: 0.0
      thrust_max: 31.4
      Q_A_ANG_PIT_P: 4.5
      Q_A_RATE_P_MAX: 0.0
      Q_A_RATE_FF_ENAB: true
      Q_A_RAT_PIT_P: 1.2
      Q_A_RAT_PIT_I: 1.2
      Q_A_RAT_PIT_D: 0.002
      Q_A_RAT_PIT_IMAX: 0.5
      PTCH2SRV_TCONST: 0.5
      PTCH2SRV_RMAX_UP: 0.0
      PTCH2SRV_RMAX_DN: 0.0
      PTCH_RATE_P: 0.72
      PTCH_RATE_I: 2.0
      PTCH_RATE_D: 0.0
      PTCH_RATE_FF: 0.0
      PTCH_RATE_IMAX: 0.5
      AIRSPEED_CRUISE: 15.0
      AIRSPEED_MIN: 9.0
      AIRSPEED_MAX: 22.0
      TECS_TIME_CONST: 5.0
      TECS_THR_DAMP: 0.5
      TECS_INTEG_GAIN: 0.3
      TECS_PTCH_DAMP: 0.3
      TECS_SPDWEIGHT: 1.0
      TECS_CLMB_MAX: 5.0
      TECS_SINK_MIN: 2.0
      TECS_SINK_MAX: 5.0
      TECS_VERT_ACC: 7.0
      TECS_SPD_OMEGA: 2.0
      TECS_HDEM_TCONST: 3.0
      TECS_PITCH_MAX: 15.0
      TECS_PITCH_MIN: 0.0
      PTCH_LIM_MAX_DEG: 20.0
      PTCH_LIM_MIN_DEG: -25.0
      PTCH_TRIM_DEG: 0.0
      TRIM_THROTTLE: 1.18
      THR_MIN: 0.0
      THR_MAX: 31.4
      THR_SLEWRATE: 100.0
  disturbance:
    type: paper
    amplitude:
    - 1.5
    - 0.5
    t_N: 10.0
    start: 0.0
    frequency: 1.0
    phase: 0.0
  wind:
    constant:
    - 0.0
    - 0.0
    gust:
      amplitude:
      - 0.0
      - 0.0
      start: 2.0
      length: 1.0
    dryden:
      enabled: true
      sigma_u: 1.46
      sigma_w: 0.77
      L_u: 67.0
      L_w: 10.0
      airspeed: 10.0
  actuators:
    thrust_min: 0.0
    thrust_max: 39.24
    moment_max: 2.0
    thrust_rate_max: 200.0
    moment_rate_max: 50.0
    tau_thrust: 0.05
    tau_moment: 0.05
  sensors:
    noise:
    - 0.02
    - 0.02
    - 0.05
    - 0.05
    - 0.005
    - 0.01
    bias:
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0035
    - 0.002
    delay_ticks: 1
  simulation:
    plant_rate: 1000.0
    control_rate: 200.0
    duration: 15.0
    seed: 0
  outcome:
    altitude_loss_max: 1.0
    start_height: .inf
    pitch_rate_max: 360.0
    pitch_min: -45.0
    pitch_max: 135.0
    stall_time_max: 0.5
    stall_speed_min: 10.0
    level_speed_band: 3.0
    level_gamma_band: 5.0
    level_alpha_min: 0.0
    level_alpha_max: 10.0
    level_window: 0.5
    level_dwell: 0.25
    hover_speed_band: 1.0
    hover_pitch_band: 15.0
    hover_altitude_band: 1.0
    hover_window: 0.5
    hover_dwell: 1.0
  tracking:
    altitude_tolerance: 0.5
    sink_rate_tolerance: 0.5
