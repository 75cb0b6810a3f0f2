"""Run one node: rclpy init, spin with the events executor, clean shutdown.

The events executor is about twice as fast as the single-threaded one for lock-step
ping-pong here, but its ``spin()`` busy-loops and ignores signals: it is driven with
``spin_once(timeout_sec=...)`` in a loop instead.
"""

import os
import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.signals import SignalHandlerOptions

from swqa_core.errors import SwqaError
from swqa_graph.exit_codes import ExitCode
from swqa_graph.processes import project_dds_profile

__all__ = ["run_node", "spin_until_finished", "main_wrapper", "use_project_dds_profile"]


def use_project_dds_profile():
    """Point Fast DDS at config/fastdds.xml (short reliability timers) unless the user chose
    a profile file already. Must run before rclpy.init()."""
    path = project_dds_profile()
    if path and "FASTRTPS_DEFAULT_PROFILES_FILE" not in os.environ:
        os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = path


def spin_until_finished(node, executor):
    """The default body: spin until shutdown or ``node.finished``; ``node.exit_code``."""
    while rclpy.ok() and not getattr(node, "finished", False):
        executor.spin_once(timeout_sec=0.05)
    return getattr(node, "exit_code", 0)


def run_node(factory, args=None, name="node", body=spin_until_finished,
             executor_class=EventsExecutor, ros_signal_handlers=True):
    """Create the node with ``factory()``, run ``body(node, executor)``; return the exit code.

    A SwqaError (invalid parameter, failed design) raised while creating the node is
    printed with the parameter's name and gives exit code 2. With
    ``ros_signal_handlers=False`` rclpy leaves SIGINT/SIGTERM to ``body``. The node's
    ``close()``, if any, runs before it is destroyed.
    """
    use_project_dds_profile()
    rclpy.init(args=args, signal_handler_options=(
        SignalHandlerOptions.ALL if ros_signal_handlers else SignalHandlerOptions.NO))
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
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
    return int(code)


def main_wrapper(factory, name, **options):
    """Entry-point helper: ``sys.exit(run_node(factory, name=name, **options))``. rclpy's
    own handlers turn SIGINT and SIGTERM into a context shutdown, which ends the loop."""
    sys.exit(run_node(factory, name=name, **options))
