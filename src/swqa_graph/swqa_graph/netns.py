"""Two "hosts" on one machine: a pair of Linux network namespaces joined by one veth pair
(ROS-free; iproute2's ``ip``, run as root).

Each namespace has its ``lo`` up and one end of the veth pair, named ``lan0`` in both,
with an address of a /30 chosen by the caller; there is no other interface and no route
beyond that /30, so what runs inside reaches the other namespace and nothing else. A
command runs in a namespace with ``ip netns exec NS ...``, which enters the namespace and
then execs the command: the process id is the command's own, so signals reach it
directly.

Names are ``<prefix>_<pid>_<n>_a`` / ``_b`` (``pid``: the creating process, ``n``: a
counter of that process), so parallel runs never collide, and namespaces an earlier run
left behind (it was killed before its clean-up) are recognised by their prefix and a
dead creator: ``remove_leftovers`` stops the processes still inside them and deletes
them. Deleting a namespace deletes its end of the veth pair and with it the other end.

    with two_hosts() as lan:                 # NetnsUnavailable when it cannot be done
        subprocess.run(lan.a.argv(["my", "command"]))
        lan.a.udp_sockets(), lan.b.link_stats()
"""

import ipaddress
import itertools
import json
import os
import shutil
import signal
import subprocess
import time
from contextlib import contextmanager
from dataclasses import dataclass

__all__ = ["PREFIX", "IFNAME", "NetnsUnavailable", "Host", "TwoHosts", "two_hosts",
           "unavailable_reason", "namespaces", "namespace_pids", "remove_namespace",
           "remove_leftovers"]

PREFIX = "swqa2h"
IFNAME = "lan0"              # the veth end in each namespace
_IP_TIMEOUT = 10.0           # [s] any single ip command
_counter = itertools.count()


class NetnsUnavailable(RuntimeError):
    """Network namespaces cannot be created here (not root, no ``ip``, or the kernel or
    container refuses); ``str()`` says why."""


def _ip(*args, check=True):
    proc = subprocess.run(["ip", *args], capture_output=True, text=True, timeout=_IP_TIMEOUT)
    if check and proc.returncode != 0:
        raise RuntimeError(f"ip {' '.join(args)}: {proc.stderr.strip() or proc.returncode}")
    return proc


def unavailable_reason():
    """Why namespaces cannot be created here without trying (None: worth trying)."""
    if shutil.which("ip") is None:
        return "no `ip` command (iproute2) on PATH"
    if os.geteuid() != 0:
        return f"not root (euid {os.geteuid()}): `ip netns add` needs CAP_SYS_ADMIN"
    return None


def namespaces():
    """Names of the named network namespaces (``ip netns list``)."""
    out = _ip("netns", "list", check=False).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def namespace_pids(name):
    """Ids of the processes inside namespace ``name`` (empty if there is none)."""
    out = _ip("netns", "pids", name, check=False).stdout
    return [int(p) for p in out.split() if p.isdigit()]


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_namespace(name, grace=5.0):
    """Stop what still runs inside ``name`` (SIGKILL, by process id: only processes inside
    this namespace, which only its creator starts) and delete it; a list of problems."""
    problems = []
    pids = namespace_pids(name)
    for pid in pids:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    end = time.monotonic() + grace
    while pids and time.monotonic() < end:
        pids = [p for p in namespace_pids(name) if _alive(p)]
        if pids:
            time.sleep(0.02)
    if pids:
        problems.append(f"{name}: processes {pids} still inside after SIGKILL")
    proc = _ip("netns", "delete", name, check=False)
    if proc.returncode != 0 and name in namespaces():
        problems.append(f"{name}: ip netns delete: {proc.stderr.strip()}")
    return problems


def _creator(name, prefix):
    """The creating process id encoded in a namespace name of ``prefix``, or None."""
    parts = name.split("_")
    if len(parts) != 4 or parts[0] != prefix or not parts[1].isdigit():
        return None
    return int(parts[1])


def remove_leftovers(prefix=PREFIX):
    """Delete namespaces of ``prefix`` whose creator is dead (an earlier run that was
    killed), with what still runs inside them; the names removed. Namespaces of a live
    creator (a run in parallel) are left alone."""
    removed = []
    for name in namespaces():
        pid = _creator(name, prefix)
        if pid is not None and pid != os.getpid() and not _alive(pid):
            remove_namespace(name)
            removed.append(name)
    return removed


@dataclass(frozen=True)
class Host:
    """One namespace: its name, its address on the veth pair, the prefix length."""

    name: str
    address: str
    prefixlen: int
    ifname: str = IFNAME

    def argv(self, command):
        """``command`` (a list) run inside this namespace."""
        return ["ip", "netns", "exec", self.name, *[str(c) for c in command]]

    def run(self, *command, timeout=_IP_TIMEOUT):
        """Run ``command`` inside the namespace; its CompletedProcess (text output)."""
        return subprocess.run(self.argv(command), capture_output=True, text=True,
                              timeout=timeout)

    def pids(self):
        return namespace_pids(self.name)

    def udp_sockets(self):
        """Bound UDP sockets inside the namespace: [(local address, port)], IPv4 and
        IPv6 (/proc/net/udp{,6} as seen from inside)."""
        out = self.run("cat", "/proc/net/udp", "/proc/net/udp6").stdout
        sockets = []
        for line in out.splitlines():
            fields = line.split()
            if len(fields) < 2 or ":" not in fields[1] or fields[0] == "sl":
                continue
            addr, port = fields[1].rsplit(":", 1)
            sockets.append((_proc_address(addr), int(port, 16)))
        return sockets

    def link_stats(self):
        """Packet and byte counters of this namespace's veth end:
        {"rx": {"packets", "bytes", ...}, "tx": {...}}."""
        out = _ip("-n", self.name, "-s", "-j", "link", "show", "dev", self.ifname).stdout
        stats = json.loads(out)[0]["stats64"]
        return {"rx": stats["rx"], "tx": stats["tx"]}


def _proc_address(hex_addr):
    """An address of /proc/net/udp (hex, host byte order in 32-bit words) as text."""
    raw = bytes.fromhex(hex_addr)
    words = b"".join(raw[i:i + 4][::-1] for i in range(0, len(raw), 4))
    return str(ipaddress.ip_address(words))


@dataclass(frozen=True)
class TwoHosts:
    """Two namespaces joined by one veth pair: ``a`` and ``b``."""

    a: Host
    b: Host

    @property
    def hosts(self):
        return (self.a, self.b)


@contextmanager
def two_hosts(subnet="10.231.0.0/30", prefix=PREFIX):
    """Create two namespaces joined by a veth pair on ``subnet`` (the first two host
    addresses, ``a`` then ``b``), yield a TwoHosts, and delete both at the end, also on
    an exception (processes still inside are killed first). Leftovers of an earlier,
    killed run of ``prefix`` are removed first. NetnsUnavailable when namespaces, a veth
    pair or ``ip netns exec`` cannot be had here; RuntimeError if the clean-up fails."""
    reason = unavailable_reason()
    if reason:
        raise NetnsUnavailable(reason)
    net = ipaddress.ip_network(subnet)
    first, second = itertools.islice(net.hosts(), 2)
    remove_leftovers(prefix)
    base = f"{prefix}_{os.getpid()}_{next(_counter)}"
    lan = TwoHosts(Host(f"{base}_a", str(first), net.prefixlen),
                   Host(f"{base}_b", str(second), net.prefixlen))
    created = []
    try:
        for host in lan.hosts:
            proc = _ip("netns", "add", host.name, check=False)
            if proc.returncode != 0:
                raise NetnsUnavailable(f"ip netns add {host.name}: {proc.stderr.strip()}")
            created.append(host.name)
        # Both ends are created inside their namespaces: nothing ever appears outside.
        proc = _ip("link", "add", IFNAME, "netns", lan.a.name, "type", "veth",
                   "peer", "name", IFNAME, "netns", lan.b.name, check=False)
        if proc.returncode != 0:
            raise NetnsUnavailable(f"ip link add ... type veth: {proc.stderr.strip()}")
        proc = lan.a.run("true")
        if proc.returncode != 0:
            raise NetnsUnavailable(f"ip netns exec: {proc.stderr.strip()}")
        for host in lan.hosts:
            _ip("-n", host.name, "addr", "add", f"{host.address}/{host.prefixlen}",
                "dev", host.ifname)
            _ip("-n", host.name, "link", "set", "lo", "up")
            _ip("-n", host.name, "link", "set", host.ifname, "up")
        _wait_for_carrier(lan)
        yield lan
    except BaseException:
        for name in created:          # best effort: the error that got us here comes first
            remove_namespace(name)
        raise
    problems = [p for name in created for p in remove_namespace(name)]
    if problems:
        raise RuntimeError("; ".join(problems))


def _wait_for_carrier(lan, timeout=5.0):
    """Poll until both veth ends are up with a carrier and their addresses usable (not
    tentative); RuntimeError after ``timeout``."""
    end = time.monotonic() + timeout
    while True:
        ready = []
        for host in lan.hosts:
            out = _ip("-n", host.name, "-j", "addr", "show", "dev", host.ifname).stdout
            info = json.loads(out)[0]
            up = "LOWER_UP" in info.get("flags", []) and info.get("operstate") == "UP"
            addrs = [a for a in info.get("addr_info", []) if a.get("local") == host.address
                     and not a.get("tentative")]
            ready.append(up and bool(addrs))
        if all(ready):
            return
        if time.monotonic() > end:
            raise RuntimeError(f"veth pair of {lan.a.name}/{lan.b.name} not up after "
                               f"{timeout:g} s")
        time.sleep(0.02)
