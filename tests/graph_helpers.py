"""Helpers of the graph tests: fly a scenario through the real node processes."""

from swqa_graph import topics


def subscribe(probe, msg_type, topic):
    got = []
    probe.create_subscription(msg_type, topic, got.append, topics.DATA_QOS)
    return got


def start_graph(graph, scenario, *plant_args, subscribers=2, extra=()):
    """Reference, controller and plant of ``scenario``; returns the plant process."""
    common = ["-p", f"scenario:={scenario}", *extra]
    graph.start("reference", "swqa_reference", "reference_node", *common,
                "-p", "use_sim_time:=true")
    graph.start("controller", "swqa_controller", "controller_node", *common,
                "-p", "use_sim_time:=true")
    return graph.start("plant", "swqa_plant", "plant_node", *common,
                       "-p", f"expected_state_subscribers:={subscribers}", *plant_args)


def summary(process, tag="SWQA_PLANT_SUMMARY"):
    import json
    for line in reversed(process.output().splitlines()):
        if line.startswith(tag + " "):
            return json.loads(line[len(tag) + 1:])
    return None
