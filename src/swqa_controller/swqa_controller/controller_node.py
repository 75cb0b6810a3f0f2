"""controller_node: the scenario's control law, one step per control tick.

The law is the scenario's ``controller.law`` (swqa_core control.make_controller): ``lq``,
the paper's LQ state feedback plus Beard-Jones filter (the default), ``trim`` (open-loop
trim), or the autopilot-style baselines ``px4`` and ``ardupilot``. For ``lq`` the node
designs the gains at start-up on the design model (``design.aircraft``) and refuses to
start (exit 2, naming k) when the stability condition (IV.4) fails.

It steps the law once for each tick n, when it holds both the MeasuredState and the
ReferenceState of tick n, and publishes the ControlCommand answering that state (total
and named parts) and a ControllerStatus (law, phase, compute time; the LQ law's or the
baselines' diagnostics). The tick spacing is the scenario's control rate: a state off
that grid, or non-finite, is rejected (counted, logged, not answered). It keeps no ROS
time: every time it uses comes in the messages. It reads both topics through RawReaders
and is a loop node (swqa_graph.container): alone, or composed with the plant in one
process.
"""

import math
import time

from swqa_msgs.msg import ControlCommand, ControllerStatus, MeasuredState, ReferenceState

from swqa_core.control.factory import make_controller
from swqa_graph import topics
from swqa_graph.conversions import (command_cdr, decode_measured_state, decode_or_reject,
                                    decode_reference, msg_to_reference, msg_to_state,
                                    status_cdr)
from swqa_controller.settings import ControllerSettings
from swqa_graph.container import LoopNode
from swqa_graph.parameters import SwqaNode, declare_node_parameters
from swqa_graph.rcl_reader import RawReader
from swqa_graph.scenario_topic import announce_scenario
from swqa_graph.spin import loop_main


class ControllerNode(SwqaNode, LoopNode):
    def __init__(self, wakeup=None, **node_options):
        super().__init__("swqa_controller", **node_options)
        given = declare_node_parameters(self, ControllerSettings)
        self.scenario = sc = given.scenario
        enforce = given.settings.enforce_stability
        self.sim = sc.simulation
        self.law_name = sc.controller.law
        self.design = (sc.controller_design(enforce=enforce) if self.law_name == "lq"
                       else None)
        self.law = make_controller(sc, 1.0 / self.sim.control_rate, design=self.design)
        self.states = {}
        self.references = {}
        self.next_tick = 0
        self.rejected = 0
        qos = topics.tick_qos(self.sim.control_steps + 1)    # never full during the flight
        self.command_pub = self.create_publisher(ControlCommand, topics.COMMAND, qos)
        self.status_pub = self.create_publisher(ControllerStatus, topics.STATUS, qos)
        # Raw readers: the messages are decoded by swqa_graph.cdr (see conversions). The
        # references first: a state is answered once its tick's reference is in.
        self.readers = (
            (RawReader(self, ReferenceState, topics.REFERENCE,
                       topics.flight_qos(self.sim.control_steps + 1), wakeup), self.on_reference),
            (RawReader(self, MeasuredState, topics.MEASURED_STATE, topics.DATA_QOS, wakeup),
             self.on_state))
        announce_scenario(self, sc)
        if self.design is not None:
            m = self.design.margins
            law = (f"lq: A-bar {sc.design.abar}, check model {self.design.check_model}, min "
                   f"lambda_k* (k=1..N) {m[1:].min():.4f}, Beard-Jones "
                   f"{'on' if sc.filter.enabled else 'off'}")
        else:
            law = self.law_name
        self.get_logger().info(f"scenario {sc.name}: {law}, {self.sim.control_rate:g} Hz; "
                               f"QoS of the measured state {topics.describe_qos(topics.DATA_QOS)}"
                               f", of its command and status "
                               f"{topics.describe_qos(self.command_pub.qos_profile)}")

    def take(self):
        """Handle every reference and state waiting (swqa_graph.container)."""
        took = 0
        for reader, handle in self.readers:
            while (item := reader.take()) is not None:
                handle(item[0])
                took += 1
        return took

    def close(self):
        for reader, _ in self.readers:
            reader.close()

    def _reject(self, reason):
        self.rejected += 1
        self.get_logger().warning(f"rejected: {reason}; {self.rejected} so far")

    def on_state(self, data):
        msg = decode_or_reject(decode_measured_state, data, self._reject, "measured state")
        if msg is None:
            return
        values = msg_to_state(msg) + (msg.t,)
        if not all(math.isfinite(v) for v in values):
            self._reject(f"measured state {msg.sequence} is not finite")
            return
        if abs(msg.t - self.sim.tick_time(msg.sequence)) > 1e-9:
            self._reject(f"measured state {msg.sequence} at t={msg.t} is off the "
                         f"{self.sim.control_rate:g} Hz grid")
            return
        if msg.sequence < self.next_tick:
            self._reject(f"measured state {msg.sequence} was already answered")
            return
        self.states[msg.sequence] = msg
        self._try_step()

    def on_reference(self, data):
        msg = decode_or_reject(decode_reference, data, self._reject, "reference")
        if msg is None:
            return
        if msg.sequence >= self.next_tick:
            self.references[msg.sequence] = msg
        self._try_step()

    def _margin(self, cmd):
        """lambda_k* of the model covering the command's interval (lq only)."""
        margins = self.design.margins
        return margins[min(cmd.interval + 1, len(margins) - 1)]

    def _try_step(self):
        # Answer the newest state whose reference is here; older unanswered states are
        # superseded (realtime mode after a late period).
        ready = [n for n in self.states if n in self.references]
        if not ready:
            return
        n = max(ready)
        state_msg = self.states[n]
        ref = msg_to_reference(self.references[n])
        started = time.perf_counter()
        cmd = self.law.step(state_msg.t, msg_to_state(state_msg), ref)
        elapsed = time.perf_counter() - started
        self.command_pub.publish(command_cdr(cmd, n, state_msg.t))
        margin = self._margin(cmd) if self.design is not None else 0.0
        self.status_pub.publish(status_cdr(cmd, n, state_msg.t, self.law_name, elapsed, margin))
        # Drop the ticks up to n one by one: the references of the whole flight are here
        # from the start, and rebuilding the dicts at every tick grew with the flight.
        for k in range(self.next_tick, n + 1):
            self.states.pop(k, None)
            self.references.pop(k, None)
        self.next_tick = n + 1


def main(args=None):
    loop_main(ControllerNode, "controller_node", args=args)


if __name__ == "__main__":
    main()
