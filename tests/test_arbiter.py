"""The plant's start gate and command arbitration, without ROS (swqa_plant.arbiter)."""

import math

import pytest

from swqa_plant.arbiter import CommandArbiter, Gate, GateVerdict, Publisher, StartGate

WAIT, START = GateVerdict(Gate.WAIT), GateVerdict(Gate.START)

OURS = Publisher(b"\x01" * 16, "/swqa_controller")
OTHER = Publisher(b"\x02" * 16, "/intruder")


def gate(**kw):
    args = dict(expected={"measured-state subscribers": 1}, settle=0.2, timeout=5.0, opened=0.0)
    args.update(kw)
    return StartGate(**args)


def test_gate_waits_for_every_condition_then_settles():
    g = gate()
    assert g.check({"measured-state subscribers": 0}, [OURS], 0.1) == WAIT
    assert g.check({"measured-state subscribers": 1}, [], 0.2) == WAIT
    assert g.check({"measured-state subscribers": 1}, [OURS], 0.3) == WAIT   # settling
    assert g.check({"measured-state subscribers": 1}, [OURS], 0.49) == WAIT
    assert g.check({"measured-state subscribers": 1}, [OURS], 0.5) == START


def test_gate_settle_restarts_when_a_condition_drops():
    g = gate()
    g.check({"measured-state subscribers": 1}, [OURS], 0.0)
    g.check({"measured-state subscribers": 0}, [OURS], 0.15)
    assert g.check({"measured-state subscribers": 1}, [OURS], 0.25) == WAIT
    assert g.check({"measured-state subscribers": 1}, [OURS], 0.45) == START


def test_gate_names_what_is_missing_at_the_timeout():
    verdict = gate().check({"measured-state subscribers": 0}, [], 5.5)
    assert verdict.state is Gate.FAIL
    assert verdict.reason.startswith("graph incomplete after start_timeout")
    assert "1 measured-state subscribers (have 0)" in verdict.reason
    assert "a publisher of the command topic" in verdict.reason


def test_gate_refuses_two_controllers_once_it_can_name_them():
    g = gate()
    unnamed = Publisher(OTHER.gid)
    assert g.check({"measured-state subscribers": 1}, [OURS, unnamed], 0.1) == WAIT
    verdict = g.check({"measured-state subscribers": 1}, [OURS, OTHER], 0.2)
    assert verdict == GateVerdict(Gate.FAIL, "2 publishers of the command topic (/intruder, "
                                  "/swqa_controller); exactly one controller may command "
                                  "the plant")
    late = g.check({"measured-state subscribers": 1}, [OURS, unnamed], 6.0)
    assert late.state is Gate.FAIL and "a node not yet named, GID 0202" in late.reason


def lock_step(**kw):
    args = dict(mode="lock_step", control_period=0.005, command_timeout=1.0,
                failsafe="hover", hover=(15.696, 0.0))
    args.update(kw)
    a = CommandArbiter(**args)
    a.start(OURS, now=10.0)
    return a


def test_lock_step_applies_the_answer_to_the_current_tick():
    a = lock_step()
    assert a.on_command(OURS.gid, 0, 16.0, 0.1, now=10.001) is True
    assert a.command() == (16.0, 0.1)
    a.advanced()
    assert a.tick == 1 and a.rejected == 0


@pytest.mark.parametrize("sequence,thrust,moment,reason", [
    (0, math.nan, 0.0, "command 0 is not finite"),
    (0, 1.0, -math.inf, "command 0 is not finite"),
    (1, 1.0, 0.0, "command 1 answers no current state (expected 0)"),
])
def test_rejected_commands_are_counted_and_never_applied(sequence, thrust, moment, reason):
    a = lock_step()
    assert a.on_command(OURS.gid, sequence, thrust, moment, now=10.0) is False
    assert a.rejected == 1 and len(a.log) == 1 and a.log[0].startswith(reason)
    assert a.pending is None


def test_an_answered_state_cannot_be_answered_again():
    a = lock_step()
    a.on_command(OURS.gid, 0, 16.0, 0.0, now=10.0)
    a.command()
    a.advanced()
    assert a.on_command(OURS.gid, 0, 17.0, 0.0, now=10.01) is False
    assert a.rejected == 1


def test_a_foreign_publisher_is_ignored_counted_and_reported():
    a = lock_step()
    assert a.on_command(OTHER.gid, 0, 123.0, 0.0, now=10.0) is False
    assert a.foreign == 1 and a.rejected == 0 and a.pending is None
    assert a.on_command(OURS.gid, 0, 16.0, 0.0, now=10.0) is True   # ours still flies
    assert a.command() == (16.0, 0.0)
    assert [p.gid for p in a.foreign_publishers] == [OTHER.gid]
    assert a.on_publishers([OURS, OTHER]) == [OTHER]                # now with its name
    assert a.on_publishers([OURS, OTHER]) == []                     # reported once


def test_lock_step_watchdog_fails_safe_at_its_deadline():
    a = lock_step(command_timeout=0.5)
    assert a.deadline() == pytest.approx(10.5)
    assert a.on_time(10.49) is False
    assert a.on_time(10.5) is True and a.stale and a.late == 1
    assert a.command() == (15.696, 0.0)                             # hover
    a.advanced()
    assert a.deadline() == pytest.approx(11.0)                      # once per timeout
    assert a.on_command(OURS.gid, 1, 16.0, 0.0, now=10.6) is True   # back, no longer stale
    assert not a.stale and a.command() == (16.0, 0.0)


def test_hold_failsafe_keeps_the_last_valid_command():
    a = lock_step(failsafe="hold", command_timeout=0.5)
    a.on_command(OURS.gid, 0, 16.0, 0.2, now=10.0)
    a.command()
    a.advanced()
    assert a.on_time(10.6) is True and a.command() == (16.0, 0.2)


def test_realtime_advances_on_the_wall_clock_and_counts_late_periods():
    a = CommandArbiter(mode="realtime", control_period=0.005, command_timeout=1.0,
                       failsafe="hover", hover=(15.696, 0.0))
    a.start(OURS, now=0.0)
    assert a.deadline() == pytest.approx(0.005)
    assert a.on_command(OURS.gid, 0, 16.0, 0.0, now=0.001) is False  # waits for the clock
    assert a.on_time(0.005) is True and a.command() == (16.0, 0.0) and a.late == 0
    a.advanced()
    assert a.on_time(0.010) is True and a.late == 1                 # no answer to tick 1
    assert a.command() == (16.0, 0.0)                               # holds the last valid
