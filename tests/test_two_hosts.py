"""Two hosts on one machine: the plant, reference and recorder in one network namespace,
the controller in another, joined by one veth pair and nothing else; discovery by initial
peers over UDPv4 only, with exactly the LAN configuration of config/lan/ (the example
addresses replaced by the namespaces' own). See docs/two-hosts.md.

The flights are swqa-run's own (swqa_bringup.runner.run_scenario: the same processes,
arguments, resolved params file, stop order and verdict); only where each process runs
and its discovery environment differ (``placed``).

- lock-step across the two hosts, the controller started late (by hand on the other
  computer, once the simulation host waits for it), records the one-host bag of
  swqa-run bit for bit: every serialized payload, topic by topic (the controller's
  compute_time, a wall-clock measurement, masked);
- real time across them, all nodes started at once as swqa-run does, is paced by the
  wall clock (control period p50 within 10 % of 5 ms);
- the profile is in force (UDP sockets only on the LAN address, no multicast discovery
  port, no Fast DDS shared memory), the traffic crossed the veth pair, and the ports
  bound are those docs/two-hosts.md tells a firewall to open;
- discovery across the hosts is timed: a participant joining a running one on the
  other host gets its latched sample within DISCOVERY_BOUND.

Skipped where network namespaces cannot be created (not root, no ``ip``). Namespaces and
links are removed at the end, also on failure, and leftovers of a killed earlier run
are removed first (swqa_graph.netns).
"""

import json
import os
import re
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from contextlib import ExitStack
from pathlib import Path

import pytest

from swqa_bag.bag_reader import read_raw
from swqa_bringup import runner
from swqa_core.scenario import load_scenario
from swqa_graph import names, netns
from swqa_graph.domains import port_range
from swqa_graph.processes import NodeProcess, executable

ROOT = Path(__file__).resolve().parents[1]
LAN = ROOT / "config" / "lan"
PROFILE = LAN / "fastdds_lan.xml"
ENV_FILE = LAN / "lan.env"
XMLNS = {"p": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
# The example addresses of config/lan/fastdds_lan.xml: simulation host, controller host.
EXAMPLE_SIM, EXAMPLE_CONTROLLER = "192.168.1.10", "192.168.1.20"
ENV_KEYS = {"ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE", "RMW_IMPLEMENTATION",
            "FASTRTPS_DEFAULT_PROFILES_FILE"}
# Variables that would change discovery behind the profile's back.
FOREIGN_DISCOVERY = ("ROS_STATIC_PEERS", "ROS_DISCOVERY_SERVER", "ROS_LOCALHOST_ONLY",
                     "RMW_FASTRTPS_USE_QOS_FROM_XML", "FASTDDS_BUILTIN_TRANSPORTS")
CONTROLLER_HOST_LABELS = {"controller"}       # the runner's labels of the other computer
UNIQUE_FLOW_PORTS = range(7000, 7400)   # Fast DDS unique-flow readers (rmw's graph info)
LATE_JOINS = 5           # discovery probes: subscribers that join a running publisher
DISCOVERY_BOUND = 1.0    # [s] they must match within: below the plant's start settle (0.2 s)
                         # plus lock-step command timeout (1 s); the profile's announcement
                         # period (0.25 s) bounds it, Fast DDS's default (3 s) would not

# Run inside the controller's namespace: wait until the simulation host's nodes have
# logged their start-up (their entities exist), then become the controller (exec: same
# process id, so the runner's signals reach it). Exit 3 after the deadline.
_START_LATE = """
import os, re, sys, time
logs, deadline, argv = sys.argv[1].split(","), time.monotonic() + float(sys.argv[2]), sys.argv[3:]
line = re.compile(r"^\\[\\w+\\] \\[[0-9.]+\\] \\[", re.M)
def up(path):
    try:
        return line.search(open(path, errors="replace").read()) is not None
    except OSError:
        return False
while not all(up(p) for p in logs):
    if time.monotonic() > deadline:
        sys.exit(3)
    time.sleep(0.02)
os.execv(argv[0], argv)
"""


# Discovery probes, run with the LAN environment. The publisher (simulation host) offers
# one latched sample and stays up until SIGINT; each subscriber (controller host) is a new
# participant joining it, and prints how long after its subscription existed the
# publisher matched and the sample arrived.
_PROBE_PUBLISHER = """
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
rclpy.init()
node = rclpy.create_node("swqa_probe_publisher")
qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.TRANSIENT_LOCAL)
node.create_publisher(String, "/swqa_probe/discovery", qos).publish(String(data="here"))
print("probe publisher up", flush=True)
try:
    while True:
        rclpy.spin_once(node, timeout_sec=0.05)
except (KeyboardInterrupt, ExternalShutdownException):
    pass
node.destroy_node()
rclpy.try_shutdown()
"""
_PROBE_SUBSCRIBER = """
import json, time
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
rclpy.init()
node = rclpy.create_node("swqa_probe_subscriber")
qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.TRANSIENT_LOCAL)
got = []
sub = node.create_subscription(String, "/swqa_probe/discovery", got.append, qos)
start, matched = time.monotonic(), None
while not got and time.monotonic() < start + 10.0:
    rclpy.spin_once(node, timeout_sec=0.001)
    if matched is None and sub.get_publisher_count() > 0:
        matched = time.monotonic() - start
print(json.dumps({"matched": matched, "data": time.monotonic() - start if got else None}))
node.destroy_node()
rclpy.shutdown()
"""


# -- configuration ------------------------------------------------------------------------

def read_env_file(path):
    """KEY=VALUE lines of an env file (comments and blank lines skipped)."""
    values = {}
    for line in Path(path).read_text().splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        key, sep, value = line.partition("=")
        assert sep and key.isidentifier(), f"{path}: not KEY=VALUE: {line!r}"
        values[key] = value
    return values


def render_profile(lan, dest):
    """config/lan/fastdds_lan.xml with the namespaces' addresses in place of the example
    ones (what docs/two-hosts.md's sed line does)."""
    text = PROFILE.read_text()
    assert text.count(EXAMPLE_SIM) >= 3 and text.count(EXAMPLE_CONTROLLER) >= 3, PROFILE
    dest.write_text(text.replace(EXAMPLE_SIM, lan.a.address)
                    .replace(EXAMPLE_CONTROLLER, lan.b.address))
    return dest


def max_initial_peers():
    """maxInitialPeersRange of the profile: how many participants of one host a peer
    address stands for."""
    return int(ET.parse(PROFILE).getroot().find(".//p:maxInitialPeersRange", XMLNS).text)


def lan_env(env, profile):
    """A node's environment from the runner (ros_env: its domain, LOCALHOST) made a LAN
    node's: config/lan/lan.env applied, with the runner's domain and the rendered profile
    in place of the file's examples."""
    env = dict(env)
    for key in FOREIGN_DISCOVERY:
        env.pop(key, None)
    settings = read_env_file(ENV_FILE)
    assert set(settings) == ENV_KEYS, f"{ENV_FILE}: keys {sorted(settings)}"
    domain = env["ROS_DOMAIN_ID"]
    env.update(settings, ROS_DOMAIN_ID=domain, FASTRTPS_DEFAULT_PROFILES_FILE=str(profile))
    return env


def placed(lan, profile, run_logs, late_controller):
    """A stand-in for the runner's NodeProcess: the same command line, run in the
    controller's namespace (``lan.b``) for the controller, in the simulation host's
    (``lan.a``) for every other node, with the LAN environment. ``late_controller``: the
    controller starts only once recorder, reference and plant have logged their
    start-up."""
    def node_process(label, package, name, ros_args=(), env=None, log_dir=None, argv=None):
        host = lan.b if label in CONTROLLER_HOST_LABELS else lan.a
        if argv is None:
            program = executable(package, name) if package is not None else Path(name)
            argv = [str(program), "--ros-args", *ros_args]
        if late_controller and host is lan.b:
            logs = ",".join(str(Path(run_logs) / f"{n}.log")
                            for n in ("recorder", "reference", "plant"))
            argv = [sys.executable, "-c", _START_LATE, logs, "60", *argv]
        return NodeProcess(label, None, None, env=lan_env(env, profile),
                           log_dir=log_dir or run_logs, argv=host.argv(argv))
    return node_process


# -- fixtures -----------------------------------------------------------------------------

@pytest.fixture
def lan():
    """Two namespaces joined by a veth pair (swqa_graph.netns), removed at the end."""
    reason = netns.unavailable_reason()
    if reason:
        pytest.skip(f"network namespaces unavailable: {reason}")
    with ExitStack() as stack:
        try:
            hosts = stack.enter_context(netns.two_hosts())
        except netns.NetnsUnavailable as exc:
            pytest.skip(f"network namespaces cannot be created here: {exc}")
        yield hosts
    assert not any(n.startswith(f"{netns.PREFIX}_{os.getpid()}_") for n in netns.namespaces())


# -- flying -------------------------------------------------------------------------------

def shm_mapped(pids):
    """Fast DDS shared-memory files (transport segments, ports, data-sharing pools) the
    processes ``pids`` map (lttng's wait segments are not Fast DDS's)."""
    files = set()
    for pid in pids:
        try:
            text = Path(f"/proc/{pid}/maps").read_text()
        except OSError:
            continue
        files.update(line.rsplit("/", 1)[-1] for line in text.splitlines() if "/dev/shm/" in line)
    return sorted(f for f in files if re.match(r"(sem\.)?fast(rtps|dds|_datasharing)", f))


class Flight:
    """A run_scenario result plus what was seen on the two hosts while it flew."""

    def __init__(self, result, log_dir):
        self.result = result
        self.log_dir = log_dir
        self.sockets = {}          # host name -> [(address, port)] while flying
        self.shm = {}              # host name -> Fast DDS /dev/shm files mapped
        self.packets = None        # (received, sent) by the simulation host's lan0
        self.wall = None


def fly(scenario, bag_dir, realtime=False, lan=None, late_controller=False):
    """swqa-run's flight of ``scenario`` into ``bag_dir``: on this host (``lan`` None),
    or across the two hosts of ``lan``. A Flight."""
    log_dir = bag_dir.parent / f".{bag_dir.name}_logs"
    observed = {}

    def progress(t, total):          # called by the runner while the plant flies
        if lan is not None and not observed:
            for host in lan.hosts:
                observed[host.name] = (host.udp_sockets(), shm_mapped(host.pids()))

    node_process = runner.NodeProcess
    if lan is not None:
        profile = render_profile(lan, bag_dir.parent / f"{bag_dir.name}_fastdds_lan.xml")
        node_process = placed(lan, profile, log_dir, late_controller)
        before = lan.a.link_stats()
    started = time.monotonic()
    result = runner.run_scenario(scenario, bag_dir, realtime=realtime, timeout=120.0,
                                 progress=progress, log_dir=log_dir, say=lambda text: None,
                                 node_process=node_process)
    flight = Flight(result, log_dir)
    flight.wall = time.monotonic() - started
    if lan is not None:
        after = lan.a.link_stats()
        flight.packets = (after["rx"]["packets"] - before["rx"]["packets"],
                          after["tx"]["packets"] - before["tx"]["packets"])
        flight.sockets = {name: s for name, (s, _) in observed.items()}
        flight.shm = {name: m for name, (_, m) in observed.items()}
    return flight


def assert_profile_in_force(flight, lan):
    """The LAN profile, not a fallback, was in force: UDP sockets only on each host's LAN
    address, none on the multicast discovery port, no Fast DDS shared memory; and every
    port a peer sends to is one docs/two-hosts.md tells the firewall to open. Returns the
    listening ports of each host."""
    first, _ = port_range(flight.result.domain)
    firewall = set(UNIQUE_FLOW_PORTS) | {first + 10 + 2 * i + k
                                         for i in range(max_initial_peers()) for k in (0, 1)}
    assert set(flight.sockets) == {h.name for h in lan.hosts}, "nothing observed in flight"
    ports = {}
    for host in lan.hosts:
        sockets = flight.sockets[host.name]
        assert sockets, f"{host.name}: no UDP socket while flying"
        assert {addr for addr, _ in sockets} == {host.address}, (host.name, sockets)
        assert first not in {port for _, port in sockets}, "multicast discovery port bound"
        low = int(host.run("cat", "/proc/sys/net/ipv4/ip_local_port_range").stdout.split()[0])
        listening = {port for _, port in sockets if port < low}   # the others only send
        assert listening <= firewall, (host.name, sorted(listening - firewall))
        assert flight.shm[host.name] == [], (host.name, flight.shm[host.name])
        ports[host.name] = sorted(listening)
    return ports


# -- comparing bags -----------------------------------------------------------------------

def masked_status(data):
    """A ControllerStatus payload with compute_time (wall clock) zeroed, the rest kept
    byte for byte."""
    from swqa_graph.conversions import STATUS_CODEC
    record = STATUS_CODEC.decode(data)
    exact = STATUS_CODEC.encode(record)
    assert data[:len(exact)] == exact, "the codec does not reproduce a recorded status"
    return STATUS_CODEC.encode(record._replace(compute_time=0.0)) + data[len(exact):]


def payloads(bag):
    """topic -> [serialized payload] in log-time order, and the RawBag."""
    raw = read_raw(bag)
    assert raw.recovery is None, raw.recovery
    topics = {}
    for topic, _, data in raw.messages:
        topics.setdefault(topic, []).append(bytes(data))
    return topics, raw


def bag_differences(one_host, two_hosts):
    """Where two bags' payloads differ (empty: bit for bit equal), and how many payload
    bytes were compared."""
    (a, raw_a), (b, raw_b) = payloads(one_host), payloads(two_hosts)
    problems, compared = [], 0
    if a.keys() != b.keys():
        problems.append(f"topics only on one host {sorted(a.keys() - b.keys())}, only on "
                        f"two hosts {sorted(b.keys() - a.keys())}")
    if raw_a.types != raw_b.types:
        problems.append(f"types differ: {raw_a.types} vs {raw_b.types}")
    # The offered QoS the recorder stores: one profile per publisher it knew when it
    # subscribed (how many is a matter of discovery timing); the profiles must be alike.
    offered = {t: [(sorted({repr(sorted(p.items())) for p in raw.qos.get(t, [])}))
                   for raw in (raw_a, raw_b)] for t in raw_a.qos.keys() | raw_b.qos.keys()}
    if any(x != y for x, y in offered.values()):
        problems.append("offered QoS differ: " + ", ".join(
            t for t, (x, y) in sorted(offered.items()) if x != y))
    for topic in sorted(a.keys() & b.keys()):
        x, y = a[topic], b[topic]
        if topic == names.STATUS:
            x, y = [masked_status(d) for d in x], [masked_status(d) for d in y]
        if topic == names.SCENARIO:       # one latched sample per node, in any order
            x, y = sorted(x), sorted(y)
        if len(x) != len(y):
            problems.append(f"{topic}: {len(x)} messages on one host, {len(y)} on two")
            continue
        differ = [i for i, (p, q) in enumerate(zip(x, y)) if p != q]
        if differ:
            problems.append(f"{topic}: {len(differ)} of {len(x)} payloads differ "
                            f"(first: message {differ[0]})")
        compared += sum(len(p) for p in x)
    return problems, compared


# -- the tests ----------------------------------------------------------------------------

def test_lockstep_across_two_hosts_records_the_one_host_bag(lan, tmp_path):
    scenario = load_scenario("S2")
    one = fly(scenario, tmp_path / "one_host")
    assert not one.result.failures, one.result.failures
    two = fly(scenario, tmp_path / "two_hosts", lan=lan, late_controller=True)
    assert not two.result.failures, two.result.failures
    plant = two.result.plant
    assert plant["periods"] == 1000 and plant["late"] == 0 and plant["rejected"] == 0, plant
    params = [(f.log_dir / "scenario_params.yaml").read_text() for f in (one, two)]
    assert params[0] == params[1], "not the same resolved params"

    problems, compared = bag_differences(one.result.bag, two.result.bag)
    assert not problems, problems
    ports = assert_profile_in_force(two, lan)
    received, sent = two.packets
    assert received >= 1001 and sent >= 1001, two.packets   # commands in, states out

    print(f"\ntwo hosts, lock-step: {compared} payload bytes equal to the one-host bag; "
          f"flight {plant['wall_time']:.2f} s, RTF {plant['realtime_factor']:.2f} (one host "
          f"{one.result.plant['wall_time']:.2f} s, RTF "
          f"{one.result.plant['realtime_factor']:.2f}); lan0 packets in/out "
          f"{received}/{sent}; listening ports (domain {two.result.domain}) simulation host "
          f"{ports[lan.a.name]}, controller host {ports[lan.b.name]}; wall {one.wall:.1f} s + "
          f"{two.wall:.1f} s")


def test_realtime_across_two_hosts_is_paced(lan, tmp_path):
    flight = fly(load_scenario("S2"), tmp_path / "realtime", realtime=True, lan=lan)
    plant = flight.result.plant
    assert plant is not None, flight.result.failures
    assert plant["periods"] == 1000 and plant["wall_time"] >= 4.9, plant
    assert 0.0045 <= plant["period_p50"] <= 0.0055, plant
    assert plant["foreign"] == 0 and not plant["foreign_publishers"], plant
    assert_profile_in_force(flight, lan)
    print(f"\ntwo hosts, real time: period p50 {plant['period_p50'] * 1e3:.3f} ms, p99 "
          f"{plant['period_p99'] * 1e3:.3f} ms, max {plant['period_max'] * 1e3:.3f} ms; "
          f"late {plant['late']}, rejected {plant['rejected']}; lan0 packets in/out "
          f"{flight.packets}; "
          f"verdict {flight.result.failures or 'OK'}; wall {flight.wall:.1f} s")


def test_discovery_across_two_hosts_is_timed(lan, domain, tmp_path):
    """A participant that joins a running one on the other host (a controller started by
    hand after the simulation host) matches it and gets its latched sample within
    DISCOVERY_BOUND; the times are printed."""
    from swqa_graph.processes import ros_env
    profile = render_profile(lan, tmp_path / "fastdds_lan.xml")
    env = lan_env(ros_env(domain), profile)
    publisher = NodeProcess("probe_publisher", None, None, env=env, log_dir=tmp_path,
                            argv=lan.a.argv([sys.executable, "-c", _PROBE_PUBLISHER]))
    joins = []
    try:
        end = time.monotonic() + 30
        while "probe publisher up" not in publisher.output():
            assert publisher.poll() is None and time.monotonic() < end, publisher.output()
            time.sleep(0.02)
        for _ in range(LATE_JOINS):
            proc = subprocess.run(lan.b.argv([sys.executable, "-c", _PROBE_SUBSCRIBER]),
                                  env=env, capture_output=True, text=True, timeout=60)
            assert proc.returncode == 0, proc.stderr[-2000:]
            joins.append(json.loads(proc.stdout.strip().splitlines()[-1]))
    finally:
        assert publisher.stop(10.0) == 0, publisher.output()[-2000:]
    data = sorted(j["data"] for j in joins if j["data"] is not None)
    print(f"\nlate joins across the two hosts: sample after "
          + ", ".join(f"{t * 1e3:.0f}" for t in data) + " ms (matched after "
          + ", ".join(f"{j['matched'] * 1e3:.0f}" for j in joins if j["matched"]) + " ms)")
    assert len(data) == LATE_JOINS, joins
    assert data[-1] <= DISCOVERY_BOUND, joins


def test_leftovers_of_a_killed_run_are_removed():
    """A namespace of the prefix whose creator is dead, with a process still inside, is
    removed (the process killed) before new ones are made; a live creator's is kept."""
    reason = netns.unavailable_reason()
    if reason:
        pytest.skip(f"network namespaces unavailable: {reason}")
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = f"{netns.PREFIX}_{dead.pid}_0_a"
    live = f"{netns.PREFIX}_{os.getpid()}_live_a"        # its creator (we) is alive
    inside = None
    try:
        for name in (stale, live):
            proc = subprocess.run(["ip", "netns", "add", name], capture_output=True, text=True)
            if proc.returncode != 0:
                pytest.skip(f"network namespaces cannot be created here: {proc.stderr.strip()}")
        inside = subprocess.Popen(["ip", "netns", "exec", stale, "sleep", "60"])
        end = time.monotonic() + 5
        while inside.pid not in netns.namespace_pids(stale) and time.monotonic() < end:
            time.sleep(0.02)
        assert netns.namespace_pids(stale) == [inside.pid]
        with netns.two_hosts() as hosts:
            assert stale not in netns.namespaces() and live in netns.namespaces()
            assert {h.name for h in hosts.hosts} <= set(netns.namespaces())
        assert inside.wait(5) == -9
    finally:
        for name in (stale, live):
            netns.remove_namespace(name)
        if inside is not None and inside.poll() is None:
            inside.kill()
            inside.wait()
    assert stale not in netns.namespaces() and live not in netns.namespaces()


def test_lan_config_files():
    """config/lan/fastdds_lan.xml keeps config/fastdds.xml's writer and reader profiles
    (only one file is loaded: on the LAN it replaces the default), and lan.env selects
    it with discovery left to the profile."""
    def profiles(path):
        root = ET.parse(path).getroot()
        return {el.get("profile_name"): ET.tostring(el) for tag in ("publisher", "subscriber")
                for el in root.findall(f"p:{tag}", XMLNS)}

    assert profiles(PROFILE) == profiles(ROOT / "config" / "fastdds.xml") != {}
    settings = read_env_file(ENV_FILE)
    assert set(settings) == ENV_KEYS
    assert settings["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SYSTEM_DEFAULT"
    assert settings["FASTRTPS_DEFAULT_PROFILES_FILE"] == "config/lan/fastdds_lan.xml"
