name: S2_real
best:
  candidate: '00106'
  generation: 9
  member: 7
  x:
  - 0.6042434540066209
  - 0.6875665092129023
  - 0.43665805565104343
  - 0.3578868852179852
  - 0.35931902510118774
  - 0.26774412846460144
  - 0.5087060312881507
  - 0.6660007205314162
  - 0.37043176138795036
  - 0.6655520669062752
  - 0.321123911714775
  - 0.2924546013971145
  values:
    design.Q0:
    - 1.61617
    - 2.3721
    - 0.746992
    - 0.519725
    - 1.04633
    - 0.686307
    design.R:
    - 0.0520454
    - 1.0
    filter.rho_x: 7.35338
    filter.rho_z: 3.03349
    filter.r: 8.41001
    path.t_N: 4.60562
    path.partition_exponent: 0.19609
search:
  evaluations: 121
  generations: 11
  popsize: 11
  stopped: 'budget: 121 evaluations'
  budget:
    evaluations: 121
    wall_time: null
  sigma: 0.09987126312368833
  spread:
  - 0.09454581081408933
  - 0.10665390121556546
  - 0.08558514350627865
  - 0.09297987958513441
  - 0.09349632842430045
  - 0.10067202090559547
  - 0.10545265690443499
  - 0.09625921048935997
  - 0.10066725478508334
  - 0.10458331522249464
  - 0.10424282689993834
  - 0.097635889244617
  mean:
  - 0.4931530366363057
  - 0.8002874272182527
  - 0.42486918474558855
  - 0.4935524971905585
  - 0.32375828178692867
  - 0.3198616181998041
  - 0.37127636979926687
  - 0.5912537260798436
  - 0.20549294322556833
  - 0.7549147421847722
  - 0.4433797600122535
  - 0.21279644791599464
  where: in-process
wall_time:
  search: 2818.5103810029977
  sensitivity: 715.1805586120008
  validation: 360.0869464509997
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
    - -0.7708166269711267
    - 0.013433854670082956
    - 0.1449219410291397
    - 0.20257214774216797
    - 0.24198034116441802
    - 0.27164514044476473
    - 0.28911822799643966
    - 0.28170191359860053
    - 0.24177649589471217
    - 0.27866311541886646
    - 0.519725
    closed_loop:
    - - -17.014156397833062
      - 0.0
    - - -7.32488269702333
      - -6.025772691254002
    - - -7.32488269702333
      - 6.025772691254002
    - - -4.369585733711258
      - 0.0
    - - -1.0723504241466228
      - 0.0
    - - -0.8447607963383729
      - 0.0
    filter:
    - - -25.511681489430345
      - 0.0
    - - -25.51168098036967
      - 0.0
    - - -7.353380000000003
      - -8.289803241470295e-08
    - - -7.353380000000003
      - 8.289803241470295e-08
    - - -3.0334899999999982
      - -2.82795917167313e-07
    - - -3.0334899999999982
      - 2.82795917167313e-07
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
    t_N: 4.60562
    V0: 1.0
    VN: 15.0
    N: 10
    partition_exponent: 0.19609
    trim: small_angle
    pitch_rate: paper
  design:
    abar: printed
    check_model: jacobian
    j: 10
    Q0:
    - 1.61617
    - 2.3721
    - 0.746992
    - 0.519725
    - 1.04633
    - 0.686307
    R:
    - 0.0520454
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
    rho_x: 7.35338
    rho_z: 3.03349
    r: 8.41001
    gains: derived
    frame_switch: keep
  controller:
    law: lq
    airspeed_target: path
    px4:
      transition_start: 0.5
      VT_F_TRANS_DUR: 3.5
      VT_ARSP_TRANS: 10.0
      VT_TRANS_TIMEOUT: 15.0
      FW_PSP_OFF: 3.0
      MPC_Z_P: 1.0
      MPC_Z_VEL_P_ACC: 4.0
      MPC_Z_VEL_I_ACC: 2.0
      MPC_Z_VEL_D_ACC: 0.0
      MPC_Z_VEL_MAX_UP: 8.0
      MPC_Z_VEL_MAX_DN: 1.5
      MPC_THR_MIN: 3.77
      MPC_THR_MAX: 31.4
      MC_PITCH_P: 6.5
      MC_PITCHRATE_MAX: 220.0
      MC_PITCHRATE_P: 1.2
      MC_PITCHRATE_I: 1.2
      MC_PITCHRATE_D: 0.002
      MC_PR_INT_LIM: 0.5
      FW_P_TC: 0.2
      FW_P_RMAX_POS: 60.0
      FW_P_RMAX_NEG: 60.0
      FW_PR_P: 0.72
      FW_PR_I: 2.0
      FW_PR_FF: 0.0
      FW_PR_IMAX: 0.5
      FW_P_LIM_MAX: 30.0
      FW_P_LIM_MIN: -30.0
      FW_T_ALT_TC: 5.0
      FW_T_HRATE_FF: 1.0
      FW_T_TAS_TC: 5.0
      FW_T_CLMB_MAX: 8.0
      FW_T_SINK_MAX: 5.0
      FW_T_SPDWEIGHT: 0.0
      FW_T_THR_DAMPING: 0.5
      FW_T_THR_INTEG: 0.1
      FW_T_PTCH_DAMP: 1.0
      FW_T_I_GAIN_PIT: 0.1
      FW_THR_TRIM: 1.18
      FW_THR_MIN: 0.0
      FW_THR_MAX: 31.4
    ardupilot:
      transition_start: 1.5
      Q_TAILSIT_RAT_FW: 50.0
      Q_TAILSIT_ANGLE: 45.0
      Q_P_POSZ_P: 1.0
      Q_P_VELZ_P: 5.0
      Q_WP_SPEED_UP: 6.0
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
      PTCH2SRV_TCONST: 0.4
      PTCH2SRV_RMAX_UP: 0.0
      PTCH2SRV_RMAX_DN: 0.0
      PTCH_RATE_P: 0.72
      PTCH_RATE_I: 2.0
      PTCH_RATE_D: 0.0
      PTCH_RATE_FF: 0.0
      PTCH_RATE_IMAX: 0.5
      TECS_TIME_CONST: 5.0
      TECS_THR_DAMP: 0.5
      TECS_INTEG_GAIN: 0.3
      TECS_PTCH_DAMP: 1.0
      TECS_SPDWEIGHT: 0.0
      TECS_CLMB_MAX: 8.0
      TECS_SINK_MAX: 5.0
      TECS_PITCH_MAX: 45.0
      TECS_PITCH_MIN: -25.0
      PTCH_TRIM_DEG: 3.0
      TRIM_THROTTLE: 1.18
      THR_MIN: 0.0
      THR_MAX: 31.4
  disturbance:
    type: paper
    amplitude:
    - 1.5
    - 0.5
    t_N: 4.60562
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
