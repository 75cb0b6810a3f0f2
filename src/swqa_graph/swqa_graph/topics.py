"""Topic names of the SWQA graph and the QoS of each, in one place.

Data topics are RELIABLE (lock-step must never lose a message) and TRANSIENT_LOCAL with a
history of 1000: a subscriber whose match completes a little after the first messages
(discovery is asynchronous) still receives them, so the start of a run is never missed,
and a reader may fall 1000 samples (5 s at 200 Hz) behind before it loses any.
/clock is published RELIABLE, TRANSIENT_LOCAL, depth 1 by the plant; the rclpy time
source subscribes to it BEST_EFFORT, which is compatible.
"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

__all__ = ["REFERENCE", "PLANT_STATE", "COMMAND", "STATUS", "CLOCK", "RECORDER_READY",
           "DATA_QOS", "CLOCK_QOS", "LATCHED_QOS", "GRAPH_TOPICS", "describe_qos"]

REFERENCE = "/swqa/reference"             # swqa_msgs/msg/ReferenceState
PLANT_STATE = "/swqa/plant/state"         # swqa_msgs/msg/PlantState
COMMAND = "/swqa/controller/command"      # swqa_msgs/msg/ControlCommand
STATUS = "/swqa/controller/status"        # swqa_msgs/msg/ControllerStatus
CLOCK = "/clock"                          # rosgraph_msgs/msg/Clock
RECORDER_READY = "/swqa/recorder/ready"   # std_msgs/msg/Bool, latched

# Every topic of a run and its type, in the order a recorder lists them.
GRAPH_TOPICS = {
    REFERENCE: "swqa_msgs/msg/ReferenceState",
    PLANT_STATE: "swqa_msgs/msg/PlantState",
    COMMAND: "swqa_msgs/msg/ControlCommand",
    STATUS: "swqa_msgs/msg/ControllerStatus",
    CLOCK: "rosgraph_msgs/msg/Clock",
}

DATA_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)
CLOCK_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                       reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL)
LATCHED_QOS = CLOCK_QOS


def describe_qos(qos):
    """One line for the start-up log."""
    return (f"{qos.reliability.name.lower()}, {qos.durability.name.lower()}, "
            f"{qos.history.name.lower()} depth {qos.depth}")
