"""Run one node: rclpy init, spin with the events executor, clean shutdown.

The events executor is about twice as fast as the single-threaded one for lock-step
ping-pong here, but its ``spin()`` busy-loops and ignores signals: it is driven with
``spin_once(timeout_sec=...)`` in a loop instead.
"""

import os
import signal
import sys
import threading
import time

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.signals import SignalHandlerOptions

from swqa_core.errors import SwqaError
from swqa_graph.exit_codes import ExitCode
from swqa_graph.processes import project_dds_profile

__all__ = ["run_node", "run_loop_nodes", "spin_until_finished", "stop_requested",
           "main_wrapper", "loop_main", "exit_now", "use_project_dds_profile"]

FLUSH_TIMEOUT = 2.0   # [s] longest wait for the readers' acknowledgements at the end


def use_project_dds_profile():
    """Point Fast DDS at config/fastdds.xml (short reliability timers) unless the user chose
    a profile file already. Must run before rclpy.init()."""
    path = project_dds_profile()
    if path and "FASTRTPS_DEFAULT_PROFILES_FILE" not in os.environ:
        os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = path


_STOP = threading.Event()
_SPIN_TIMEOUT = 0.02   # [s] the longest a stop signal waits to be seen


def stop_requested():
    """True once SIGINT or SIGTERM arrived: bodies end their loop, the node then flushes
    its publishers and exits cleanly."""
    return _STOP.is_set()


def _on_signal(signum, frame):
    _STOP.set()


def spin_until_finished(node, executor):
    """The default body: spin until a stop signal, shutdown or ``node.finished``;
    ``node.exit_code``."""
    while rclpy.ok() and not _STOP.is_set() and not getattr(node, "finished", False):
        executor.spin_once(timeout_sec=_SPIN_TIMEOUT)
    return getattr(node, "exit_code", 0)


def run_node(factory, args=None, name="node", body=spin_until_finished,
             executor_class=EventsExecutor):
    """Create the node with ``factory()``, run ``body(node, executor)``; return the exit code.

    A SwqaError (invalid parameter, failed design) raised while creating the node is
    printed with the parameter's name and gives exit code 2. SIGINT and SIGTERM set
    ``stop_requested()`` (rclpy's own handlers would shut the context down at once, before
    the node could flush what it published): the body ends, every publisher waits for its
    readers' acknowledgements, the node's ``close()`` runs, then it is destroyed.
    """
    use_project_dds_profile()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    signal.signal(signal.SIGINT, _on_signal)
    signal.signal(signal.SIGTERM, _on_signal)
    node = None
    code = 0
    try:
        node = factory()
        executor = executor_class()
        executor.add_node(node)
        code = body(node, executor) or 0
    except SwqaError as exc:
        print(f"[{name}] error: {exc}", file=sys.stderr, flush=True)
        code = ExitCode.BAD_INPUT
    except (KeyboardInterrupt, ExternalShutdownException):
        code = 0
    finally:
        if node is not None:
            _flush_publishers(node)
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
    return int(code)


def run_loop_nodes(factories, args=None, name="node"):
    """Build loop nodes (swqa_graph.container) with ``factory(wakeup=..., **options)`` on one
    Wakeup and run them in one NodeLoop; the exit code (the first non-zero of the nodes').

    One factory is a node run alone (``ros2 run``); several are nodes composed in one
    process. Errors and signals as ``run_node``: a SwqaError while building a node gives
    one line naming it and exit 2; SIGINT and SIGTERM end the loop, then every node stops
    (in order), every publisher waits for its readers' acknowledgements, every node's
    ``close()`` runs, and the nodes are destroyed.
    """
    from swqa_graph.container import NodeLoop
    from swqa_graph.rcl_reader import Wakeup
    use_project_dds_profile()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    signal.signal(signal.SIGINT, _on_signal)
    signal.signal(signal.SIGTERM, _on_signal)
    nodes = []
    wakeup = Wakeup()
    code = 0
    try:
        for factory in factories:
            nodes.append(factory(wakeup=wakeup))
        executor = EventsExecutor()
        for node in nodes:
            executor.add_node(node)
        code = NodeLoop(nodes, executor, wakeup, stop_requested).run()
    except SwqaError as exc:
        print(f"[{name}] error: {exc}", file=sys.stderr, flush=True)
        code = ExitCode.BAD_INPUT
    except (KeyboardInterrupt, ExternalShutdownException):
        code = 0
    finally:
        for node in nodes:
            _flush_publishers(node)
        for node in nodes:
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
        wakeup.close()
    return int(code)


def loop_main(factory, name, args=None):
    """Entry point of a loop node run alone: ``run_loop_nodes``, then ``exit_now``."""
    exit_now(run_loop_nodes([factory], args=args, name=name))


def _flush_publishers(node, timeout=FLUSH_TIMEOUT):
    """Wait until every reliable reader has acknowledged what the node published: a
    writer destroyed earlier takes its unacknowledged samples with it (the last state of
    a run, say, which the recorder must still get). A reader that is gone or never acks
    costs at most ``timeout`` seconds in all, not per publisher (a killed recorder's
    readers stay matched until their lease ends, and each publisher waited its own
    ``timeout`` for them)."""
    if not rclpy.ok():
        return
    end = time.monotonic() + timeout
    for publisher in list(node.publishers):
        left = end - time.monotonic()
        if left <= 0.0:
            break
        try:
            publisher.wait_for_all_acked(Duration(seconds=left))
        except Exception:   # noqa: BLE001  a publisher being torn down: nothing to flush
            pass


def main_wrapper(factory, name, **options):
    """Entry point of a node: ``run_node``, then ``exit_now`` with its exit code."""
    exit_now(run_node(factory, name=name, **options))


def exit_now(code):
    """End the process once the node is cleaned up: flush the output and leave without
    the interpreter's teardown, which took 0.25 s here (module finalization and the
    middleware's static objects) and is on the critical path of every run's shutdown.
    Everything that must outlive the process (the bag, the logs, the readers'
    acknowledgements) is done by then."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(int(code))
