"""Recorder throughput: PlantState published at increasing rates into the recorder; what
it receives, writes and loses, in messages/s and MB/s. Then the player's timing: the
golden bag played in timed mode at rate 1, how late its sends are against the schedule.

    python bench/record.py [--seconds 3] [--rates 1000,2000,5000,10000,20000]

The publisher is a separate process pacing itself by the wall clock; "sustained" means
every published message was written (no sequence gap, counts equal). The player's
lateness depends on the machine's load (printed with it).
"""

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from swqa_graph.processes import NodeProcess, domain_lease, ros_env


def publish(rate, seconds):
    import rclpy
    from rclpy.node import Node
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Bool
    from swqa_msgs.msg import PlantState
    from swqa_graph import topics
    rclpy.init()
    node = Node("bench_publisher")
    pub = node.create_publisher(PlantState, topics.PLANT_STATE, topics.DATA_QOS)
    ready = []
    node.create_subscription(Bool, topics.RECORDER_READY, ready.append, topics.LATCHED_QOS)
    while not ready:
        rclpy.spin_once(node, timeout_sec=0.05)
    msg = PlantState()
    size = len(serialize_message(msg))
    count = int(rate * seconds)
    start = time.perf_counter()
    for n in range(count):
        target = start + n / rate
        while time.perf_counter() < target:
            pass
        msg.sequence = n
        msg.t = n / rate
        pub.publish(msg)
    elapsed = time.perf_counter() - start
    time.sleep(0.5)
    print(json.dumps({"published": count, "seconds": elapsed, "bytes": size}), flush=True)
    rclpy.try_shutdown()


def trial(rate, seconds):
    with domain_lease() as domain, tempfile.TemporaryDirectory() as tmp:
        env = ros_env(domain)
        bag = Path(tmp) / "bench"
        recorder = NodeProcess("recorder", "swqa_bag", "recorder", [
            "-p", f"bag:={bag}", "-p", "topics:=['/swqa/plant/state']"], env, tmp)
        out = subprocess.run([sys.executable, __file__, "--publish", str(rate), str(seconds)],
                             env=env, capture_output=True, text=True, timeout=seconds + 60)
        pub = json.loads(out.stdout.strip().splitlines()[-1])
        recorder.send(signal.SIGINT)
        recorder.wait(60)
        recorder.stop()
        report = recorder.report()
        size = os.path.getsize(next(bag.glob("*.mcap")))
    topic = report["topics"]["/swqa/plant/state"]
    return pub, topic, report["lost"], size


def playback_lateness():
    """The player's report of the golden bag played timed at rate 1 (no subscriber)."""
    golden = Path(__file__).resolve().parents[1] / "bags" / "golden" / "S2"
    with domain_lease() as domain, tempfile.TemporaryDirectory() as tmp:
        player = NodeProcess("player", "swqa_bag", "player", [
            "-p", f"bag:={golden}", "-p", "mode:=timed", "-p", "rate:=1.0",
            "-p", "min_subscribers:=0"], ros_env(domain), tmp)
        player.wait(120)
        report = player.report()
        player.stop()
    return report


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--rates", default="1000,5000,10000,20000,40000,80000")
    parser.add_argument("--publish", nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.publish:
        publish(float(args.publish[0]), float(args.publish[1]))
        return
    print(f"{'target/s':>9s} {'achieved/s':>10s} {'published':>9s} {'written':>8s} "
          f"{'lost':>6s} {'MB/s':>6s}  sustained")
    best = None
    for rate in (float(r) for r in args.rates.split(",")):
        pub, topic, lost, size = trial(rate, args.seconds)
        achieved = pub["published"] / pub["seconds"]
        ok = topic["written"] == pub["published"] and lost == 0
        mbs = achieved * pub["bytes"] / 1e6
        if ok:
            best = (achieved, mbs)
        print(f"{rate:9.0f} {achieved:10.0f} {pub['published']:9d} {topic['written']:8d} "
              f"{pub['published'] - topic['written']:6d} {mbs:6.2f}  {'yes' if ok else 'NO'}")
    if best:
        print(f"highest rate sustained without loss: {best[0]:.0f} PlantState/s "
              f"({best[1]:.2f} MB/s of CDR payload)")
    r = playback_lateness()
    print(f"timed playback of bags/golden/S2 at rate 1 (load average {os.getloadavg()[0]:.2f}):"
          f" sends late by p50 {r['lateness_p50'] * 1e3:.3f} ms, p99 "
          f"{r['lateness_p99'] * 1e3:.3f} ms, max {r['lateness_max'] * 1e3:.3f} ms, never "
          f"early (min {r['lateness_min'] * 1e3:.3f} ms)")


if __name__ == "__main__":
    main()
