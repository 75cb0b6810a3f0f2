name: S2_real
best:
  candidate: '00101'
  generation: 9
  member: 2
  x:
  - 0.5158383055828496
  - 0.5490215419074846
  - 0.35254489350189094
  - 0.3442601903451391
  - 0.526288561679746
  - 0.4449247665142046
  - 0.5413239185776946
  - 0.5950529913620025
  - 0.39363983949652853
  - 0.760073715388097
  - 0.4906583107249255
  - 0.2969977372806361
  values:
    design.Q0:
    - 1.07566
    - 1.25327
    - 0.507096
    - 0.488113
    - 2.25739
    - 1.55196
    design.R:
    - 0.0604808
    - 1.0
    filter.rho_x: 5.94541
    filter.rho_z: 3.2519
    filter.r: 10.7431
    path.t_N: 5.45329
    path.partition_exponent: 0.198152
search:
  evaluations: 121
  generations: 11
  popsize: 11
  stopped: 'budget: 121 evaluations'
  budget:
    evaluations: 121
    wall_time: null
  sigma: 0.06410738404778887
  spread:
  - 0.06391356883323011
  - 0.06134574819455703
  - 0.0553413422444321
  - 0.05596847934749795
  - 0.06770438121289848
  - 0.06451930608274917
  - 0.06193505576951507
  - 0.06107040274688671
  - 0.05756251615655257
  - 0.06830198888550638
  - 0.06204396933059132
  - 0.05925472497093494
  mean:
  - 0.49574517403448504
  - 0.49774299258649946
  - 0.3775345507484978
  - 0.42330042322843825
  - 0.5912143706953474
  - 0.4701136124091135
  - 0.5199885161738902
  - 0.5950845440430272
  - 0.42323182100143886
  - 0.7734167253273951
  - 0.4478520934132766
  - 0.2632032272715505
  where: LocalCluster of 2 workers
wall_time:
  search: 1462.5142195669996
  sensitivity: 128.02331370200045
  validation: 14.747972738001408
designs:
  paper:
    margins:
    - -0.9962948977941755
    - 0.005735616933784771
    - 0.34936259572868034
    - 0.5563793233968726
    - 0.6885367568075994
    - 0.7749802606617451
    - 0.833538593981215
    - 0.8740960511344382
    - 0.8922179118283811
    - 0.8067291324761976
    - 1.0
    closed_loop:
    - - -29.21394956721844
      - 0.0
    - - -6.796733261830989
      - -4.984504544653073
    - - -6.796733261830989
      - 4.984504544653073
    - - -2.667744941199264
      - 0.0
    - - -1.058627120883766
      - 0.0
    - - -0.9598601948161456
      - 0.0
    filter:
    - - -33.06000051403341
      - 0.0
    - - -33.05999948596656
      - 0.0
    - - -5.510000597692145
      - 0.0
    - - -5.509999402307866
      - 0.0
    - - -4.250000064259004
      - 0.0
    - - -4.249999935740996
      - 0.0
    refused: ''
  tuned:
    margins:
    - -0.5397923400690428
    - 0.09271393175664577
    - 0.2162986685471805
    - 0.26796860206765516
    - 0.30078911568058486
    - 0.32639110673744404
    - 0.34591514553874686
    - 0.3538084147520509
    - 0.32772136505765537
    - 0.3086796057418618
    - 0.488113
    closed_loop:
    - - -25.594361722725072
      - 0.0
    - - -6.374478337362188
      - -4.19927589899311
    - - -6.374478337362188
      - 4.19927589899311
    - - -2.883033361028092
      - 0.0
    - - -0.9365469009649245
      - -0.03946128791463525
    - - -0.9365469009649245
      - 0.03946128791463525
    filter:
    - - -34.935486890000035
      - -6.106493784022013e-07
    - - -34.935486890000035
      - 6.106493784022013e-07
    - - -5.945410209067863
      - 0.0
    - - -5.945409790932135
      - 0.0
    - - -3.2519000000000013
      - -4.7604284154763597e-07
    - - -3.2519000000000013
      - 4.7604284154763597e-07
    refused: ''
scenario_file: S2_real_tuned.yaml
tuned_scenario:
  name: S2_real
  description: S2 with stall, light turbulence, real actuators and sensors (seed 0).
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
    t_N: 5.45329
    V0: 1.0
    VN: 15.0
    N: 10
    partition_exponent: 0.198152
    trim: small_angle
    pitch_rate: paper
  design:
    abar: printed
    check_model: jacobian
    j: 10
    Q0:
    - 1.07566
    - 1.25327
    - 0.507096
    - 0.488113
    - 2.25739
    - 1.55196
    R:
    - 0.0604808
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
    rho_x: 5.94541
    rho_z: 3.2519
    r: 10.7431
    gains: derived
    frame_switch: keep
  controller:
    law: lq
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
    t_N: 5.45329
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
    duration: 10.0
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
  tracking:
    altitude_tolerance: 0.5
    sink_rate_tolerance: 0.5
