rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  relative_file_paths:
  - S2_0.mcap
  duration:
    nanoseconds: 1942519246
  starting_time:
    nanoseconds_since_epoch: 1797370685096603890
  message_count: 6009
  topics_with_message_count:
  - topic_metadata:
      name: /swqa/reference
      type: swqa_msgs/msg/ReferenceState
      serialization_format: cdr
      offered_qos_profiles:
      - history: unknown
        depth: 0
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_0a24ed0ec7328139d8cc4b190c7892365ec20f8cd1e28fac734c1552ebc2fe8f
    message_count: 1001
  - topic_metadata:
      name: /swqa/scenario
      type: std_msgs/msg/String
      serialization_format: cdr
      offered_qos_profiles:
      - history: unknown
        depth: 0
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18
    message_count: 3
  - topic_metadata:
      name: /swqa/plant/state
      type: swqa_msgs/msg/PlantState
      serialization_format: cdr
      offered_qos_profiles:
      - history: unknown
        depth: 0
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_39cd7e1439384e01cdd6f99b3b1b76ca3538b426e8b60ae8ac7b290106cb4d23
    message_count: 1001
  - topic_metadata:
      name: /swqa/plant/measured_state
      type: swqa_msgs/msg/MeasuredState
      serialization_format: cdr
      offered_qos_profiles:
      - history: unknown
        depth: 0
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_cffd98fcf8631eed5672d764c17e2d609d6e7da6d9fa2f593982cdbc563dd92b
    message_count: 1001
  - topic_metadata:
      name: /clock
      type: rosgraph_msgs/msg/Clock
      serialization_format: cdr
      offered_qos_profiles:
      - history: unknown
        depth: 0
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564
    message_count: 1001
  - topic_metadata:
      name: /swqa/controller/command
      type: swqa_msgs/msg/ControlCommand
      serialization_format: cdr
      offered_qos_profiles:
      - history: unknown
        depth: 0
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_111018014346d337cadf5514f689991f7a7c5c0cb96e0a2735342a042b0eb7f8
    message_count: 1001
  - topic_metadata:
      name: /swqa/controller/status
      type: swqa_msgs/msg/ControllerStatus
      serialization_format: cdr
      offered_qos_profiles:
      - history: unknown
        depth: 0
        reliability: reliable
        durability: transient_local
        deadline:
          sec: 9223372036
          nsec: 854775807
        lifespan:
          sec: 9223372036
          nsec: 854775807
        liveliness: automatic
        liveliness_lease_duration:
          sec: 9223372036
          nsec: 854775807
        avoid_ros_namespace_conventions: false
      type_description_hash: RIHS01_dd1dc3fc4e61ac4a884901eca06c9c7ef1d9a94e17ff3046645b18d450d1bd98
    message_count: 1001
  compression_format: ''
  compression_mode: ''
  files:
  - path: S2_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1797370685096603890
    duration:
      nanoseconds: 1942519246
    message_count: 6009
  custom_data:
    swqa.resolved_scenario: "name: S2\ndescription: State feedback + Beard-Jones filter\
      \ (IV.7); disturbance (V.6) added to (II.1).\naircraft:\n  mass: 1.6\n  inertia_x:\
      \ 0.058\n  inertia_y: 0.048\n  inertia_z: 0.052\n  gravity: 9.81\n  air_density:\
      \ 1.2\n  span: 1.35\n  aspect_ratio: 6.0\n  mean_chord: 0.165\n  cg_location:\
      \ 0.1\n  aero_center: 0.25\n  aero:\n    CL0: 0.1875\n    CL1: 0.066\n    CD0:\
      \ 0.0212\n    CD1: 0.0014\n    CD2: 0.0004\n    CM0: -0.0134\n    CM1: 0.0092\n\
      aero:\n  model: paper\n  alpha0: 12.0\n  M: 50.0\n  x_cp: 0.25\npath:\n  t_N:\
      \ 5.0\n  V0: 1.0\n  VN: 15.0\n  N: 10\n  partition_exponent: 0.24765380604796663\n\
      \  trim: small_angle\n  pitch_rate: paper\ndesign:\n  abar: printed\n  check_model:\
      \ jacobian\n  j: 10\n  Q0: [1.0, 1.0, 1.0, 1.0, 2.0, 2.0]\n  R: [0.05, 1.0]\n\
      \  aircraft:\n    mass: 1.6\n    inertia_x: 0.058\n    inertia_y: 0.048\n  \
      \  inertia_z: 0.052\n    gravity: 9.81\n    air_density: 1.2\n    span: 1.35\n\
      \    aspect_ratio: 6.0\n    mean_chord: 0.165\n    cg_location: 0.1\n    aero_center:\
      \ 0.25\n    aero:\n      CL0: 0.1875\n      CL1: 0.066\n      CD0: 0.0212\n\
      \      CD1: 0.0014\n      CD2: 0.0004\n      CM0: -0.0134\n      CM1: 0.0092\n\
      filter:\n  enabled: true\n  rho_x: 4.25\n  rho_z: 5.51\n  r: 6.0\n  gains: derived\n\
      \  frame_switch: keep\ncontroller:\n  law: lq\n  airspeed_target: path\n  px4:\n\
      \    transition_start: 0.5\n    VT_F_TRANS_DUR: 3.5\n    VT_ARSP_TRANS: 10.0\n\
      \    VT_TRANS_TIMEOUT: 15.0\n    FW_PSP_OFF: 3.0\n    MPC_Z_P: 1.0\n    MPC_Z_VEL_P_ACC:\
      \ 4.0\n    MPC_Z_VEL_I_ACC: 2.0\n    MPC_Z_VEL_D_ACC: 0.0\n    MPC_Z_VEL_MAX_UP:\
      \ 8.0\n    MPC_Z_VEL_MAX_DN: 1.5\n    MPC_THR_MIN: 3.77\n    MPC_THR_MAX: 31.4\n\
      \    MC_PITCH_P: 6.5\n    MC_PITCHRATE_MAX: 220.0\n    MC_PITCHRATE_P: 1.2\n\
      \    MC_PITCHRATE_I: 1.2\n    MC_PITCHRATE_D: 0.002\n    MC_PR_INT_LIM: 0.5\n\
      \    FW_P_TC: 0.2\n    FW_P_RMAX_POS: 60.0\n    FW_P_RMAX_NEG: 60.0\n    FW_PR_P:\
      \ 0.72\n    FW_PR_I: 2.0\n    FW_PR_FF: 0.0\n    FW_PR_IMAX: 0.5\n    FW_P_LIM_MAX:\
      \ 30.0\n    FW_P_LIM_MIN: -30.0\n    FW_T_ALT_TC: 5.0\n    FW_T_HRATE_FF: 1.0\n\
      \    FW_T_TAS_TC: 5.0\n    FW_T_CLMB_MAX: 8.0\n    FW_T_SINK_MAX: 5.0\n    FW_T_SPDWEIGHT:\
      \ 0.0\n    FW_T_THR_DAMPING: 0.5\n    FW_T_THR_INTEG: 0.1\n    FW_T_PTCH_DAMP:\
      \ 1.0\n    FW_T_I_GAIN_PIT: 0.1\n    FW_THR_TRIM: 1.18\n    FW_THR_MIN: 0.0\n\
      \    FW_THR_MAX: 31.4\n  ardupilot:\n    transition_start: 1.5\n    Q_TAILSIT_RAT_FW:\
      \ 50.0\n    Q_TAILSIT_ANGLE: 45.0\n    Q_P_POSZ_P: 1.0\n    Q_P_VELZ_P: 5.0\n\
      \    Q_WP_SPEED_UP: 6.0\n    Q_WP_SPEED_DN: 1.5\n    thrust_min: 0.0\n    thrust_max:\
      \ 31.4\n    Q_A_ANG_PIT_P: 4.5\n    Q_A_RATE_P_MAX: 0.0\n    Q_A_RATE_FF_ENAB:\
      \ true\n    Q_A_RAT_PIT_P: 1.2\n    Q_A_RAT_PIT_I: 1.2\n    Q_A_RAT_PIT_D: 0.002\n\
      \    Q_A_RAT_PIT_IMAX: 0.5\n    PTCH2SRV_TCONST: 0.4\n    PTCH2SRV_RMAX_UP:\
      \ 0.0\n    PTCH2SRV_RMAX_DN: 0.0\n    PTCH_RATE_P: 0.72\n    PTCH_RATE_I: 2.0\n\
      \    PTCH_RATE_D: 0.0\n    PTCH_RATE_FF: 0.0\n    PTCH_RATE_IMAX: 0.5\n    TECS_TIME_CONST:\
      \ 5.0\n    TECS_THR_DAMP: 0.5\n    TECS_INTEG_GAIN: 0.3\n    TECS_PTCH_DAMP:\
      \ 1.0\n    TECS_SPDWEIGHT: 0.0\n    TECS_CLMB_MAX: 8.0\n    TECS_SINK_MAX: 5.0\n\
      \    TECS_PITCH_MAX: 45.0\n    TECS_PITCH_MIN: -25.0\n    PTCH_TRIM_DEG: 3.0\n\
      \    TRIM_THROTTLE: 1.18\n    THR_MIN: 0.0\n    THR_MAX: 31.4\ndisturbance:\n\
      \  type: paper\n  amplitude: [1.5, 0.5]\n  t_N: 5.0\n  start: 0.0\n  frequency:\
      \ 1.0\n  phase: 0.0\nwind:\n  constant: [0.0, 0.0]\n  gust:\n    amplitude:\
      \ [0.0, 0.0]\n    start: 2.0\n    length: 1.0\n  dryden:\n    enabled: false\n\
      \    sigma_u: 1.46\n    sigma_w: 0.77\n    L_u: 67.0\n    L_w: 10.0\n    airspeed:\
      \ 10.0\nactuators:\n  thrust_min: -.inf\n  thrust_max: .inf\n  moment_max: .inf\n\
      \  thrust_rate_max: .inf\n  moment_rate_max: .inf\n  tau_thrust: 0.0\n  tau_moment:\
      \ 0.0\nsensors:\n  noise: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n  bias: [0.0, 0.0,\
      \ 0.0, 0.0, 0.0, 0.0]\n  delay_ticks: 0\nsimulation:\n  plant_rate: 1000.0\n\
      \  control_rate: 200.0\n  duration: 5.0\n  seed: 0\nno_fall:\n  altitude_tolerance:\
      \ 0.5\n  sink_rate_tolerance: 0.5\n"
    swqa.version: 0.1.0+git.09d7f40-dirty
    swqa.layout: '2'
  ros_distro: jazzy
