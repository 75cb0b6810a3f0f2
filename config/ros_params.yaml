# Example --params-file for the scenario nodes (reference, controller, plant):
#   ros2 run swqa_controller controller_node --ros-args --params-file config/ros_params.yaml
# Keys under /** reach every node given this file; any scenario key can be set as
# <section>.<key> (swqa-scenario keys lists them), the scenario file supplies the rest.
# To hand every node the same complete scenario, as swqa-run does, write one with
#   swqa-scenario params S2 --set design.aircraft.mass=1.44 > my_params.yaml
# Give it to the scenario nodes only: a node refuses a parameter it does not take.
/**:
  ros__parameters:
    scenario: S2
swqa_reference:
  ros__parameters:
    use_sim_time: true         # paced by the plant's /clock
swqa_plant:
  ros__parameters:
    mode: lock_step
    command_timeout: 1.0
    failsafe: hover
swqa_controller:
  ros__parameters:
    design.abar: printed
    filter.enabled: true
