"""Judging a finished run of the graph from its bag and the nodes' reports (ROS-free).

Nothing lost without a word: every topic that carries one message per tick must hold
exactly ticks 0..N once each (``/clock``: the tick times), the recorder must have written
all it received, every node that announced a scenario must have announced the same one,
and it must be the scenario the run was started with.
"""

from swqa_graph import names

__all__ = ["tick_topic_failures", "recorder_failures", "plant_failures"]

# /clock carries a time, not a sequence: its n-th message must be tick n's time.
_NS_PER_S = 1_000_000_000


def tick_topic_failures(contents, topics, control_steps, control_rate):
    """Failures of the tick topics ``topics`` in BagContents ``contents``."""
    failures = []
    expected = list(range(control_steps + 1))
    for topic in topics:
        messages = contents.messages.get(topic, [])
        if topic == names.CLOCK:
            stamps = [m.clock.sec * _NS_PER_S + m.clock.nanosec for m in messages]
            want = [round(n / control_rate * 1e9) for n in expected]
            if stamps != want:
                missing = len(set(want) - set(stamps))
                failures.append(f"{topic}: {len(stamps)} messages, {missing} of the "
                                f"{len(want)} tick times missing")
            continue
        sequences = [m.sequence for m in messages]
        if sorted(sequences) != expected:
            have = set(sequences)
            missing = [n for n in expected if n not in have]
            extra = len(sequences) - len(have) + len(have - set(expected))
            failures.append(f"{topic}: {len(sequences)} messages for {len(expected)} ticks"
                            + (f", {len(missing)} missing (first {missing[:3]})" if missing else "")
                            + (f", {extra} duplicate or unexpected" if extra else ""))
    return failures


def recorder_failures(report, scenario_text, stored_text):
    """Failures in the recorder's report and the scenario the bag stores."""
    failures = []
    for topic, counts in report["topics"].items():
        if counts["received"] != counts["written"]:
            failures.append(f"{topic}: the recorder received {counts['received']} messages "
                            f"but wrote {counts['written']}")
    for topic, lost in report.get("lost", {}).items():
        failures.append(f"{topic}: the recorder saw {lost} sequence numbers skipped")
    if report["missing"]:
        failures.append(f"topics never seen: {', '.join(report['missing'])}")
    if report.get("scenarios", 0) > 1:
        failures.append(f"the nodes announced {report['scenarios']} different scenarios")
    if stored_text is None:
        failures.append("the bag stores no scenario (no node announced one)")
    elif stored_text != scenario_text:
        failures.append("the bag's scenario differs from the one the run was started with")
    return failures


def plant_failures(summary):
    """Failures in the plant's summary line."""
    if summary is None:
        return ["the plant gave no summary"]
    failures = []
    if summary.get("rejected"):
        failures.append(f"the plant rejected {summary['rejected']} commands")
    if summary.get("foreign"):
        failures.append(f"the plant ignored {summary['foreign']} commands of a foreign "
                        f"publisher ({', '.join(summary.get('foreign_publishers', []))})")
    elif summary.get("foreign_publishers"):
        failures.append(f"a foreign publisher of the command topic appeared: "
                        f"{', '.join(summary['foreign_publishers'])}")
    return failures
