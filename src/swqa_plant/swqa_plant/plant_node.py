"""plant_node: the nonlinear SWQA (II.1)-(II.2) integrated with RK4, and the sim clock.

Each control period the plant holds the last valid command, integrates
``plant_rate / control_rate`` RK4 steps with the scenario's disturbance and actuator
limits (swqa_core.PlantSimulator.advance, the function the offline simulator calls), then
publishes /clock and a PlantState. Two modes:

``lock_step`` (default) the plant advances only when the command answering its current
    state has arrived: deterministic, as fast as the middleware allows.
``realtime`` the plant advances on the wall clock; a period that begins without the
    answer to the previous state counts as late and holds the last valid command.

A command with NaN/Inf or a sequence number other than the one expected is rejected
(counted, logged, never applied). When no valid command has arrived for
``command_timeout`` wall seconds the failsafe applies (``failsafe``: ``hover`` = thrust
m g and zero moment, or ``hold`` = keep the last valid command) and ``command_stale``
is set. The plant owns the clock, so it runs on the wall clock itself (no sim time).
"""

import json
import time

import numpy as np
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool
from swqa_msgs.msg import ControlCommand, PlantState

from swqa_core.errors import ParameterError
from swqa_core.simulate import PlantSimulator, initial_state
from swqa_graph import topics
from swqa_graph.conversions import (command_is_finite, decode_command, decode_or_reject,
                                    plant_state_cdr, stamp)
from swqa_graph.parameters import declare, declare_scenario, freeze_parameters
from swqa_graph.spin import main_wrapper

MODES = ("lock_step", "realtime")
FAILSAFES = ("hover", "hold")


class PlantNode(Node):
    def __init__(self):
        super().__init__("swqa_plant")
        self.scenario = declare_scenario(
            self, ("aircraft", "path", "disturbance", "limits", "simulation"))
        self._declare_node_parameters()
        freeze_parameters(self)
        sc = self.scenario
        self.model = sc.model()
        self.disturbance = sc.disturbance()
        ref0 = sc.reference_path(self.model).sample(0.0)
        sim = sc.simulation
        self.sim = sim
        self.plant = PlantSimulator(self.model, self.disturbance, sc.limits, sim.plant_rate,
                                    sim.control_rate, initial_state(ref0))
        self.failsafe_command = ((self.model.params.weight, 0.0) if self.failsafe == "hover"
                                 else None)
        self.tick = 0
        self.started = False
        self.finished = False
        self.exit_code = 0
        self.health = {"rejected": 0, "late": 0, "stale": False, "limited": False}
        self.applied = (0.0, 0.0)       # command held over the period that ended now
        self.last_valid = None          # (sequence, thrust, moment)
        self.last_valid_wall = time.monotonic()
        self.pending = None             # command answering the current state
        self.recorder_ready = False
        self.complete_since = None
        self.tick_walls = []
        self.progress_every = max(1, int(round(0.25 * sim.control_rate)))  # every 0.25 s
        self.start_wall = time.monotonic()

        self.state_pub = self.create_publisher(PlantState, topics.PLANT_STATE, topics.DATA_QOS)
        self.clock_pub = self.create_publisher(Clock, topics.CLOCK, topics.CLOCK_QOS)
        self.command_sub = self.create_subscription(
            ControlCommand, topics.COMMAND, self.on_command, topics.DATA_QOS, raw=True)
        if self.wait_for_recorder:
            self.create_subscription(Bool, topics.RECORDER_READY, self.on_recorder_ready,
                                     topics.LATCHED_QOS)
        self.gate_timer = self.create_timer(0.02, self.check_gate)
        self.watchdog = self.create_timer(0.02, self.check_timeout)
        self.get_logger().info(
            f"scenario {sc.name}: {self.mode}, {sim.control_steps} periods of "
            f"{1.0 / sim.control_rate:g} s, RK4 at {sim.plant_rate:g} Hz, disturbance "
            f"{self.disturbance.kind}; QoS data {topics.describe_qos(topics.DATA_QOS)}, "
            f"clock {topics.describe_qos(topics.CLOCK_QOS)}")

    def _declare_node_parameters(self):
        self.mode = declare(self, "mode", "lock_step", "lock_step or realtime")
        if self.mode not in MODES:
            raise ParameterError(f"parameter mode {self.mode!r} unknown; valid: {', '.join(MODES)}")
        self.command_timeout = declare(
            self, "command_timeout", 1.0,
            "[s] wall time without a valid command before the failsafe applies")
        self.failsafe = declare(self, "failsafe", "hover",
                                "after command_timeout: hover (F = m g, Tq = 0) or hold")
        if self.failsafe not in FAILSAFES:
            raise ParameterError(f"parameter failsafe {self.failsafe!r} unknown; "
                                 f"valid: {', '.join(FAILSAFES)}")
        self.realtime_factor = declare(self, "realtime_factor", 1.0,
                                       "[-] sim seconds per wall second in realtime mode")
        self.expected_state_subscribers = declare(
            self, "expected_state_subscribers", 1,
            "[-] subscribers of the plant state to wait for before the first step")
        self.expected_clock_subscribers = declare(
            self, "expected_clock_subscribers", 0,
            "[-] subscribers of /clock to wait for before the first step")
        self.wait_for_recorder = declare(self, "wait_for_recorder", False,
                                         "wait for the recorder's ready signal before starting")
        self.start_timeout = declare(self, "start_timeout", 30.0,
                                     "[s] how long to wait for the graph before giving up")
        self.start_settle = declare(
            self, "start_settle", 0.2,
            "[s] wait after the graph is complete, so readers finish matching too")
        if isinstance(self.start_settle, bool) or not isinstance(self.start_settle, (int, float)) \
                or not 0.0 <= self.start_settle < 60.0:
            raise ParameterError(f"parameter start_settle must be in [0, 60) s, "
                                 f"got {self.start_settle!r}")
        for name in ("command_timeout", "realtime_factor", "start_timeout"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0 \
                    or value != value or value == float("inf"):
                raise ParameterError(f"parameter {name} must be a positive finite number, "
                                     f"got {value!r}")
        for name in ("expected_state_subscribers", "expected_clock_subscribers"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ParameterError(f"parameter {name} must be an integer >= 0, got {value!r}")

    # -- start gate -------------------------------------------------------------------
    def on_recorder_ready(self, msg):
        self.recorder_ready = bool(msg.data)

    def _missing(self):
        missing = []
        if self.state_pub.get_subscription_count() < self.expected_state_subscribers:
            missing.append(f"{self.expected_state_subscribers} subscribers of "
                           f"{topics.PLANT_STATE} (have {self.state_pub.get_subscription_count()})")
        if self.clock_pub.get_subscription_count() < self.expected_clock_subscribers:
            missing.append(f"{self.expected_clock_subscribers} subscribers of {topics.CLOCK}")
        if self.command_sub.get_publisher_count() < 1:
            missing.append(f"a publisher of {topics.COMMAND}")
        if self.wait_for_recorder and not self.recorder_ready:
            missing.append("the recorder's ready signal")
        return missing

    def check_gate(self):
        if self.started:
            return
        missing = self._missing()
        if missing:
            self.complete_since = None
            if time.monotonic() - self.start_wall > self.start_timeout:
                self.get_logger().error("graph incomplete after start_timeout: missing "
                                        + "; ".join(missing))
                self.exit_code = 3
                self.finished = True
            return
        # Matching is asynchronous on each side: the writers see the readers now; give
        # the readers a moment to see the writers before the first sample.
        if self.complete_since is None:
            self.complete_since = time.monotonic()
        if time.monotonic() - self.complete_since < self.start_settle:
            return
        self.started = True
        self.gate_timer.cancel()
        self.last_valid_wall = self.run_wall_start = time.monotonic()
        self.get_logger().info("graph complete: starting")
        self.publish_state()
        if self.mode == "realtime":
            period = 1.0 / (self.sim.control_rate * self.realtime_factor)
            self.tick_timer = self.create_timer(period, self.on_realtime_tick)

    # -- commands ---------------------------------------------------------------------
    def on_command(self, data):
        if self.finished or not self.started:
            return
        msg = decode_or_reject(decode_command, data, self._reject, "command")
        if msg is None:
            return
        if not command_is_finite(msg):
            self._reject(f"command {msg.sequence} is not finite "
                         f"(thrust={msg.thrust}, pitch_moment={msg.pitch_moment})")
            return
        last_seq = self.last_valid[0] if self.last_valid else -1
        if msg.sequence > self.tick or msg.sequence <= last_seq or (
                self.mode == "lock_step" and msg.sequence != self.tick):
            self._reject(f"command {msg.sequence} answers no current state "
                         f"(expected {self.tick})")
            return
        self.last_valid = (msg.sequence, msg.thrust, msg.pitch_moment)
        self.last_valid_wall = time.monotonic()
        self.health["stale"] = False
        if msg.sequence == self.tick:
            self.pending = (msg.thrust, msg.pitch_moment)
        if self.mode == "lock_step":
            self.step_period(self.pending)

    def _reject(self, reason):
        self.health["rejected"] += 1
        self.get_logger().warning(f"rejected: {reason}; {self.health['rejected']} so far")

    def check_timeout(self):
        if not self.started or self.finished:
            return
        if time.monotonic() - self.last_valid_wall > self.command_timeout:
            if not self.health["stale"]:
                self.get_logger().error(
                    f"no valid command for {self.command_timeout:g} s: failsafe {self.failsafe}")
            self.health["stale"] = True
            if self.mode == "lock_step":
                self.health["late"] += 1
                self.step_period(None)
                self.last_valid_wall = time.monotonic()

    # -- stepping ---------------------------------------------------------------------
    def on_realtime_tick(self):
        if self.finished:
            return
        self.tick_walls.append(time.monotonic())
        command = self.pending
        if command is None:
            self.health["late"] += 1
            if self.last_valid is not None:
                command = self.last_valid[1:]
        if time.monotonic() - self.last_valid_wall > self.command_timeout:
            self.health["stale"] = True
            command = None
        self.step_period(command)

    def _failsafe(self):
        if self.failsafe_command is not None or self.last_valid is None:
            return self.failsafe_command or (self.model.params.weight, 0.0)
        return self.last_valid[1:]

    def step_period(self, command):
        """Advance one control period with ``command`` (None: the failsafe), publish."""
        if self.tick >= self.sim.control_steps:
            self.finish()
            return
        thrust, moment = command if command is not None else self._failsafe()
        t = self.sim.tick_time(self.tick)
        thrust, moment, clipped = self.plant.advance(t, thrust, moment)
        self.applied = (thrust, moment)
        self.health["limited"] = clipped
        self.pending = None
        self.tick += 1
        self.publish_state()

    def publish_state(self):
        t = self.sim.tick_time(self.tick)
        state = self.plant.state
        if not all(np.isfinite(state)):
            self.get_logger().error(f"plant state diverged at t={t:g} s: {state}")
            self.exit_code = 4
            self.finished = True
            return
        dist = self.disturbance(t) if self.disturbance.active else (0.0, 0.0)
        # The state first: it is on the lock-step critical path, /clock is not (the
        # reference is published ahead of the clock).
        self.state_pub.publish(plant_state_cdr(
            self.tick, t, state, self.model.air_data(state), self.applied, dist, self.health))
        self.clock_pub.publish(Clock(clock=stamp(t)))
        if self.tick % self.progress_every == 0:
            print(f"SWQA_PROGRESS {t:.3f} {self.sim.duration:.3f}", flush=True)

    def finish(self):
        if self.finished:
            return
        self.finished = True
        summary = {"periods": self.tick, "rejected": self.health["rejected"],
                   "late": self.health["late"], "stale": self.health["stale"],
                   "wall_time": time.monotonic() - self.run_wall_start,
                   "sim_time": self.sim.tick_time(self.tick)}
        summary["realtime_factor"] = summary["sim_time"] / max(summary["wall_time"], 1e-9)
        if len(self.tick_walls) > 2:
            periods = np.diff(self.tick_walls)
            summary.update(period_p50=float(np.percentile(periods, 50)),
                           period_p99=float(np.percentile(periods, 99)),
                           period_max=float(periods.max()))
        self.get_logger().info("finished: " + json.dumps(summary))
        print("SWQA_PLANT_SUMMARY " + json.dumps(summary), flush=True)


def main(args=None):
    main_wrapper(PlantNode, "plant_node")


if __name__ == "__main__":
    main()
