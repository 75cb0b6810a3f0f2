"""A ROS_DOMAIN_ID of a run's own: leased with a lock file against our other runs, and
checked free of anyone else's DDS participants before use (ROS-free).

Who is on a domain: every DDS participant binds UDP ports of its domain's range (RTPS
port mapping: 7400 + 250 d, plus 10 + 2 i for participant i), so a socket bound in that
range on this host means a participant of someone's is there. This reads
/proc/net/udp{,6}: instant and complete for the host, where asking the ROS graph must
wait for discovery (measured here: usually under 0.05 s, but up to 2.7 s in 1 run of 10,
because a participant may answer only with its periodic announcement), and a domain
that only looked empty would be shared. The lock file closes the window between the
check and our nodes' start for our own runs.
"""

import fcntl
import os
from contextlib import contextmanager
from pathlib import Path

__all__ = ["domain_lease", "participant_ports", "DomainBusy", "DOMAINS", "port_range"]

_LOCK_DIR = Path(os.environ.get("SWQA_DOMAIN_LOCK_DIR", "/tmp/swqa_sil_domains"))


def _domains():
    """The domains a run leases: SWQA_DOMAINS="first-last", else 11..100 (0, everyone's
    default, is never leased)."""
    first, _, last = os.environ.get("SWQA_DOMAINS", "11-100").partition("-")
    return range(int(first), int(last or first) + 1)


DOMAINS = _domains()
_PORT_BASE, _DOMAIN_GAIN, _PORTS_PER_DOMAIN = 7400, 250, 250


class DomainBusy(RuntimeError):
    """No domain could be leased, or an explicitly chosen one is in use by our own run."""


def port_range(domain):
    """The UDP ports [first, last] DDS participants of ``domain`` bind."""
    first = _PORT_BASE + _DOMAIN_GAIN * domain
    return first, first + _PORTS_PER_DOMAIN - 1


def participant_ports(domain):
    """Bound UDP ports of ``domain``'s range on this host (empty: nobody is there)."""
    first, last = port_range(domain)
    ports = set()
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            port = int(line.split()[1].rsplit(":", 1)[1], 16)
            if first <= port <= last:
                ports.add(port)
    return sorted(ports)


def _lock(domain):
    _LOCK_DIR.mkdir(parents=True, exist_ok=True)
    handle = open(_LOCK_DIR / f"domain_{domain}.lock", "w")
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        handle.close()
        return None
    return handle


@contextmanager
def domain_lease(domain=None, report=None):
    """Yield a ROS_DOMAIN_ID for one run, released on exit.

    ``domain`` given (``--domain``, an explicit ROS_DOMAIN_ID): that one is used, even if
    someone is on it (the user chose it, perhaps to watch), unless another run of ours
    holds it (DomainBusy). Otherwise the first domain of DOMAINS, in order, that no run
    of ours holds and no participant uses.
    ``report(text)`` hears about each domain skipped and why.
    """
    if domain is not None:
        handle = _lock(domain)
        if handle is None:
            raise DomainBusy(f"ROS_DOMAIN_ID {domain} is in use by another run of swqa_sil")
        try:
            yield domain
        finally:
            handle.close()
        return
    for candidate in DOMAINS:
        handle = _lock(candidate)
        if handle is None:
            continue
        ports = participant_ports(candidate)
        if ports:
            handle.close()
            if report is not None:
                report(f"ROS_DOMAIN_ID {candidate} skipped: DDS participants of someone else "
                       f"are on it (UDP ports {', '.join(map(str, ports[:4]))})")
            continue
        try:
            yield candidate
        finally:
            handle.close()
        return
    raise DomainBusy(f"no free ROS_DOMAIN_ID in {DOMAINS.start}..{DOMAINS.stop - 1}")
