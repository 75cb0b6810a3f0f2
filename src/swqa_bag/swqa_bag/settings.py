"""The recorder's and the player's parameters, as schema sections: declared once here,
declared as ROS parameters by the loop of swqa_graph.parameters, checked by the schema.
ROS-free."""

from dataclasses import dataclass

from swqa_core.schema import ConstraintError, param
from swqa_graph import names

from .bag_writer import COMPRESSIONS

__all__ = ["RecorderSettings", "PlayerSettings", "PLAYER_MODES"]

PLAYER_MODES = ("timed", "lock_step")
_REPORT = "file the node writes its report to (JSON) when it ends; '' for none"


@dataclass(frozen=True)
class RecorderSettings:
    """``recorder``'s parameters."""

    bag: str = param("", "", "output bag directory (created; must not exist); required")
    topics: list = param(tuple(names.GRAPH_TOPICS), "", "topics to record (default: every "
                         "topic of the graph), absolute names")
    chunk_size: int = param(64 * 1024, "bytes", "MCAP chunk size: the most a SIGKILL can "
                            "lose", ge=1024)
    compression: str = param("lz4", "", "chunk compression", choices=tuple(COMPRESSIONS))
    flush_period: float = param(0.5, "s", "a chunk is closed at least this often", gt=0.0)
    drain_idle: float = param(0.05, "s", "on stop, quiet time that ends the drain", ge=0.0)
    drain_max: float = param(5.0, "s", "on stop, longest drain", gt=0.0)
    batch_period: float = param(0.01, "s", "once recording, wait this long after a take "
                                "before the next: one wake-up per batch, not per message "
                                "(0: take each message as it comes); at most flush_period "
                                "and 1 s", ge=0.0, le=1.0)
    report: str = param("", "", _REPORT)

    def __post_init__(self):
        if not self.bag:
            raise ConstraintError("bag is required (the output bag directory)", ("bag",))
        if not self.topics or any(not t.startswith("/") for t in self.topics):
            raise ConstraintError(f"topics = {list(self.topics)}: must list absolute topic "
                                  f"names", ("topics",))
        if self.batch_period > self.flush_period:
            raise ConstraintError(f"batch_period ({self.batch_period:g} s) must not exceed "
                                  f"flush_period ({self.flush_period:g} s)",
                                  ("batch_period", "flush_period"))


@dataclass(frozen=True)
class PlayerSettings:
    """``player``'s parameters."""

    bag: str = param("", "", "bag directory (or .mcap file) to play; required")
    mode: str = param("timed", "", "timed: the recorded intervals scaled by rate; "
                      "lock_step: after each message, wait for every reliable subscriber's "
                      "acknowledgement", choices=PLAYER_MODES)
    rate: float = param(1.0, "-", "playback speed factor in timed mode", gt=0.0)
    topics: list = param((), "", "topics to play (empty: every topic but /clock)")
    remap: list = param((), "", "renames, each '/from:=/to'")
    clock: bool = param(False, "", "also play the bag's /clock")
    min_subscribers: int = param(1, "-", "subscribers each topic needs before the start",
                                 ge=0)
    wait_timeout: float = param(30.0, "s", "longest wait for them", gt=0.0)
    ack_timeout: float = param(5.0, "s", "lock_step: longest wait for acknowledgements",
                               gt=0.0)
    report: str = param("", "", _REPORT)

    def __post_init__(self):
        if not self.bag:
            raise ConstraintError("bag is required (the bag to play)", ("bag",))
        for item in self.remap:
            if ":=" not in item:
                raise ConstraintError(f"remap: {item!r} is not '/from:=/to'", ("remap",))

    def renames(self):
        """{from: to} of ``remap``."""
        return dict(item.split(":=", 1) for item in self.remap)
