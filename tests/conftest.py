"""Shared fixtures: core objects of the paper's scenarios, and a ROS graph harness that
starts the real node processes on a ROS_DOMAIN_ID of the test's own."""

import os
import re
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def s1():
    from swqa_core.scenario import load_scenario
    return load_scenario("S1")


@pytest.fixture(scope="session")
def paper_path(s1):
    return s1.reference_path()


@pytest.fixture(scope="session")
def model(s1):
    return s1.model()


@pytest.fixture(scope="session")
def example_campaigns(tmp_path_factory):
    """The shipped campaigns, flown once: {name: (result directory, wall time [s])}."""
    from swqa_core.campaign.examples import run_examples
    return run_examples(tmp_path_factory.mktemp("examples"))


def _shm_files():
    """Fast DDS participant segments (fastrtps_<16 hex>, with their _el lock files). The
    port segments (fastrtps_port<N>, sem.fastrtps_port<N>_mutex) are left out: Fast DDS
    keeps and reuses them after clean exits too, so they are no sign of a lost process."""
    return {p.name for p in Path("/dev/shm").glob("fastrtps_*")
            if re.fullmatch(r"fastrtps_[0-9a-f]{16}(_el)?", p.name)}


def _mapped_shm():
    """Fast DDS shared-memory files some live process still maps (in use, not stale)."""
    used = set()
    for maps in Path("/proc").glob("[0-9]*/maps"):
        try:
            text = maps.read_text()
        except OSError:
            continue
        used.update(_base(line.rsplit("/", 1)[-1]) for line in text.splitlines()
                    if "/dev/shm/" in line)
    return used


def _base(name):
    """The segment a Fast DDS file belongs to: fastrtps_X for fastrtps_X_el, sem.fastrtps_X_mutex."""
    return name.removeprefix("sem.").removesuffix("_mutex").removesuffix("_el")


def _stale(before, deadline=5.0):
    """Fast DDS segments created since ``before`` that no live process maps. A process that
    just exited may still be removing its segments: poll until none is left or the
    deadline passes."""
    end = time.monotonic() + deadline
    while True:
        mapped = _mapped_shm()
        left = {f for f in _shm_files() - before if _base(f) not in mapped}
        if not left or time.monotonic() > end:
            return left
        time.sleep(0.05)


# Also the tools' own processes (swqa-run, swqa-replay-check) must leave no stale Fast DDS
# segment: checked once for the whole run, by the process that runs no test itself when
# pytest-xdist runs the tests in workers (a worker that finished first would otherwise see
# the segments of a process the other worker's test has just killed and not yet cleaned).
_SHM_BEFORE = pytest.StashKey[set]()


def _runs_the_session_check(config):
    return not hasattr(config, "workerinput")        # not an xdist worker


def pytest_sessionstart(session):
    if _runs_the_session_check(session.config):
        session.config.stash[_SHM_BEFORE] = _shm_files()


def pytest_sessionfinish(session, exitstatus):
    if not _runs_the_session_check(session.config) or _SHM_BEFORE not in session.config.stash:
        return
    left = _stale(session.config.stash[_SHM_BEFORE])
    if left:
        session.config.get_terminal_writer().line(
            f"\nFAILED: stale Fast DDS shared memory after the session: {sorted(left)[:5]}",
            red=True)
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


@pytest.fixture
def domain():
    """A ROS_DOMAIN_ID leased for the test: no run of ours holds it and no DDS participant
    of anyone else is on it (swqa_graph.domains); the test must leave it as clean."""
    from swqa_graph.domains import domain_lease, participant_ports
    with domain_lease() as leased:
        yield leased
        end = time.monotonic() + 10.0
        while participant_ports(leased) and time.monotonic() < end:
            time.sleep(0.05)
        assert not participant_ports(leased), f"participants left on domain {leased}"


@pytest.fixture
def graph(domain, tmp_path, monkeypatch):
    """Start node processes; every one is stopped (SIGINT) at the end of the test and
    the test fails if a Fast DDS shared-memory file of ours is left behind. The test
    process itself (the probe) joins the domain explicitly; ROS_DOMAIN_ID is not put in
    its environment, so tools it starts lease domains of their own."""
    from swqa_graph.processes import NodeProcess, clean_shared_memory, ros_env, stop_together
    env = ros_env(domain)
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    monkeypatch.delenv("ROS_DOMAIN_ID", raising=False)
    before = _shm_files()

    class Graph:
        def __init__(self):
            self.nodes = []
            self.env = env
            self.domain = domain
            self.log_dir = tmp_path / "logs"
            self.killed = False

        def start(self, label, package, exe, *ros_args):
            node = NodeProcess(label, package, exe, list(ros_args), env, self.log_dir)
            self.nodes.append(node)
            return node

        def run(self, label, *argv):
            """Any command on the test's domain (its environment), stopped at the end."""
            node = NodeProcess(label, None, None, env=env, log_dir=self.log_dir, argv=argv)
            self.nodes.append(node)
            return node

        def stop_all(self):
            """Every node at once (a node left waiting for a killed reader's
            acknowledgements then costs the test its wait once, not once per node)."""
            if -9 in stop_together(list(reversed(self.nodes)), 10.0):
                self.killed = True

    harness = Graph()
    yield harness
    harness.stop_all()
    if harness.killed:
        clean_shared_memory()
    left = _stale(before)
    if not harness.killed:
        assert not left, (f"stale Fast DDS shared memory left behind: {sorted(left)[:5]}; "
                          f"exit codes {[n.poll() for n in harness.nodes]}")


@pytest.fixture
def probe(graph):
    """An rclpy node in the test process, on the test's domain (after `graph` set it)."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    rclpy.init(domain_id=graph.domain)
    node = Node("test_probe")
    executor = SingleThreadedExecutor()
    executor.add_node(node)

    def spin_until(predicate, timeout):
        """Spin until ``predicate()`` holds or ``timeout`` [s] passes; its last value."""
        end = time.monotonic() + timeout
        while not predicate() and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.02)
        return predicate()

    node.spin_until = spin_until
    yield node
    node.destroy_node()
    rclpy.try_shutdown()
