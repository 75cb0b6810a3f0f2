"""Exceptions raised by swqa_core: each names what was wrong."""

__all__ = ["SwqaError", "ParameterError", "DesignError"]


class SwqaError(Exception):
    """Base class of every error raised by swqa_core."""


class ParameterError(SwqaError, ValueError):
    """An invalid, missing or unknown parameter; the message names it (and its file)."""


class DesignError(SwqaError):
    """A controller or filter design that fails its own acceptance check."""
