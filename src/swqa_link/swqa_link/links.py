"""The links ``swqa-run --link`` inserts into the graph (ROS-free): syntax, wiring, judging.

    swqa-run S2 --link measured:delay_ticks=2                              # lock-step
    swqa-run S2 --realtime --link measured:delay=0.01,jitter=0.002,loss=0.05
    swqa-run S2 --realtime --link command:delay=0.005,jitter=0.005,reorder=true

``NAME:KEY=VALUE,...``. NAME is the link: ``measured``, the measured state on its way from
the plant to the controller (the controller reads /swqa/link/measured_state), or
``command``, the command on its way from the controller to the plant (the plant reads
/swqa/link/command); a relay (swqa_link link_relay) bridges the plant's or controller's
topic to the link's. The keys are the relay's parameters: in lock-step ``delay_ticks``
[ticks]; in real time ``delay`` and ``jitter`` [s] and ``reorder`` (true/false); in both
``loss`` (probability, 0..1) and ``seed`` (default 0 on the measured link and 1 on the
command link, so the two lose independently).

Judging: the relay's counts must add up (received = delivered + dropped, nothing left in
flight or malformed, all the input topic's messages received) and it must lose or reorder
only when asked. A link asked to lose or reorder explains the gaps it makes downstream
(its own topic; behind the measured link the controller's commands and statuses, which
answer only what arrives) and the plant's rejection of the commands it reordered: those
are reported, not failures.
"""

from dataclasses import dataclass

from swqa_core.schema import unknown_value
from swqa_graph import names

__all__ = ["LINKS", "Link", "LinkSpec", "parse_links", "explained_topics",
           "explained_rejections", "link_failures", "link_summary_lines"]


@dataclass(frozen=True)
class Link:
    name: str
    input: str              # the topic the relay reads
    output: str             # the topic the reader is remapped to
    reader: str             # the node remapped: "controller" or "plant"
    downstream: tuple       # recorded topics whose messages answer the link's deliveries
    seed: int               # default seed


LINKS = {
    "measured": Link("measured", names.MEASURED_STATE, "/swqa/link/measured_state",
                     "controller", (names.COMMAND, names.STATUS), 0),
    "command": Link("command", names.COMMAND, "/swqa/link/command", "plant", (), 1),
}

_KEYS = {"lock_step": {"delay_ticks": int, "loss": float, "seed": int},
         "realtime": {"delay": float, "jitter": float, "loss": float, "reorder": bool,
                      "seed": int}}
_OTHER_MODE = {"lock_step": "delay and jitter [s] and reorder need --realtime; in lock-step "
                            "the delay is delay_ticks=K",
               "realtime": "delay_ticks is for lock-step; in real time the delay is "
                           "delay=SECONDS"}


def _value(kind, text):
    if kind is bool:
        if text.lower() not in ("true", "false", "1", "0"):
            raise ValueError("expected true or false")
        return text.lower() in ("true", "1")
    return kind(text)


def _text(value):
    """A parameter value as ROS and the user write it (true, not True)."""
    return str(value).lower() if isinstance(value, bool) else str(value)


@dataclass(frozen=True)
class LinkSpec:
    """One ``--link``: the link and the relay parameters given for it."""

    link: Link
    params: dict
    realtime: bool

    @property
    def lossy(self):
        """Asked to lose or reorder: the gaps it makes are expected."""
        return self.params.get("loss", 0.0) > 0.0 or self.params.get("reorder", False)

    @property
    def label(self):
        given = ", ".join(f"{k}={_text(v)}" for k, v in self.params.items() if k != "seed")
        return f"{self.link.name} ({given or 'no delay'}; seed {self.seed})"

    @property
    def seed(self):
        return self.params.get("seed", self.link.seed)

    def relay_args(self):
        """The relay's --ros-args."""
        params = {"input": self.link.input, "output": self.link.output,
                  "type": names.GRAPH_TOPICS[self.link.input],
                  "mode": "realtime" if self.realtime else "lock_step",
                  **self.params, "seed": self.seed}
        args = ["-r", f"__node:=swqa_link_{self.link.name}"]
        for key, value in params.items():
            args += ["-p", f"{key}:={_text(value)}"]
        return args

    def remap(self):
        """The reader's --ros-args: read the link's topic instead."""
        return ["-r", f"{self.link.input}:={self.link.output}"]


def parse_links(texts, realtime):
    """LinkSpecs of the ``--link`` arguments; ValueError naming the bad one."""
    specs = {}
    mode = "realtime" if realtime else "lock_step"
    for text in texts:
        name, _, body = text.partition(":")
        if name not in LINKS:
            raise ValueError(unknown_value(f"--link {text}: link {name!r}", LINKS)
                             + " (NAME:KEY=VALUE,...)")
        if name in specs:
            raise ValueError(f"--link {text}: link {name} given twice")
        params = {}
        for item in filter(None, body.split(",")):
            key, sep, value = item.partition("=")
            if not sep:
                raise ValueError(f"--link {text}: {item!r}: expected KEY=VALUE")
            if key not in _KEYS[mode]:
                if any(key in keys for keys in _KEYS.values()):
                    raise ValueError(f"--link {text}: {key}: {_OTHER_MODE[mode]}")
                raise ValueError(unknown_value(f"--link {text}: {key}", _KEYS[mode]))
            try:
                params[key] = _value(_KEYS[mode][key], value)
            except ValueError as exc:
                raise ValueError(f"--link {text}: {key}={value}: {exc}") from None
        if not 0.0 <= params.get("loss", 0.0) <= 1.0:
            raise ValueError(f"--link {text}: loss must be in [0, 1]")
        if min(params.get("delay", 0.0), params.get("jitter", 0.0), params.get(
                "delay_ticks", 0), params.get("seed", 0)) < 0:
            raise ValueError(f"--link {text}: delays, jitter and seed must be >= 0")
        if params.get("jitter", 0.0) > params.get("delay", 0.0):
            raise ValueError(f"--link {text}: jitter must not exceed delay")
        specs[name] = LinkSpec(LINKS[name], params, realtime)
    return list(specs.values())


def explained_topics(specs):
    """Recorded topics whose gaps a lossy link explains: its own and those downstream."""
    return {t for s in specs if s.lossy for t in (s.link.output, *s.link.downstream)}


def explained_rejections(specs, reports):
    """Plant rejections the command link explains: each command it delivered after a
    newer one answers no current state any more."""
    return sum(reports.get(s.link.name, {}).get("reordered", 0) for s in specs
               if s.link.name == "command" and s.lossy)


def link_failures(spec, report, counts):
    """Failures of one relay, from its report and the message ``counts`` of the bag."""
    name = f"link {spec.link.name}"
    if report is None:
        return [f"{name} gave no report"]
    if not report["connected"]:
        return [f"{name}: the relay never connected {spec.link.input} to {spec.link.output}"]
    failures = []
    if report["received"] != counts.get(spec.link.input, 0):
        failures.append(f"{name}: received {report['received']} of the "
                        f"{counts.get(spec.link.input, 0)} messages of {spec.link.input}")
    if report["received"] != report["delivered"] + report["dropped"] or report["pending"]:
        failures.append(f"{name}: {report['received']} received, {report['delivered']} "
                        f"delivered, {report['dropped']} dropped, {report['pending']} pending")
    if report["malformed"]:
        failures.append(f"{name}: {report['malformed']} malformed messages not relayed")
    if report["dropped"] and not spec.params.get("loss"):
        failures.append(f"{name}: {report['dropped']} messages lost, no loss asked")
    if report["reordered"] and not spec.params.get("reorder"):
        failures.append(f"{name}: {report['reordered']} messages reordered, no reorder asked")
    return failures


def link_summary_lines(spec, report):
    """The relay's lines of the run's summary."""
    lines = [f"link {spec.label}"]
    if report is None:
        return lines
    lines.append(f"  {'received / delivered / dropped / reordered':44s} {report['received']} / "
                 f"{report['delivered']} / {report['dropped']} / {report['reordered']}")
    if "delay_p50" in report:
        lines.append(f"  {'delay at the relay p50 / p99 / max':44s} "
                     f"{report['delay_p50'] * 1e3:.3f} / {report['delay_p99'] * 1e3:.3f} / "
                     f"{report['delay_max'] * 1e3:.3f} ms")
    return lines
