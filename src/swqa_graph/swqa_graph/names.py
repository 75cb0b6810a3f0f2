"""Topic names of the SWQA graph and their types: ROS-free, for bag readers and tools that
run without rclpy. The QoS of each is in swqa_graph.topics."""

__all__ = ["REFERENCE", "PLANT_STATE", "MEASURED_STATE", "COMMAND", "STATUS", "CLOCK",
           "SCENARIO", "RECORDER_READY", "GRAPH_TOPICS", "TICK_TOPICS", "HISTORY_DEPTH"]

REFERENCE = "/swqa/reference"                  # swqa_msgs/msg/ReferenceState
PLANT_STATE = "/swqa/plant/state"              # swqa_msgs/msg/PlantState (true state)
MEASURED_STATE = "/swqa/plant/measured_state"  # swqa_msgs/msg/MeasuredState (the sensors)
COMMAND = "/swqa/controller/command"           # swqa_msgs/msg/ControlCommand
STATUS = "/swqa/controller/status"             # swqa_msgs/msg/ControllerStatus
CLOCK = "/clock"                               # rosgraph_msgs/msg/Clock
SCENARIO = "/swqa/scenario"                    # std_msgs/msg/String: the resolved scenario
RECORDER_READY = "/swqa/recorder/ready"        # std_msgs/msg/Bool, latched

HISTORY_DEPTH = 1000    # samples a reader may fall behind (5 s at 200 Hz)

# Every topic of a run and its type, in the order a recorder lists them.
GRAPH_TOPICS = {
    REFERENCE: "swqa_msgs/msg/ReferenceState",
    PLANT_STATE: "swqa_msgs/msg/PlantState",
    MEASURED_STATE: "swqa_msgs/msg/MeasuredState",
    COMMAND: "swqa_msgs/msg/ControlCommand",
    STATUS: "swqa_msgs/msg/ControllerStatus",
    CLOCK: "rosgraph_msgs/msg/Clock",
    SCENARIO: "std_msgs/msg/String",
}
# Topics with one message per control tick (t_0 .. t_N).
TICK_TOPICS = (REFERENCE, PLANT_STATE, MEASURED_STATE, COMMAND, STATUS, CLOCK)
