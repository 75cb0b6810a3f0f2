"""Shared checks for parameters read from YAML files or ROS parameters."""

import math

from .errors import ParameterError

__all__ = ["require_finite", "require_positive", "reject_unknown", "where"]


def where(name, source):
    """Return ``name`` qualified by its source, e.g. ``mass (in config/aircraft.yaml)``."""
    return f"{name} (in {source})" if source else name


def require_finite(name, value, source=None):
    """Return ``value`` as a float, or raise ParameterError naming ``name``."""
    if isinstance(value, bool) or value is None:
        raise ParameterError(f"{where(name, source)} must be a number, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{where(name, source)} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ParameterError(f"{where(name, source)} must be finite, got {value!r}")
    return number


def require_positive(name, value, source=None):
    """Return ``value`` as a float > 0, or raise ParameterError naming ``name``."""
    number = require_finite(name, value, source)
    if number <= 0.0:
        raise ParameterError(f"{where(name, source)} must be positive, got {value!r}")
    return number


def reject_unknown(mapping, known, source=None, section=None):
    """Raise ParameterError if ``mapping`` has keys outside ``known`` (listing the valid ones)."""
    unknown = sorted(set(mapping) - set(known))
    if unknown:
        prefix = f"{section}." if section else ""
        names = ", ".join(prefix + str(k) for k in unknown)
        raise ParameterError(
            f"unknown parameter {where(names, source)}; valid: {', '.join(sorted(known))}")
