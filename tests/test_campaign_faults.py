"""swqa-campaign under faults, with real processes: a Dask scheduler and workers started
here from the venv's bin/ (one scheduler per test), workers (Dask's and --workers') killed,
Ctrl-C sent to the campaign's process group. Each fault must give one line on stderr and a non-zero exit,
never a traceback or a hang, and a rerun must resume. Every wait polls with a deadline;
every process started here is stopped at the end of its test."""

import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest
import yaml

from process_helpers import survivors
from swqa_core.campaign.results import CampaignDirectory

BIN = Path(sys.executable).parent
# 40 flights of 1 s in 20 chunks of 2: long enough to be interrupted between chunks.
SMALL = {"name": "small", "base": "S2", "overrides": {"simulation.duration": 1.0},
         "flights": 40, "seed": 5, "chunk": 2,
         # path.t_N drawn per flight: each flight designs its own path and gain (a few
         # tenths of a second), so that work is left when a test kills a worker after
         # the first chunk (the compiled flights alone would all be done by then)
         "vary": {"aircraft.mass": {"uniform": [-0.1, 0.1], "relative": True},
                  "disturbance.amplitude": {"uniform": [-0.5, 0.5], "relative": True},
                  "path.t_N": {"uniform": [-0.05, 0.05], "relative": True}}}
CHUNKS = 20
TIMEOUT = "3"           # --dask-timeout [s] of these tests
HANG = 240.0            # [s] a command that has not ended by then hangs


def _until(predicate, seconds, what):
    """Poll ``predicate`` every 50 ms until it is true; fail naming ``what`` after
    ``seconds``."""
    deadline = time.monotonic() + seconds
    while not predicate():
        assert time.monotonic() < deadline, f"{what}: not within {seconds:g} s"
        time.sleep(0.05)


def _rows(out):
    """{column: list} of the table of result directory ``out``, NaN as None (to compare)."""
    return {k: [None if isinstance(v, float) and math.isnan(v) else v for v in column]
            for k, column in CampaignDirectory(out).table().to_pydict().items()}


def _one_line(err):
    """The only line of ``err`` (a command's stderr), checked to be one, no traceback."""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


class Processes:
    """Processes started by a test, each in its own session, stopped (their whole process
    group: a nanny and its worker) by ``stop`` or at the end of the test."""

    def __init__(self, tmp_path):
        self.tmp_path, self.started = tmp_path, []

    def start(self, args, env=None, log=None):
        out = open(self.tmp_path / f"{log or Path(args[0]).name}-{len(self.started)}.log", "w")
        proc = subprocess.Popen(args, env=env, cwd=self.tmp_path, stdout=out,
                                stderr=subprocess.STDOUT, start_new_session=True)
        out.close()
        self.started.append(proc)
        return proc

    @staticmethod
    def stop(proc, sig=signal.SIGTERM):
        if proc.poll() is None:
            try:
                os.killpg(proc.pid, sig)
            except ProcessLookupError:
                return
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=20)

    def stop_all(self):
        for proc in reversed(self.started):
            self.stop(proc)


@pytest.fixture
def processes(tmp_path):
    procs = Processes(tmp_path)
    try:
        yield procs
    finally:
        procs.stop_all()


@pytest.fixture(scope="module")
def spec_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("faults") / "small.yaml"
    path.write_text(yaml.safe_dump(SMALL))
    return path


@pytest.fixture(scope="module")
def whole(spec_file, tmp_path_factory):
    """SMALL's table flown in-process, without faults."""
    from swqa_core.campaign.parallel import run_campaign
    from swqa_core.campaign.spec import load_campaign
    out = run_campaign(load_campaign(spec_file), tmp_path_factory.mktemp("whole") / "d",
                       progress=False)
    return _rows(out.path)


def scheduler(processes, env=None):
    """Start ``dask scheduler`` on 127.0.0.1 (any free port); returns its address."""
    file = processes.tmp_path / f"scheduler-{uuid.uuid4().hex}.json"
    proc = processes.start([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port",
                            "0", "--dashboard-address", "127.0.0.1:0", "--no-dashboard",
                            "--scheduler-file", str(file)], env=env, log="scheduler")
    _until(lambda: file.is_file() and file.stat().st_size > 0 or proc.poll() is not None,
           60, "the scheduler's address file")
    assert proc.poll() is None, "the scheduler exited"
    return json.loads(file.read_text())["address"]


def worker(processes, address, env=None, nanny=True):
    """Start ``dask worker`` (one thread) for the scheduler at ``address``."""
    return processes.start([str(BIN / "dask"), "worker", address, "--nthreads", "1",
                            "--host", "127.0.0.1", "--no-dashboard", "--death-timeout", "60",
                            *([] if nanny else ["--no-nanny"])], env=env, log="worker")


def worker_pids(address, count):
    """{worker address: pid} once ``count`` workers are on the scheduler."""
    from distributed import Client
    with Client(address, timeout=30) as client:
        client.wait_for_workers(count, timeout=120)
        return client.run(os.getpid)


def campaign(spec_file, out, *args, env=None):
    """swqa-campaign SPEC --out OUT --quiet --no-report ARGS, in its own session."""
    return subprocess.Popen([str(BIN / "python"), "-m", "swqa_core.campaign.cli", str(spec_file),
                             "--out", str(out), "--quiet", "--no-report", *args], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)


def chunks_on_disk(out):
    return len(list((Path(out) / "chunks").glob("*.parquet")))


def without_swqa(environ):
    """``environ`` whose PYTHONPATH holds no swqa_core (a worker without the package)."""
    path = [p for p in environ.get("PYTHONPATH", "").split(os.pathsep)
            if p and not (Path(p) / "swqa_core").exists()]
    return dict(environ, PYTHONPATH=os.pathsep.join(path))


# -- the scheduler and its workers, before anything is submitted -----------------------
def test_an_unreachable_scheduler_fails_in_one_line(spec_file, tmp_path):
    with socket.socket() as s:                  # a port nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = campaign(spec_file, tmp_path / "d", "--dask", f"tcp://127.0.0.1:{port}",
                    "--dask-timeout", "2")
    _, err = proc.communicate(timeout=HANG)
    assert proc.returncode == 1
    assert _one_line(err) == (f"swqa-campaign: cannot reach the Dask scheduler at "
                              f"tcp://127.0.0.1:{port} within 2 s (--dask-timeout)")


def test_a_scheduler_without_workers_fails_in_one_line(spec_file, tmp_path, processes):
    address = scheduler(processes)
    proc = campaign(spec_file, tmp_path / "d", "--dask", address, "--dask-timeout", TIMEOUT)
    _, err = proc.communicate(timeout=HANG)
    assert proc.returncode == 1
    assert _one_line(err).startswith(f"swqa-campaign: the Dask scheduler at {address} has "
                                     f"no workers (waited 3 s, --dask-timeout)")


def test_a_worker_without_the_package_is_found_before_submitting(spec_file, tmp_path,
                                                                 processes):
    address = scheduler(processes)
    worker(processes, address, env=without_swqa(os.environ))
    (name, _), = worker_pids(address, 1).items()
    proc = campaign(spec_file, tmp_path / "d", "--dask", address, "--dask-timeout", TIMEOUT)
    _, err = proc.communicate(timeout=HANG)
    assert proc.returncode == 1
    line = _one_line(err)
    assert line.startswith(f"swqa-campaign: Dask worker {name} cannot import swqa_core "
                           f"(ModuleNotFoundError: No module named 'swqa_core'); this driver "
                           f"runs "), line
    assert line.endswith("every worker needs this package at this version (nothing was "
                         "submitted)")
    assert chunks_on_disk(tmp_path / "d") == 0


def test_a_worker_of_another_version_is_found_before_submitting(spec_file, tmp_path,
                                                                processes):
    fake = tmp_path / "fake" / "swqa_core"           # a swqa_core that says another version
    (fake / "campaign").mkdir(parents=True)
    (fake / "__init__.py").write_text("")
    (fake / "campaign" / "__init__.py").write_text("")
    (fake / "campaign" / "parallel.py").write_text(
        "def worker_version():\n    return '0.0.1+another'\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(fake.parent),
                                                       os.environ.get("PYTHONPATH", "")]))
    address = scheduler(processes)
    worker(processes, address)
    worker(processes, address, env=env)
    pids = worker_pids(address, 2)
    proc = campaign(spec_file, tmp_path / "d", "--dask", address, "--dask-timeout", TIMEOUT)
    _, err = proc.communicate(timeout=HANG)
    assert proc.returncode == 1
    line = _one_line(err)
    assert " runs swqa_core 0.0.1+another; this driver runs " in line, line
    assert line.split()[3] in pids                   # "... Dask worker ADDRESS runs ..."
    assert chunks_on_disk(tmp_path / "d") == 0


# -- workers lost while flying ---------------------------------------------------------
def test_a_killed_worker_fails_in_one_line_and_a_rerun_resumes(spec_file, tmp_path,
                                                               processes, whole):
    # allowed-failures 0: the first death of a worker flying a chunk is a KilledWorker
    env = dict(os.environ, DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES="0")
    address = scheduler(processes, env=env)
    worker(processes, address)
    (_, pid), = worker_pids(address, 1).items()
    out = tmp_path / "d"
    proc = campaign(spec_file, out, "--dask", address, "--dask-timeout", TIMEOUT)
    _until(lambda: chunks_on_disk(out) >= 1 or proc.poll() is not None, 180, "a chunk")
    assert proc.poll() is None, "the campaign ended before its worker could be killed"
    os.kill(pid, signal.SIGKILL)                     # the worker process, not its nanny
    _, err = proc.communicate(timeout=HANG)
    assert proc.returncode == 1
    line = _one_line(err)
    done = chunks_on_disk(out)
    assert " died 1 time (KilledWorker; the last was tcp://127.0.0.1:" in line, line
    assert line.endswith(f"; {done} of {CHUNKS} chunks are on disk: run the same command "
                         f"again to resume")
    assert 1 <= done < CHUNKS
    worker_pids(address, 1)                          # the nanny's new worker
    again = campaign(spec_file, out, "--dask", address, "--dask-timeout", TIMEOUT)
    _, err = again.communicate(timeout=HANG)
    assert again.returncode == 0, err
    assert _rows(out) == whole


def _after_chunks(proc, out, chunks, act, what):
    """Once ``chunks`` chunks of the campaign ``proc`` are on disk in ``out``, call
    ``act`` (a fault) and return the campaign's stderr when it ended; the campaign's
    process group is killed if it outlives the test."""
    try:
        _until(lambda: chunks_on_disk(out) >= chunks or proc.poll() is not None, 180,
               f"{chunks} chunks")
        assert proc.poll() is None, f"the campaign ended before {what}"
        act()
        return proc.communicate(timeout=HANG)[1]
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def pool_workers(pid):
    """The pids of the WorkerPool processes of process ``pid`` (its children started by
    multiprocessing's spawn; not its resource tracker)."""
    children = Path(f"/proc/{pid}/task/{pid}/children").read_text().split()
    found = []
    for child in children:
        try:
            argv = Path(f"/proc/{child}/cmdline").read_bytes().split(b"\0")
        except FileNotFoundError:
            continue
        if any(b"spawn_main" in a for a in argv):
            found.append(int(child))
    return found


def test_a_killed_worker_process_fails_in_one_line_and_a_rerun_resumes(spec_file, tmp_path,
                                                                       whole):
    out = tmp_path / "d"
    proc = campaign(spec_file, out, "--workers", "2")
    victims = []

    def kill_a_worker():
        victims.append(pool_workers(proc.pid)[0])
        os.kill(victims[0], signal.SIGKILL)

    err = _after_chunks(proc, out, 1, kill_a_worker, "a worker could be killed")
    victim, = victims
    assert proc.returncode == 1
    line = _one_line(err)
    done = chunks_on_disk(out)
    assert line.startswith(f"swqa-campaign: worker process {victim} died (killed by "
                           f"SIGKILL) while flights "), line
    assert line.endswith(f"; {done} of {CHUNKS} chunks are on disk: run the same command "
                         f"again to resume")
    assert 1 <= done < CHUNKS
    again = campaign(spec_file, out, "--workers", "2")
    _, err = again.communicate(timeout=HANG)
    assert again.returncode == 0, err
    assert _rows(out) == whole


def test_no_workers_left_fails_after_the_timeout_and_a_rerun_resumes(spec_file, tmp_path,
                                                                     processes, whole):
    address = scheduler(processes)
    lone = worker(processes, address, nanny=False)
    worker_pids(address, 1)
    out = tmp_path / "d"
    proc = campaign(spec_file, out, "--dask", address, "--dask-timeout", TIMEOUT)
    _until(lambda: chunks_on_disk(out) >= 1 or proc.poll() is not None, 180, "a chunk")
    assert proc.poll() is None, "the campaign ended before its worker could be killed"
    processes.stop(lone, signal.SIGKILL)
    _, err = proc.communicate(timeout=HANG)
    assert proc.returncode == 1
    done = chunks_on_disk(out)
    assert _one_line(err) == (f"swqa-campaign: no Dask workers left on the Dask scheduler at "
                              f"{address} for 3 s (--dask-timeout); {done} of {CHUNKS} chunks "
                              f"are on disk: run the same command again to resume (with "
                              f"workers)")
    kept = {f: f.stat().st_mtime_ns for f in (out / "chunks").glob("*.parquet")}
    worker(processes, address)
    worker_pids(address, 1)
    again = campaign(spec_file, out, "--dask", address, "--dask-timeout", TIMEOUT,
                     "--chunk", "3")                 # another chunk size: accepted
    _, err = again.communicate(timeout=HANG)
    assert again.returncode == 0, err
    assert all(f.stat().st_mtime_ns == t for f, t in kept.items())
    assert _rows(out) == whole


# -- Ctrl-C ----------------------------------------------------------------------------


@pytest.mark.parametrize("how", [(), ("--workers", "2")], ids=["in-process", "workers"])
def test_ctrl_c_stops_with_the_count_and_a_rerun_resumes(spec_file, tmp_path, whole, how):
    token = f"SWQA_TEST_{uuid.uuid4().hex}"
    env = dict(os.environ, SWQA_TEST_TOKEN=token)
    out = tmp_path / "d"
    proc = campaign(spec_file, out, *how, env=env)
    # SIGINT to the group, as a terminal's Ctrl-C
    err = _after_chunks(proc, out, 2, lambda: os.killpg(proc.pid, signal.SIGINT), "Ctrl-C")
    assert proc.returncode == 130
    done = chunks_on_disk(out)
    assert _one_line(err) == (f"swqa-campaign: stopped after {done} of {CHUNKS} chunks; run "
                              f"the same command again to resume")
    assert 2 <= done < CHUNKS
    _until(lambda: not survivors(token), 30, "the end of every process of the campaign")
    again = campaign(spec_file, out, *how)
    _, err = again.communicate(timeout=HANG)
    assert again.returncode == 0, err
    assert _rows(out) == whole


# -- bad result directories ------------------------------------------------------------
def test_out_at_a_file_or_beneath_one_gives_one_line(spec_file, tmp_path):
    file = tmp_path / "a_file"
    file.write_text("not a directory\n")
    for out, message in ((file, f"{file} is a file, not a result directory"),
                         (file / "d", f"cannot create the result directory {file / 'd'}: "
                                      f"Not a directory")):
        proc = campaign(spec_file, out)
        _, err = proc.communicate(timeout=HANG)
        assert proc.returncode == 2
        assert _one_line(err).startswith(f"swqa-campaign: {message}")
    assert file.read_text() == "not a directory\n"


def test_a_non_empty_directory_without_a_campaign_is_not_written(spec_file, tmp_path):
    (tmp_path / "mine.txt").write_text("keep\n")
    proc = campaign(spec_file, tmp_path)
    _, err = proc.communicate(timeout=HANG)
    assert proc.returncode == 2
    assert _one_line(err) == (f"swqa-campaign: {tmp_path} is not empty and holds no campaign "
                              f"(no campaign.yaml): give a new or empty directory")
    assert [p.name for p in tmp_path.iterdir()] == ["mine.txt"]
