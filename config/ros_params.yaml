# Example --params-file for the nodes (ros2 run <pkg> <exe> --ros-args --params-file config/ros_params.yaml).
# Any scenario key can be given as <section>.<key>; the scenario file supplies the rest.
/**:
  ros__parameters:
    scenario: S2
    use_sim_time: true
swqa_plant:
  ros__parameters:
    use_sim_time: false        # the plant owns /clock
    mode: lock_step
    command_timeout: 1.0
    failsafe: hover
swqa_controller:
  ros__parameters:
    design.abar: printed
    filter.enabled: true
