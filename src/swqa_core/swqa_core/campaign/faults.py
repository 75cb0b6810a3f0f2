"""How a campaign that cannot finish says so: one line, what happened and how to go on
(a rerun resumes from the chunks on disk)."""

from ..errors import SwqaError

__all__ = ["CampaignError", "CampaignStopped", "Tally", "one_line"]


class CampaignError(SwqaError):
    """A campaign that could not finish (a worker's or Dask's fault); the message is one
    line: what happened, and how to go on."""


class CampaignStopped(CampaignError):
    """A campaign stopped by Ctrl-C: ``done`` of ``chunks`` chunks are on disk."""

    def __init__(self, done, chunks):
        super().__init__(f"stopped after {done} of {chunks} chunks; run the same command "
                         f"again to resume")
        self.done, self.chunks = done, chunks


class Tally:
    """Chunks on disk of all, for the messages."""

    def __init__(self, done, chunks):
        self.done, self.chunks = done, chunks

    def resume(self):
        return (f"{self.done} of {self.chunks} chunks are on disk: run the same command "
                f"again to resume")


def one_line(exc):
    """The first line of an exception's message (or its type's name)."""
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__
