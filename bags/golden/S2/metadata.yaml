rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  relative_file_paths:
  - S2_0.mcap
  duration:
    nanoseconds: 1175181858
  starting_time:
    nanoseconds_since_epoch: 1797154420581042849
  message_count: 5005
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
      type_description_hash: RIHS01_85ffe4c94904745097a0797f806b3b802ce431ead338d0fc31a13bc444f4c4ed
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
      type_description_hash: RIHS01_a7ba129dd3102ff0d1317685c797b5b5b4125f3a2db9493127c49b24b04ae8bf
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
      type_description_hash: RIHS01_7fabbd56a020b201d39a417f75eca907528a355d72fa9d72cbe25815e447efe3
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
  compression_format: ''
  compression_mode: ''
  files:
  - path: S2_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1797154420581042849
    duration:
      nanoseconds: 1175181858
    message_count: 5005
  custom_data:
    swqa.scenario: S2
    swqa.scenario_overrides: '{}'
  ros_distro: jazzy
