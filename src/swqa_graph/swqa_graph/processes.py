"""Start and stop the graph's node processes (ROS-free: no rclpy import).

Every process gets ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` and a ROS_DOMAIN_ID of its
run's own, taken with an exclusive lock file so that parallel runs on one machine never
share a domain. Executables are found the way ``ros2 run`` finds them:
``get_package_prefix(pkg)/lib/pkg/exe``.
"""

import fcntl
import os
import signal
import subprocess
from contextlib import contextmanager
from pathlib import Path

__all__ = ["domain_lease", "ros_env", "executable", "NodeProcess", "clean_shared_memory"]

_LOCK_DIR = Path(os.environ.get("SWQA_DOMAIN_LOCK_DIR", "/tmp/swqa_sil_domains"))
_DOMAINS = range(11, 101)


@contextmanager
def domain_lease():
    """Yield a ROS_DOMAIN_ID no other live run holds; released on exit."""
    _LOCK_DIR.mkdir(parents=True, exist_ok=True)
    start = os.getpid() % len(_DOMAINS)
    for i in range(len(_DOMAINS)):
        domain = _DOMAINS[(start + i) % len(_DOMAINS)]
        handle = open(_LOCK_DIR / f"domain_{domain}.lock", "w")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        try:
            yield domain
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
            handle.close()
        return
    raise RuntimeError(f"no free ROS_DOMAIN_ID in {_DOMAINS.start}..{_DOMAINS.stop - 1}")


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


def project_dds_profile():
    """Path of the project's Fast DDS profile file config/fastdds.xml, or None."""
    try:
        from swqa_core.config_paths import config_dir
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
    None runs ``name`` as a path."""

    def __init__(self, label, package, name, ros_args=(), env=None, log_dir=None):
        self.label = label
        program = executable(package, name) if package is not None else Path(name)
        self.cmd = [str(program), "--ros-args", *ros_args]
        log_dir = Path(log_dir or ".")
        log_dir.mkdir(parents=True, exist_ok=True)
        self.log_path = log_dir / f"{label}.log"
        self._log = open(self.log_path, "w")
        self.proc = subprocess.Popen(self.cmd, env=env, stdout=self._log,
                                     stderr=subprocess.STDOUT, start_new_session=True)

    @property
    def pid(self):
        return self.proc.pid

    def poll(self):
        return self.proc.poll()

    def wait(self, timeout=None):
        return self.proc.wait(timeout)

    def send(self, sig):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)

    def stop(self, timeout=10.0):
        """SIGINT, then SIGTERM, then SIGKILL; return the exit code."""
        for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 3.0),
                          (signal.SIGKILL, 3.0)):
            if self.proc.poll() is not None:
                break
            self.send(sig)
            try:
                self.proc.wait(wait)
            except subprocess.TimeoutExpired:
                continue
        self._log.close()
        return self.proc.returncode

    def output(self):
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors="replace")


def clean_shared_memory():
    """Remove Fast DDS shared-memory files that a SIGKILLed participant left behind."""
    fastdds = Path(os.environ.get("VIRTUAL_ENV", "")) / "bin" / "fastdds"
    if fastdds.exists():
        subprocess.run([str(fastdds), "shm", "clean"], capture_output=True, timeout=30)
