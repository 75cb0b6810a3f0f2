"""Start and stop the graph's node processes (ROS-free: no rclpy import).

Every process gets ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` and a ROS_DOMAIN_ID of its
run's own (swqa_graph.domains). Executables are found the way ``ros2 run`` finds them:
``get_package_prefix(pkg)/lib/pkg/exe``.
"""

import os
import signal
import subprocess
import time
from pathlib import Path

from swqa_graph.domains import domain_lease  # noqa: F401  (re-exported for the tools)
from swqa_graph.reports import read_report

__all__ = ["domain_lease", "ros_env", "executable", "resolve_executable", "NodeProcess",
           "stop_together", "clean_shared_memory", "proc_stat", "process_age", "REPORTING"]

# The executables that take a ``report`` parameter (swqa_graph.reports): a NodeProcess of
# one of them is given a report file in its log folder.
REPORTING = frozenset({("swqa_plant", "plant_node"), ("swqa_bag", "recorder"),
                       ("swqa_bag", "player"), ("swqa_link", "link_relay")})


def ros_env(domain, base=None):
    """A copy of ``base`` (default os.environ) for a node of the run on ``domain``."""
    env = dict(os.environ if base is None else base)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["ROS_DOMAIN_ID"] = str(domain)
    env.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    profile = project_dds_profile()
    if profile:
        env.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", profile)
    env["PYTHONUNBUFFERED"] = "1"
    return env


def proc_stat(path="/proc/self/stat"):
    """The fields of a /proc ``stat`` file after the command name, as strings: [0] the
    state, [11] utime and [12] stime [clock ticks], [19] starttime [clock ticks since
    boot] (proc(5)'s fields 3, 14, 15 and 22)."""
    with open(path) as stat:
        return stat.read().rsplit(")", 1)[1].split()


def process_age():
    """Seconds since this process was started (its exec; 10 ms resolution): what a node's
    start-up cost, interpreter and imports included."""
    started = int(proc_stat()[19]) / os.sysconf("SC_CLK_TCK")
    return time.clock_gettime(time.CLOCK_BOOTTIME) - started


def project_dds_profile():
    """Path of the project's Fast DDS profile file config/fastdds.xml, or None."""
    try:
        from swqa_core.scenario.config_paths import config_dir
        path = config_dir() / "fastdds.xml"
    except FileNotFoundError:
        return None
    return str(path) if path.is_file() else None


def executable(package, name):
    """Path of ``name`` installed by ``package``, as ``ros2 run package name`` finds it."""
    from ament_index_python.packages import get_package_prefix
    path = Path(get_package_prefix(package)) / "lib" / package / name
    if not os.access(path, os.X_OK):
        raise FileNotFoundError(f"{package}/{name}: no executable at {path}")
    return path


def resolve_executable(spec):
    """``package:executable`` (found as ``ros2 run`` finds it) or a path to an executable
    file; the path of the executable. FileNotFoundError when there is none."""
    if ":" in spec and "/" not in spec.split(":", 1)[0]:
        return executable(*spec.split(":", 1))
    path = Path(spec)
    if not (path.is_file() and os.access(path, os.X_OK)):
        raise FileNotFoundError(f"{spec}: neither package:executable nor an executable file")
    return path.resolve()


class NodeProcess:
    """One node process with its output captured in ``log_dir/<label>.log``; ``package``
    None runs ``name`` as a path. ``argv`` instead runs that command line as it is (a
    script of a test, say). A node of REPORTING writes its report to
    ``log_dir/<label>.report.json`` (``report()`` reads it)."""

    def __init__(self, label, package, name, ros_args=(), env=None, log_dir=None, argv=None):
        self.label = label
        log_dir = Path(log_dir or ".")
        log_dir.mkdir(parents=True, exist_ok=True)
        if argv is not None:
            self.cmd = [str(a) for a in argv]
        else:
            program = executable(package, name) if package is not None else Path(name)
            ros_args = list(ros_args)
            if (package, name) in REPORTING and _report_arg(ros_args) is None:
                ros_args += ["-p", f"report:={log_dir / f'{label}.report.json'}"]
            self.cmd = [str(program), "--ros-args", *ros_args]
        self.report_path = _report_arg(self.cmd)
        if self.report_path is not None:
            self.report_path.unlink(missing_ok=True)
        self.log_path = log_dir / f"{label}.log"
        self._log = open(self.log_path, "w")
        self.proc = subprocess.Popen(self.cmd, env=env, stdout=self._log,
                                     stderr=subprocess.STDOUT, start_new_session=True)

    def poll(self):
        return self.proc.poll()

    def wait(self, timeout=None):
        return self.proc.wait(timeout)

    def send(self, sig):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)

    def stop(self, timeout=10.0):
        """SIGINT, then SIGTERM, then SIGKILL; return the exit code."""
        return stop_together([self], timeout)[0]

    def output(self):
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors="replace")

    def report(self):
        """The report the node wrote when it ended (a dict), or None (none yet, or a node
        that writes none)."""
        return read_report(self.report_path) if self.report_path is not None else None

    def tail(self, size=4096):
        """The last ``size`` bytes of the output (cheap to poll)."""
        with open(self.log_path, "rb") as log:
            log.seek(0, os.SEEK_END)
            log.seek(max(log.tell() - size, 0))
            return log.read().decode(errors="replace")


def _report_arg(args):
    """The path of a ``report:=PATH`` parameter among ``args``, or None."""
    for arg in args:
        if str(arg).startswith("report:="):
            return Path(str(arg)[len("report:="):])
    return None


def stop_together(nodes, timeout=10.0):
    """Stop ``nodes`` at once: SIGINT to all, then SIGTERM, then SIGKILL to those still
    running after ``timeout`` (then 3 s); return their exit codes, in order. Nodes that
    stop independently of each other stop in the time of the slowest, not of the sum."""
    for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 3.0), (signal.SIGKILL, 3.0)):
        running = [n for n in nodes if n.proc.poll() is None]
        if not running:
            break
        for node in running:
            node.send(sig)
        deadline = time.monotonic() + wait
        for node in running:
            try:
                node.proc.wait(max(deadline - time.monotonic(), 0.0))
            except subprocess.TimeoutExpired:
                continue
    for node in nodes:
        node._log.close()
    return [n.proc.returncode for n in nodes]


def clean_shared_memory():
    """Remove Fast DDS shared-memory files that a SIGKILLed participant left behind."""
    fastdds = Path(os.environ.get("VIRTUAL_ENV", "")) / "bin" / "fastdds"
    if fastdds.exists():
        subprocess.run([str(fastdds), "shm", "clean"], capture_output=True, timeout=30)
