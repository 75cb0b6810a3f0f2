"""Exit codes of the graph's processes, in one place (swqa-run reads them)."""

from enum import IntEnum

__all__ = ["ExitCode"]


class ExitCode(IntEnum):
    OK = 0
    FAILED = 1              # a tool's check failed (a fall, a lost message, DIFFERENT)
    BAD_INPUT = 2           # an invalid parameter, argument, scenario or bag
    GRAPH_INCOMPLETE = 3    # the plant's start gate gave up, or two controllers at the start
    DIVERGED = 4            # the plant state became non-finite
    FOREIGN_COMMANDS = 5    # another publisher commanded the plant during the run
