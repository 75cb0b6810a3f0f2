"""swqa-run flies a scenario through the graph; its summary equals the offline metrics;
it runs on a domain of its own, seen by the user, that nobody else is on."""

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from graph_helpers import wait_for_output
from metric_checks import metric_differences
from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.control.lq_bj import control_law
from swqa_core.scenario import load_scenario
from swqa_core.sim.simulate import simulate
from swqa_graph.domains import DOMAINS, domain_lease, participant_ports
from swqa_graph.processes import NodeProcess, executable, ros_env

HERE = Path(__file__).resolve().parent
TICK_TOPICS = ("/swqa/reference", "/swqa/plant/state", "/swqa/plant/measured_state",
               "/swqa/controller/command", "/clock")


def run(tmp_path, *args, env=None):
    out = tmp_path / "summary.json"
    env = dict(os.environ if env is None else env)
    env.pop("ROS_DOMAIN_ID", None)
    proc = subprocess.run([str(executable("swqa_bringup", "swqa-run")), *args,
                           "--bags-dir", str(tmp_path), "--json", str(out)],
                          capture_output=True, text=True, timeout=300, env=env)
    return proc, (json.loads(out.read_text()) if out.exists() else None)


def offline_metrics(scenario):
    return scenario_metrics(simulate(scenario).record, scenario)


@pytest.mark.parametrize("name,sets", [("S1", []), ("S2", []),
                                       ("S2", ["design.aircraft.mass=1.44"])])
def test_runner_summary_equals_offline(tmp_path, name, sets):
    proc, summary = run(tmp_path, name, "--bag", "flight", *sum((["--set", s] for s in sets), []))
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    offline = offline_metrics(load_scenario(name, sets=sets))
    assert summary["metrics"].keys() == offline.keys()
    assert metric_differences(summary["metrics"], offline, 1e-12) == []
    assert summary["metrics"]["outcome"] == "success" and "outcome: success" in proc.stdout
    assert summary["counts"] == {**{t: 1001 for t in TICK_TOPICS},
                                 "/swqa/controller/status": 1001, "/swqa/scenario": 3}
    assert not summary["failures"] and "OK" in proc.stdout
    assert f"ROS_DOMAIN_ID={summary['domain']}" in proc.stdout      # printed at the start
    # The paper's Table II only beside the paper's own flights.
    assert ("paper S1" in proc.stdout) == (name == "S1" and not sets)
    assert ("paper S2" in proc.stdout) == (name == "S2" and not sets)
    assert (tmp_path / "flight" / "metadata.yaml").exists()


def test_runner_flies_the_real_aircraft_of_the_override(tmp_path):
    """--set aircraft.mass changes the plant (and the design, which follows it)."""
    proc, summary = run(tmp_path, "S1", "--bag", "heavy", "--set", "aircraft.mass=1.76")
    assert proc.returncode == 0, proc.stderr[-2000:]
    offline = offline_metrics(load_scenario("S1", sets=["aircraft.mass=1.76"]))
    assert summary["metrics"]["max_thrust_over_weight"] == pytest.approx(
        offline["max_thrust_over_weight"], rel=1e-12)
    assert summary["metrics"]["iae_y"] != pytest.approx(offline_metrics(load_scenario("S1"))["iae_y"])


def test_runner_refuses_a_design_that_fails_its_check(tmp_path):
    """Refused before flying: exit 2, the reason, no node started and no bag."""
    proc, _ = run(tmp_path, "S1", "--bag", "light", "--set", "aircraft.mass=0.9")
    assert proc.returncode == 2
    assert "refused before flying" in proc.stderr
    assert "stability condition (IV.4) fails for k=1" in proc.stderr
    assert not (tmp_path / "light").exists() and "ROS_DOMAIN_ID" not in proc.stdout


def test_runner_exits_with_the_outcome_of_a_fall(tmp_path):
    """The open-loop trim law tumbles and falls in S1: a sound run, exit 8 (fell), the
    broken criteria and where they were crossed in the summary."""
    proc, summary = run(tmp_path, "S1", "--bag", "fall", "--set", "controller.law=trim")
    assert proc.returncode == 8, proc.stdout[-2000:] + proc.stderr[-2000:]
    m = summary["metrics"]
    assert m["outcome"] == "fell" and m["criteria"][0] == "altitude_loss"
    assert not summary["failures"] and "run OK; the flight's outcome: fell" in proc.stdout
    assert f"altitude_loss {m['altitude_loss_margin']:+.3f} m < at " in proc.stdout
    assert "paper" not in proc.stdout.split("== ", 1)[1]           # not a paper flight


@pytest.mark.parametrize("name,sets", [
    ("S2_real", []),
    ("S2", ["controller.law=px4", "simulation.duration=10.0"])])
def test_graph_and_offline_give_the_same_outcome(tmp_path, name, sets):
    """The outcome, every criterion's margin and crossing time, from the bag through the
    graph and offline: equal to 1e-9 (the paper's law on every plant model; a baseline)."""
    proc, summary = run(tmp_path, name, "--bag", "o", *sum((["--set", s] for s in sets), []))
    assert proc.returncode in (0, 6, 7, 8) and not summary["failures"], proc.stderr[-2000:]
    offline = offline_metrics(load_scenario(name, sets=sets))
    judged = {k: v for k, v in offline.items() if k.endswith(("_margin", "_at")) or k in (
        "outcome", "criteria", "time_to_level", "tracking_ok")}
    assert len(judged) >= 16
    assert metric_differences(summary["metrics"], judged, 1e-9) == []


@pytest.mark.parametrize("args,message", [
    (["S1", "--set", "path.t_N=-1"], "path.t_N = -1 (--set path.t_N=-1): must be > 0"),
    (["S1", "--set", "aircraft.masss=1"], "unknown scenario key aircraft.masss"),
    (["S1", "--set", "nonsense"], "expected section.key=value"),
    (["no_such_scenario"], "no scenario 'no_such_scenario'"),
    (["S1", "--controller", "swqa_controller:no_such_node"], "no_such_node"),
])
def test_runner_rejects_bad_arguments(tmp_path, args, message):
    proc, _ = run(tmp_path, *args)
    assert proc.returncode == 2 and message in proc.stderr and "Traceback" not in proc.stderr


def test_realtime_run_is_paced_by_the_wall_clock(tmp_path):
    """Real time: no period begins before its time on the wall clock (start + k periods),
    so the flight lasts at least its 5 s. How late the periods begin depends on the
    machine's load: bench/sil.py measures it, this test does not bound it."""
    proc, summary = run(tmp_path, "S2", "--bag", "rt", "--realtime")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    plant = summary["plant"]
    assert plant["periods"] == 1000 and plant["wall_time"] >= 5.0
    assert plant["schedule_lag_min"] >= 0.0
    assert plant["schedule_lag_p50"] <= plant["schedule_lag_max"]
    assert "late / rejected / foreign commands" in proc.stdout


def test_runner_flies_a_swapped_controller(tmp_path):
    """--controller runs another executable in the controller's place: the open-loop trim
    controller, started through a wrapper script of the user's, flies what the offline
    simulator flies with F = 0 and no filter, and falls."""
    wrapper = tmp_path / "my_controller"
    wrapper.write_text("#!/bin/sh\nexec " + str(executable("swqa_controller", "trim_controller"))
                       + ' "$@"\n')
    os.chmod(wrapper, 0o755)
    proc, summary = run(tmp_path, "S1", "--bag", "open_loop", "--controller", str(wrapper))
    assert proc.returncode == 8 and "outcome: fell" in proc.stdout, proc.stdout[-2000:]
    sc = load_scenario("S1")
    path = sc.reference_path()
    law = control_law(sc.controller_design(path), 1.0 / sc.simulation.control_rate)
    law.gain = np.zeros((2, 6))          # the design with F = 0 (the filter is off in S1)
    offline = scenario_metrics(simulate(sc, path=path, law=law).record, sc)
    assert offline["outcome"] == "fell"
    assert metric_differences(summary["metrics"], offline, 1e-12) == []
    assert summary["plant"]["rejected"] == 0
    assert summary["counts"] == {**{t: 1001 for t in TICK_TOPICS}, "/swqa/scenario": 2}


def test_runner_honours_an_explicit_domain(tmp_path):
    # A domain nobody is on, outside the range runs lease (DOMAINS: 11-100), so that no
    # run of another test (pytest-xdist runs two files at once) takes it meanwhile.
    assert max(DOMAINS) < 101
    free = next(d for d in range(101, 233) if not participant_ports(d))
    proc, summary = run(tmp_path, "S1", "--bag", "mine", "--domain", str(free))
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert summary["domain"] == free and f"ROS_DOMAIN_ID={free}" in proc.stdout
    env = dict(os.environ, ROS_DOMAIN_ID=str(free))
    proc = subprocess.run([str(executable("swqa_bringup", "swqa-run")), "S1", "--bag", "env",
                           "--bags-dir", str(tmp_path)], capture_output=True, text=True,
                          timeout=300, env=env)
    assert proc.returncode == 0 and f"ROS_DOMAIN_ID={free}" in proc.stdout


def test_runner_skips_a_domain_someone_else_is_on(tmp_path):
    """A foreign publisher of ControlCommand on the domain the runner would take first:
    the runner sees it, takes the next one, and the run and its bag stay clean."""
    with domain_lease() as first, domain_lease() as second:
        if second != first + 1:
            pytest.skip("needs two consecutive free domains")
        locks = tmp_path / "locks"             # the runner's own lock dir: no lock of ours
        env = dict(os.environ, SWQA_DOMAINS=f"{first}-{second}",
                   SWQA_DOMAIN_LOCK_DIR=str(locks))
        foreign = NodeProcess("foreign", None, None, env=ros_env(first), log_dir=tmp_path,
                              argv=[sys.executable, str(HERE / "foreign_controller.py"), first])
        try:
            assert wait_for_output(foreign, "foreign controller up", 30), foreign.output()
            proc, summary = run(tmp_path, "S1", "--bag", "clean", env=env)
        finally:
            foreign.stop()
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert f"ROS_DOMAIN_ID {first} skipped: DDS participants of someone else" in proc.stdout
    assert summary["domain"] == second
    assert summary["plant"]["foreign"] == 0 and summary["counts"]["/swqa/controller/command"] == 1001


def test_a_campaign_flight_flies_again_through_the_graph(tmp_path):
    """swqa-run --from-campaign DIR --flight K flies what the campaign flew: its metrics
    equal the campaign's row to 1e-9."""
    import pyarrow.parquet as pq
    spec = tmp_path / "three.yaml"
    spec.write_text(yaml.safe_dump({"base": "S2", "flights": 3, "seed": 11,
                               "vary": {"aircraft.mass": {"uniform": [-0.1, 0.1],
                                                          "relative": True}}}))
    out = tmp_path / "campaign"
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    proc = subprocess.run([str(executable("swqa_core", "swqa-campaign")), str(spec),
                           "--out", str(out)], capture_output=True, text=True, timeout=300,
                          env=env)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    row = {k: v[1] for k, v in pq.read_table(out / "flights.parquet").to_pydict().items()}
    proc, summary = run(tmp_path, "--from-campaign", str(out), "--flight", "1", "--bag", "k1")
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    common = [k for k in summary["metrics"] if k in row and isinstance(row[k], (int, float))]
    assert {"iae_y", "iae_dy", "altitude_loss_margin", "level_margin", "final_speed"} <= \
        set(common)
    assert summary["metrics"]["outcome"] == row["outcome"]
    assert metric_differences(summary["metrics"], {k: row[k] for k in common}, 1e-9) == []
    assert summary["metrics"]["max_thrust_over_weight"] != pytest.approx(
        offline_metrics(load_scenario("S2"))["max_thrust_over_weight"])   # mass varied


def _payloads(bag, decoded=False):
    """{topic: [CDR payload, ...]} of a bag, with each ControllerStatus's compute time
    (the wall time of a step, never the same twice) set to 0; ``decoded``: each message
    decoded and encoded again by the codec (its fields, whatever its padding)."""
    from swqa_bag.bag_reader import read_raw
    from swqa_bag.recorder_node import message_class
    from swqa_graph.cdr import CdrCodec
    raw = read_raw(bag)
    codecs = {t: CdrCodec(message_class(type_name)) for t, type_name in raw.types.items()}
    out = {}
    for topic, _, data in raw.messages:
        if topic == "/swqa/controller/status":
            record = codecs[topic].decode(data)._replace(compute_time=0.0)
            data = codecs[topic].encode(record)
        if decoded:
            data = codecs[topic].encode(codecs[topic].decode(data))
        out.setdefault(topic, []).append(bytes(data))
    return out


@pytest.mark.parametrize("name", ["S2", "S2_real"])
def test_composed_and_separate_processes_record_the_same_bag(tmp_path, name):
    """--composed (reference, controller and plant in one process) records the very bytes
    that one process per node records; --composed all (the recorder in that process too)
    the same messages (Fast DDS hands a reader in the writer's own process the payload
    without the trailing CDR padding, so only the padding may differ)."""
    runs = {}
    for mode in ("separate", "nodes", "all"):
        args = [] if mode == "separate" else ["--composed", mode]
        proc, summary = run(tmp_path, name, "--bag", mode, *args)
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
        assert not summary["failures"]
        runs[mode] = tmp_path / mode
    separate = _payloads(runs["separate"])
    assert len(separate) == 7 and len(separate["/swqa/plant/state"]) == 1001
    assert _payloads(runs["nodes"]) == separate
    assert _payloads(runs["all"], decoded=True) == _payloads(runs["separate"], decoded=True)
    log = (tmp_path / ".nodes_logs" / "composed.log").read_text()
    assert "swqa_plant" in log and "swqa_controller" in log    # one process, both nodes


def test_a_composed_flight_of_more_than_5000_ticks_keeps_every_message(tmp_path):
    """A reader in its writer's process counts every sample the writer keeps (all the
    ticks of the flight): at Fast DDS's default limit of 5000 samples per reader, delivery
    stopped at tick 5000 and the lock-step hung. config/fastdds.xml raises the limit."""
    proc, summary = run(tmp_path, "S2", "--bag", "long", "--composed", "all", "--timeout", "60",
                        "--set", "simulation.duration=25.5")
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert summary["plant"]["periods"] == 5100 and not summary["failures"]
    assert summary["counts"] == {**{t: 5101 for t in TICK_TOPICS},
                                 "/swqa/controller/status": 5101, "/swqa/scenario": 3}


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_an_interrupted_run_stops_its_nodes_and_keeps_the_bag(tmp_path, sig):
    """Ctrl-C (or SIGTERM) mid-flight: swqa-run stops every node as at the end of a flight
    (they run in sessions of their own, so the signal reaches only swqa-run), says in one
    line what the bag kept, and exits 128 + the signal; the bag is closed and readable."""
    from process_helpers import survivors
    from swqa_bag.bag_reader import read_bag
    token = f"SWQA_TEST_RUN={tmp_path}"
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    env["SWQA_TEST_RUN"] = str(tmp_path)            # every node inherits it
    log = tmp_path / "out.txt"
    with open(log, "w") as out:
        proc = subprocess.Popen([str(executable("swqa_bringup", "swqa-run")), "S2", "--bag", "cut",
                                 "--bags-dir", str(tmp_path), "--json", str(tmp_path / "s.json"),
                                 "--set", "simulation.duration=60"],
                                stdout=out, stderr=subprocess.STDOUT, env=env)
        assert wait_for_progress(log, 1.0, 120), log.read_text()
        proc.send_signal(sig)
        code = proc.wait(60)
    text = log.read_text()
    assert code == 128 + sig, text
    assert "Traceback" not in text and f"interrupted ({sig.name})" in text, text
    assert survivors(token) == []
    summary = json.loads((tmp_path / "s.json").read_text())
    assert summary["interrupted"] == sig.name
    written = summary["recorder"]["topics"]["/swqa/plant/state"]["written"]
    bag = read_bag(tmp_path / "cut")
    assert bag.recovery is None and (tmp_path / "cut" / "metadata.yaml").exists()
    assert 200 < bag.count("/swqa/plant/state") == written < 12_001
    assert [m.sequence for m in bag.messages["/swqa/plant/state"]] == list(range(written))


def wait_for_progress(path, t, timeout):
    """Poll swqa-run's output in ``path`` until a progress line ("flying S2: t = 1.75 / 60 s")
    says ``t`` [s] of sim time or more, or ``timeout`` [s] passes."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        times = re.findall(r"flying \S+: t = +([0-9.]+) /", path.read_text())
        if times and float(times[-1]) >= t:
            return True
        time.sleep(0.05)
    return False
