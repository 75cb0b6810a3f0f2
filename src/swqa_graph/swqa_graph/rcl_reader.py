"""Raw subscriptions taken through rcl, outside any executor: each message comes with
who sent it (the publisher's GID) and its timestamps, and a loop of the node's own waits
for all of them on one semaphore.

Why: the plant must apply commands of exactly one controller, and ignore (and count) a
second publisher of the command topic. rclpy 7.1 (Jazzy) hands a callback the message
and its timestamps but not the publisher's GID, which rmw has in ``rmw_message_info_t``.
A ``RawReader`` takes its messages itself through rcl (``rcl_take_serialized_message``,
by ctypes), so each comes with ``publisher_gid``; the GIDs of the graph's publishers
(``Node.get_publishers_info_by_topic``) are the same 16 bytes. The recorder reads every
topic this way too: without an executor's wait set to rebuild at every wake-up, it takes
a message for a fraction of the cost (bench/record.py).

Waking up: rcl calls ``rcl_subscription_set_on_new_message_callback``'s callback from a
middleware thread. The callback is libc's ``sem_post`` on a ``Wakeup`` semaphore (its
first argument is the user data, the semaphore; the count argument is ignored), so no
Python runs on that thread and no lock is shared with it. ``Wakeup.wait(deadline)``
blocks in ``sem_clockwait`` on CLOCK_MONOTONIC with the GIL released; several readers
may share one Wakeup. A lock-step round trip through a RawReader is as fast as through
the events executor (bench/sil.py).

The subscription itself is a plain rcl subscription of the node (``_rclpy.Subscription``,
not added to the node's executor), so it is in the graph like any other: publishers match
it, ``count_subscribers`` counts it. Tied to rclpy 7.1 / rmw of Jazzy (RMW_GID_STORAGE_SIZE
16); the message types of rcl, rmw and rcutils are mirrored below.
"""

import ctypes
import os
import time

from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.type_support import check_is_valid_msg_type

__all__ = ["RawReader", "Wakeup", "endpoint_gid"]

_GID_SIZE = 16


class _Allocator(ctypes.Structure):
    _fields_ = [("allocate", ctypes.c_void_p), ("deallocate", ctypes.c_void_p),
                ("reallocate", ctypes.c_void_p), ("zero_allocate", ctypes.c_void_p),
                ("state", ctypes.c_void_p)]


class _Uint8Array(ctypes.Structure):          # rcutils_uint8_array_t = rcl_serialized_message_t
    _fields_ = [("buffer", ctypes.POINTER(ctypes.c_uint8)), ("buffer_length", ctypes.c_size_t),
                ("buffer_capacity", ctypes.c_size_t), ("allocator", _Allocator)]


class _Gid(ctypes.Structure):                 # rmw_gid_t
    _fields_ = [("implementation_identifier", ctypes.c_char_p),
                ("data", ctypes.c_uint8 * _GID_SIZE)]


class _MessageInfo(ctypes.Structure):         # rmw_message_info_t
    _fields_ = [("source_timestamp", ctypes.c_int64), ("received_timestamp", ctypes.c_int64),
                ("publication_sequence_number", ctypes.c_uint64),
                ("reception_sequence_number", ctypes.c_uint64), ("publisher_gid", _Gid),
                ("from_intra_process", ctypes.c_bool)]


class _Timespec(ctypes.Structure):
    _fields_ = [("tv_sec", ctypes.c_long), ("tv_nsec", ctypes.c_long)]


_CALLBACK = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_size_t)
_LIBS = {}


def _libs():
    if not _LIBS:
        def load(name):
            for folder in (os.environ.get("VIRTUAL_ENV", ""), os.environ.get("AMENT_PREFIX_PATH",
                                                                              "").split(":")[-1]):
                path = os.path.join(folder, "lib", name)
                if folder and os.path.exists(path):
                    return ctypes.CDLL(path)
            return ctypes.CDLL(name)      # an apt install: on the loader's path
        rcl, rcutils, libc = load("librcl.so"), load("librcutils.so"), ctypes.CDLL(None)
        rcutils.rcutils_get_default_allocator.restype = _Allocator
        rcutils.rcutils_uint8_array_init.argtypes = [ctypes.POINTER(_Uint8Array), ctypes.c_size_t,
                                                     ctypes.POINTER(_Allocator)]
        rcutils.rcutils_uint8_array_fini.argtypes = [ctypes.POINTER(_Uint8Array)]
        rcl.rcl_take_serialized_message.argtypes = [ctypes.c_void_p, ctypes.POINTER(_Uint8Array),
                                                    ctypes.POINTER(_MessageInfo), ctypes.c_void_p]
        rcl.rcl_subscription_set_on_new_message_callback.argtypes = [
            ctypes.c_void_p, _CALLBACK, ctypes.c_void_p]
        libc.sem_init.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_uint]
        libc.sem_clockwait.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.POINTER(_Timespec)]
        libc.sem_trywait.argtypes = [ctypes.c_void_p]
        libc.sem_destroy.argtypes = [ctypes.c_void_p]
        _LIBS.update(rcl=rcl, rcutils=rcutils, libc=libc,
                     post=_CALLBACK(ctypes.cast(libc.sem_post, ctypes.c_void_p).value))
    return _LIBS


def endpoint_gid(info):
    """The 16-byte GID of a TopicEndpointInfo, as the reader reports publishers'."""
    return bytes(info.endpoint_gid[:_GID_SIZE])


class Wakeup:
    """A semaphore the middleware posts when a message arrives for any reader using it."""

    def __init__(self):
        libs = _libs()
        self._sem = ctypes.create_string_buffer(64)          # sem_t is 32 bytes here
        if libs["libc"].sem_init(self._sem, 0, 0) != 0:
            raise OSError(ctypes.get_errno(), "sem_init failed")
        self._timespec = _Timespec()
        self.pointer = ctypes.cast(self._sem, ctypes.c_void_p)

    def wait(self, deadline):
        """Block until a message may have arrived or ``deadline`` (time.monotonic) passed;
        True if woken by a message.

        Woken, it also consumes the posts of every other message that arrived meanwhile:
        the caller takes all that is waiting before it waits again, so those posts would
        only wake it to find nothing (a composed lock-step tick brings several messages,
        and each empty pass takes once from every reader). A message that arrives after
        this returns posts anew, so none is left unseen."""
        ns = max(int(deadline * 1e9), 0)
        self._timespec.tv_sec, self._timespec.tv_nsec = divmod(ns, 1_000_000_000)
        libc = _LIBS["libc"]
        if libc.sem_clockwait(self._sem, time.CLOCK_MONOTONIC, ctypes.byref(self._timespec)):
            return False
        while libc.sem_trywait(self._sem) == 0:
            pass
        return True

    def close(self):
        _LIBS["libc"].sem_destroy(self._sem)


class RawReader:
    """Serialized messages of ``topic`` with their publisher's GID and timestamps.

    ``take()`` returns ``(cdr bytes, gid bytes, received_ns, source_ns)`` or None; the
    middleware posts ``wakeup`` (a Wakeup, shared or the reader's own) when a message
    arrives, and ``wait(deadline)`` waits on it.
    """

    def __init__(self, node, msg_type, topic, qos, wakeup=None):
        libs = _libs()
        check_is_valid_msg_type(msg_type)
        self.topic = topic
        self._node = node
        self._own_wakeup = wakeup is None
        self.wakeup = Wakeup() if wakeup is None else wakeup
        with node.handle:
            self._sub = _rclpy.Subscription(node.handle, msg_type, topic, qos.get_c_qos_profile())
        self._buffer = _Uint8Array()
        allocator = libs["rcutils"].rcutils_get_default_allocator()
        if libs["rcutils"].rcutils_uint8_array_init(ctypes.byref(self._buffer), 1024,
                                                    ctypes.byref(allocator)) != 0:
            raise MemoryError("cannot allocate the serialized-message buffer")
        self._info = _MessageInfo()
        with self._sub:
            libs["rcl"].rcl_subscription_set_on_new_message_callback(
                self._sub.pointer, libs["post"], self.wakeup.pointer)
        self._closed = False

    def wait(self, deadline):
        """Block until a message may have arrived or ``deadline`` (time.monotonic) passed."""
        return self.wakeup.wait(deadline)

    def take(self):
        """The next message as (bytes, publisher gid, received_ns, source_ns), or None."""
        with self._sub:
            ret = _LIBS["rcl"].rcl_take_serialized_message(
                self._sub.pointer, ctypes.byref(self._buffer), ctypes.byref(self._info), None)
        if ret != 0:                  # RCL_RET_SUBSCRIPTION_TAKE_FAILED: nothing there
            return None
        info = self._info
        data = ctypes.string_at(self._buffer.buffer, self._buffer.buffer_length)
        return (data, bytes(info.publisher_gid.data), info.received_timestamp,
                info.source_timestamp)

    def publishers(self):
        """[(gid, "namespace/node")] of the publishers the graph knows on the topic."""
        out = []
        for info in self._node.get_publishers_info_by_topic(self.topic):
            ns = info.node_namespace.rstrip("/")
            out.append((endpoint_gid(info), f"{ns}/{info.node_name}"))
        return out

    def publisher_count(self):
        with self._sub:
            return self._sub.get_publisher_count()

    def close(self):
        if self._closed:
            return
        self._closed = True
        libs = _LIBS
        with self._sub:
            libs["rcl"].rcl_subscription_set_on_new_message_callback(
                self._sub.pointer, _CALLBACK(), None)
        self._sub.destroy_when_not_in_use()
        libs["rcutils"].rcutils_uint8_array_fini(ctypes.byref(self._buffer))
        if self._own_wakeup:
            self.wakeup.close()
