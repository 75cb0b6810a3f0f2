"""plant_node: the nonlinear SWQA (II.1)-(II.2) integrated with RK4, its sensors, the sim clock.

Each control period the plant holds one command, integrates ``plant_rate /
control_rate`` RK4 steps with the scenario's models (aerodynamics, wind, disturbance,
actuators: swqa_core PlantSimulator.advance, the function the offline simulator calls),
then publishes the MeasuredState the controller answers (PlantSimulator.measure: the
scenario's sensors), the true PlantState, and /clock.

What to apply and when to advance is decided by swqa_plant.arbiter (ROS-free): the start
gate, one controller only, sequence checks, the watchdog and the failsafe. This node
wires it: it reads commands through a RawReader (each message with its publisher's GID)
and is a loop node (swqa_graph.container): its loop waits for them with a deadline (the
next real-time period or the watchdog) rather than timers, so the watchdog fires at its
deadline, not at the next poll. Alone or composed with the reference, the controller
and the recorder in one process, it runs the same. Modes: ``lock_step`` (advance when
the answer to the current state is in: deterministic, as fast as the middleware allows)
and ``realtime`` (advance on the wall clock). The plant owns the clock: no sim time here.
"""

import json
import time

import numpy as np
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool
from swqa_msgs.msg import ControlCommand, MeasuredState, PlantState

from swqa_core.sim.plant import PlantSimulator, initial_state
from swqa_graph import topics
from swqa_graph.rcl_reader import RawReader
from swqa_graph.container import LoopNode
from swqa_graph.conversions import (clock_cdr, decode_command, measured_state_cdr,
                                    plant_state_cdr)
from swqa_graph.exit_codes import ExitCode
from swqa_graph.parameters import SwqaNode, declare_node_parameters
from swqa_graph.processes import process_age
from swqa_graph.reports import progress_line, write_report
from swqa_graph.scenario_topic import announce_scenario
from swqa_graph.spin import loop_main
from swqa_plant.arbiter import CommandArbiter, Gate, Publisher, StartGate
from swqa_plant.settings import PlantSettings

_GATE_POLL = 0.01          # [s] how often the start gate looks at the graph
_GRAPH_POLL = 0.05         # [s] how often a running plant looks for new command publishers
_PROGRESS = 0.25           # [s of sim time] between progress lines


class PlantNode(SwqaNode, LoopNode):
    ends_by_itself = True

    def __init__(self, wakeup=None, **node_options):
        # Where the run's start-up goes [s]: this process's start to here (interpreter,
        # imports, rclpy init), the node's construction, the wait for the graph.
        self.start_up = {"imports": process_age()}
        super().__init__("swqa_plant", **node_options)
        given = declare_node_parameters(self, PlantSettings)
        self.scenario = sc = given.scenario
        self.settings = st = given.settings
        self.sim = sim = sc.simulation
        self.plant = PlantSimulator(sc, initial_state(sc.reference_path().sample(0.0)))
        self.arbiter = CommandArbiter(
            mode=st.mode, control_period=1.0 / sim.control_rate,
            command_timeout=st.command_timeout, failsafe=st.failsafe,
            hover=(sc.aircraft.weight, 0.0), realtime_factor=st.realtime_factor,
            first_command_timeout=st.start_timeout)
        self.gate = StartGate(
            expected={"state subscribers": st.expected_state_subscribers,
                      "measured-state subscribers": st.expected_measured_subscribers,
                      "clock subscribers": st.expected_clock_subscribers,
                      "recorder ready": 1 if st.wait_for_recorder else 0},
            settle=st.start_settle, timeout=st.start_timeout, opened=time.monotonic())
        self.finished = False
        self.exit_code = ExitCode.OK
        self.period = None              # PeriodReport of the period that ended now
        self.recorder_ready = False
        self.tick_walls = []
        self.progress_every = max(1, int(round(_PROGRESS * sim.control_rate)))

        qos = topics.tick_qos(sim.control_steps + 1)     # never full during the flight
        self.state_pub = self.create_publisher(PlantState, topics.PLANT_STATE, qos)
        self.measured_pub = self.create_publisher(MeasuredState, topics.MEASURED_STATE, qos)
        self.clock_pub = self.create_publisher(Clock, topics.CLOCK, qos)
        self.commands = RawReader(self, ControlCommand, topics.COMMAND, topics.DATA_QOS, wakeup)
        self.spinning = True            # until the gate opens: the recorder's ready signal
        self.next_gate = self.next_graph_poll = time.monotonic()
        if st.wait_for_recorder:
            self.create_subscription(Bool, topics.RECORDER_READY, self.on_recorder_ready,
                                     topics.LATCHED_QOS)
        announce_scenario(self, sc)
        self.get_logger().info(
            f"scenario {sc.name}: {st.mode}, {sim.control_steps} periods of "
            f"{1.0 / sim.control_rate:g} s, RK4 at {sim.plant_rate:g} Hz, disturbance "
            f"{sc.disturbance.type}; QoS of its states and /clock {topics.describe_qos(qos)}, "
            f"of the command {topics.describe_qos(topics.DATA_QOS)}")
        self.start_up["node"] = process_age() - self.start_up["imports"]

    def on_recorder_ready(self, msg):
        self.recorder_ready = bool(msg.data)

    # -- the loop (swqa_graph.container) ----------------------------------------------
    def take(self):
        """Handle the commands waiting, once the run has started."""
        if self.arbiter.controller is None:
            return 0
        return self._take_commands()

    def due(self):
        if self.finished:
            return float("inf")
        if self.arbiter.controller is None:
            return self.next_gate
        return min(self.arbiter.deadline(), self.next_graph_poll)

    def on_time(self, now):
        if self.arbiter.controller is None:
            self._open_gate()
            self.next_gate = now + _GATE_POLL
            return
        if now >= self.next_graph_poll:
            self._watch_publishers()
            self.next_graph_poll = now + _GRAPH_POLL
        if now >= self.arbiter.deadline() and self.arbiter.on_time(now):
            self.step_period()

    def _open_gate(self):
        counts = {"state subscribers": self.state_pub.get_subscription_count(),
                  "measured-state subscribers": self.measured_pub.get_subscription_count(),
                  "clock subscribers": self.clock_pub.get_subscription_count(),
                  "recorder ready": int(self.recorder_ready)}
        publishers = self._command_publishers()
        verdict = self.gate.check(counts, publishers, time.monotonic())
        if verdict.state is Gate.WAIT:
            return
        if verdict.state is Gate.FAIL:
            self.get_logger().error(verdict.reason)
            self.exit_code = ExitCode.GRAPH_INCOMPLETE
            self.finished = True
            write_report(self.settings.report, {"start_gate": verdict.reason})
            return
        self.run_wall_start = time.monotonic()
        self.arbiter.start(publishers[0], self.run_wall_start)
        self.spinning = False
        self.start_up["graph"] = process_age() - sum(self.start_up.values())
        self.get_logger().info(f"graph complete: starting; commands from {publishers[0].label}")
        self.publish_state()

    def _command_publishers(self):
        return [Publisher(gid, None if "_UNKNOWN_" in node else node)
                for gid, node in self.commands.publishers()]

    def _watch_publishers(self):
        for p in self.arbiter.on_publishers(self._command_publishers()):
            self.get_logger().error(f"a second publisher of {topics.COMMAND} appeared: "
                                    f"{p.label}; its commands are ignored and the run fails")

    def _take_commands(self):
        """Handle every command waiting; how many there were."""
        took = 0
        while True:
            item = self.commands.take()
            if item is None:
                return took
            took += 1
            data, gid = item[:2]
            if self.finished:
                continue
            try:
                msg = decode_command(data)
            except ValueError as exc:
                self.arbiter.reject(f"malformed command ({exc})")
                self._log_refusals()
                continue
            step = self.arbiter.on_command(gid, msg.sequence, msg.thrust, msg.pitch_moment,
                                           time.monotonic())
            self._log_refusals()
            if step:
                self.step_period()

    def _log_refusals(self):
        for reason in self.arbiter.log:
            counts = f"{self.arbiter.rejected} rejected, {self.arbiter.foreign} foreign so far"
            self.get_logger().warning(f"refused: {reason}; {counts}")
        self.arbiter.log.clear()

    # -- stepping ---------------------------------------------------------------------
    def step_period(self):
        """Advance one control period with the arbiter's command, then publish."""
        if self.arbiter.tick >= self.sim.control_steps:
            self.finish()
            return
        if self.arbiter.mode == "realtime":
            self.tick_walls.append(time.monotonic())
        thrust, moment = self.arbiter.command()
        t = self.sim.tick_time(self.arbiter.tick)
        self.period = self.plant.advance(t, thrust, moment)
        self.arbiter.advanced()
        self.publish_state()

    def publish_state(self):
        n = self.arbiter.tick
        t = self.sim.tick_time(n)
        state = self.plant.state
        if not all(np.isfinite(state)):
            self.get_logger().error(f"plant state diverged at t={t:g} s: {state}")
            self.exit_code = ExitCode.DIVERGED
            self.finished = True
            write_report(self.settings.report, {"diverged_at": t, "periods": n})
            return
        a = self.arbiter
        health = {"rejected": a.rejected, "late": a.late, "stale": a.stale, "foreign": a.foreign}
        # The measured state first: it is on the lock-step critical path. Measured once
        # per tick, in tick order, as the offline simulator does (its noise is a stream).
        measured = self.plant.measure(n)
        self.measured_pub.publish(measured_state_cdr(
            n, t, measured, max(n - self.scenario.sensors.delay_ticks, 0)))
        self.state_pub.publish(plant_state_cdr(
            n, t, state, self.plant.air_data(t), self.plant.wind_at(t), self.period,
            self.plant.disturbance_at(t), health))
        self.clock_pub.publish(clock_cdr(t))
        if n % self.progress_every == 0:
            print(progress_line(t, self.sim.duration), flush=True)

    def finish(self):
        if self.finished:
            return
        self.finished = True
        a = self.arbiter
        wall = time.monotonic() - self.run_wall_start
        summary = {"periods": a.tick, "rejected": a.rejected, "late": a.late,
                   "stale": a.stale, "foreign": a.foreign,
                   "foreign_publishers": [p.label for p in a.foreign_publishers],
                   "wall_time": wall, "sim_time": self.sim.tick_time(a.tick),
                   "realtime_factor": self.sim.tick_time(a.tick) / max(wall, 1e-9),
                   "start_up": {k: round(v, 3) for k, v in self.start_up.items()}}
        if len(self.tick_walls) > 2:
            periods = np.diff(self.tick_walls)
            # Period k is due at the start + (k + 1) wall periods (the arbiter's schedule):
            # how late each began [s]; never early.
            due = self.run_wall_start + a.wall_period * np.arange(1, len(self.tick_walls) + 1)
            lag = np.array(self.tick_walls) - due
            summary.update(period_p50=float(np.percentile(periods, 50)),
                           period_p99=float(np.percentile(periods, 99)),
                           period_max=float(periods.max()),
                           schedule_lag_min=float(lag.min()),
                           schedule_lag_p50=float(np.percentile(lag, 50)),
                           schedule_lag_max=float(lag.max()))
        if a.foreign_publishers:
            self.exit_code = ExitCode.FOREIGN_COMMANDS
        self.get_logger().info("finished: " + json.dumps(summary))
        write_report(self.settings.report, summary)

    def close(self):
        self.commands.close()


def main(args=None):
    loop_main(PlantNode, "plant_node", args=args)


if __name__ == "__main__":
    main()
