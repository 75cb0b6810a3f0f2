"""Two-process lock-step ping-pong with the events executor (the graph's executor):
the middleware's round trip, the floor of one lock-step control period.

    python bench/pingpong.py [--rounds 2000]   (prints one JSON line)
"""

import argparse
import json
import statistics
import subprocess
import sys
import time

from swqa_graph.processes import domain_lease, ros_env


def echo(seconds):
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node
    from std_msgs.msg import Float64MultiArray
    from swqa_graph.topics import DATA_QOS
    rclpy.init()
    node = Node("echo")
    pub = node.create_publisher(Float64MultiArray, "/pong", DATA_QOS)
    node.create_subscription(Float64MultiArray, "/ping", pub.publish, DATA_QOS)
    executor = EventsExecutor()
    executor.add_node(node)
    end = time.monotonic() + seconds
    while time.monotonic() < end and rclpy.ok():
        executor.spin_once(timeout_sec=0.05)
    rclpy.try_shutdown()


def ping(rounds):
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node
    from std_msgs.msg import Float64MultiArray
    from swqa_graph.topics import DATA_QOS
    rclpy.init()
    node = Node("ping")
    pub = node.create_publisher(Float64MultiArray, "/ping", DATA_QOS)
    times = []
    state = {"sent": 0.0}
    msg = Float64MultiArray(data=[0.0] * 25)

    def on_pong(_):
        times.append(time.perf_counter() - state["sent"])
        if len(times) < rounds:
            state["sent"] = time.perf_counter()
            pub.publish(msg)

    node.create_subscription(Float64MultiArray, "/pong", on_pong, DATA_QOS)
    executor = EventsExecutor()
    executor.add_node(node)
    while pub.get_subscription_count() < 1:
        executor.spin_once(timeout_sec=0.05)
    time.sleep(0.3)
    state["sent"] = time.perf_counter()
    pub.publish(msg)
    while len(times) < rounds:
        executor.spin_once(timeout_sec=0.05)
    rclpy.try_shutdown()
    times.sort()
    return {"median_ms": statistics.median(times) * 1e3,
            "p99_ms": times[int(0.99 * len(times))] * 1e3, "rounds": rounds}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=2000)
    parser.add_argument("--echo", type=float, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.echo:
        echo(args.echo)
        return
    with domain_lease() as domain:
        import os
        os.environ.update(ros_env(domain))
        peer = subprocess.Popen([sys.executable, __file__, "--echo", "60"], env=os.environ.copy())
        try:
            print(json.dumps(ping(args.rounds)))
        finally:
            peer.terminate()
            peer.wait(10)


if __name__ == "__main__":
    main()
