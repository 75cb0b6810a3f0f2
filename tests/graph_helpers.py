"""Helpers of the graph tests: fly a scenario through the real node processes."""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from swqa_graph import topics


# The probe's reader history holds a whole run of every topic: the test process takes
# messages more slowly than the graph produces them, and a keep-last queue of 1000 would
# drop the oldest (message 0) when the probe falls 1000 behind.
PROBE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=20000,
                       reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL)


def subscribe(probe, msg_type, topic):
    got = []
    probe.create_subscription(msg_type, topic, got.append, PROBE_QOS)
    return got


def start_graph(graph, scenario, *plant_args, subscribers=2, extra=(), probe=None):
    """Reference, controller and plant of ``scenario``; returns the plant process.

    With ``probe``, the plant starts only once every probe subscription to a reference
    or controller topic has matched its publisher: the plant's start gate sees its own
    writers only, and a probe that matched the controller late could miss command 0.
    """
    common = ["-p", f"scenario:={scenario}", *extra]
    graph.start("reference", "swqa_reference", "reference_node", *common,
                "-p", "use_sim_time:=true")
    graph.start("controller", "swqa_controller", "controller_node", *common,
                "-p", "use_sim_time:=true")
    if probe is not None:
        waiting = [s for s in probe.subscriptions
                   if s.topic_name in (topics.REFERENCE, topics.COMMAND, topics.STATUS)]
        assert probe.spin_until(lambda: all(s.get_publisher_count() > 0 for s in waiting), 60)
    return graph.start("plant", "swqa_plant", "plant_node", *common,
                       "-p", f"expected_state_subscribers:={subscribers}", *plant_args)


def summary(process, tag="SWQA_PLANT_SUMMARY"):
    import json
    for line in reversed(process.output().splitlines()):
        if line.startswith(tag + " "):
            return json.loads(line[len(tag) + 1:])
    return None
