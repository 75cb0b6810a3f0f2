"""Helpers of the graph tests: fly a scenario through the real node processes."""


from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from swqa_graph.params_file import ros_params_yaml
from swqa_core.scenario import load_scenario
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


def params_file(graph, scenario, name="scenario_params.yaml"):
    """The resolved ``scenario`` (a Scenario, a name or a path) as a --params-file."""
    if not hasattr(scenario, "flat"):
        scenario = load_scenario(scenario)
    graph.log_dir.mkdir(parents=True, exist_ok=True)
    path = graph.log_dir / name
    path.write_text(ros_params_yaml(scenario))
    return str(path)


def start_graph(graph, scenario, *plant_args, state_subscribers=1, extra=(), probe=None):
    """Reference, controller and plant of ``scenario``, all from one resolved params file
    as swqa-run does; returns the plant process.

    With ``probe``, the plant starts only once every probe subscription to a reference
    or controller topic has matched its publisher: the plant's start gate sees its own
    writers only, and a probe that matched the controller late could miss command 0.
    """
    common = ["--params-file", params_file(graph, scenario), *extra]
    graph.start("reference", "swqa_reference", "reference_node", *common)
    graph.start("controller", "swqa_controller", "controller_node", *common)
    if probe is not None:
        waiting = [s for s in probe.subscriptions
                   if s.topic_name in (topics.REFERENCE, topics.COMMAND, topics.STATUS)]
        assert probe.spin_until(lambda: all(s.get_publisher_count() > 0 for s in waiting), 60)
    return graph.start("plant", "swqa_plant", "plant_node", *common,
                       "-p", f"expected_state_subscribers:={state_subscribers}", *plant_args)


def summary(process):
    """The report the node wrote when it ended (swqa_graph.reports), or None."""
    return process.report()


def wait_for_output(process, text, timeout, count=1):
    """Poll ``process``'s log until ``text`` occurs ``count`` times; True if it did."""
    import time
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if process.output().count(text) >= count:
            return True
        if process.poll() is not None:
            break
        time.sleep(0.02)
    return process.output().count(text) >= count
