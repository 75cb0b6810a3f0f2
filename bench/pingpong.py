"""Two-process lock-step ping-pong with the events executor (the graph's executor):
the middleware's round trip, the floor of one lock-step control period.

    python bench/pingpong.py [--rounds 2000] [--raw] [--attributed]   (one JSON line)

``--raw`` sends serialized bytes and takes them raw, as the graph's nodes do (no
rclpy message conversion on either side). ``--attributed`` has the ping side take its
pongs as the plant takes commands (swqa_graph.rcl_reader: through rcl, woken by a
semaphore, in its own loop), the echo side as the controller does (events executor),
and also reports the median cost of the ``publish`` call with that one reader and with
none.
"""

import argparse
import json
import statistics
import subprocess
import sys
import time

from swqa_graph.processes import domain_lease, ros_env


def echo(seconds, raw):
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node
    from std_msgs.msg import Float64MultiArray
    from swqa_graph.topics import DATA_QOS
    rclpy.init()
    node = Node("echo")
    pub = node.create_publisher(Float64MultiArray, "/pong", DATA_QOS)
    node.create_subscription(Float64MultiArray, "/ping", pub.publish, DATA_QOS, raw=raw)
    executor = EventsExecutor()
    executor.add_node(node)
    end = time.monotonic() + seconds
    try:
        while time.monotonic() < end and rclpy.ok():
            executor.spin_once(timeout_sec=0.05)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass                    # the ping side ends the echo with SIGTERM
    rclpy.try_shutdown()


def ping_attributed(rounds):
    """The ping side as the plant: a RawReader and a loop of its own."""
    import rclpy
    from rclpy.node import Node
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Float64MultiArray
    from swqa_graph.rcl_reader import RawReader
    from swqa_graph.topics import DATA_QOS
    rclpy.init()
    node = Node("ping")
    pub = node.create_publisher(Float64MultiArray, "/ping", DATA_QOS)
    reader = RawReader(node, Float64MultiArray, "/pong", DATA_QOS)
    msg = serialize_message(Float64MultiArray(data=[0.0] * 25))
    while pub.get_subscription_count() < 1 or reader.publisher_count() < 1:
        time.sleep(0.01)
    time.sleep(0.3)
    times, publish = [], []
    while len(times) < rounds:
        sent = time.perf_counter()
        pub.publish(msg)
        publish.append(time.perf_counter() - sent)
        while reader.take() is None:
            reader.wait(time.monotonic() + 1.0)
        times.append(time.perf_counter() - sent)
    # The same publish with no reader anywhere: what the reader's delivery costs the writer.
    alone = node.create_publisher(Float64MultiArray, "/nobody", DATA_QOS)
    unread = []
    for _ in range(rounds):
        sent = time.perf_counter()
        alone.publish(msg)
        unread.append(time.perf_counter() - sent)
    reader.close()
    rclpy.try_shutdown()
    times.sort()
    return {"median_ms": statistics.median(times) * 1e3,
            "p99_ms": times[int(0.99 * len(times))] * 1e3, "rounds": rounds, "raw": True,
            "attributed": True, "publish_us": statistics.median(publish) * 1e6,
            "publish_unread_us": statistics.median(unread) * 1e6}


def ping(rounds, raw):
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
    if raw:
        from rclpy.serialization import serialize_message
        msg = serialize_message(msg)

    def on_pong(_):
        times.append(time.perf_counter() - state["sent"])
        if len(times) < rounds:
            state["sent"] = time.perf_counter()
            pub.publish(msg)

    node.create_subscription(Float64MultiArray, "/pong", on_pong, DATA_QOS, raw=raw)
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
            "p99_ms": times[int(0.99 * len(times))] * 1e3, "rounds": rounds, "raw": raw}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=2000)
    parser.add_argument("--raw", action="store_true", help="serialized bytes, raw takes")
    parser.add_argument("--attributed", action="store_true",
                        help="the ping side takes as the plant does (implies --raw)")
    parser.add_argument("--echo", type=float, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.echo:
        echo(args.echo, args.raw)
        return
    with domain_lease() as domain:
        import os
        os.environ.update(ros_env(domain))
        raw = args.raw or args.attributed
        peer = subprocess.Popen([sys.executable, __file__, "--echo", "60"]
                                + (["--raw"] if raw else []), env=os.environ.copy())
        try:
            print(json.dumps(ping_attributed(args.rounds) if args.attributed
                             else ping(args.rounds, raw)))
        finally:
            peer.terminate()
            peer.wait(10)


if __name__ == "__main__":
    main()
