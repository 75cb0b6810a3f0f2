"""Objects of many flights for the analysis that is vectorised over flights: ``stack``.

The per-step formulas of the plant and of the compiled laws are kernels
(swqa_core.jit), one function of floats each, which every caller runs flight by flight:
the nodes, ``simulate`` and the campaign engine alike. What is computed over many
flights at once with numpy is the analysis of their records (analysis.metrics): it needs
the flights' section dataclasses and models with (F,) arrays where the flights differ.

``stack`` makes one object of such objects, each built for one flight by its own
constructor (so every setup formula stays scalar and is computed once per flight):
numbers that differ become (F,) arrays, numbers that agree stay as they are. Strings,
booleans, integers and array shapes must agree (NotStackable otherwise). A class may
customise it with a ``_stack(objects)`` classmethod (LongitudinalModel does: its
AIRFRAME records become one (F,) array). An object's ``xp`` says what its numbers are:
``SCALAR`` (one flight, floats) or ``ARRAY`` (stacked, (F,) arrays); each is a namespace
of the elementary functions of that kind of number.
"""

import dataclasses
import functools
import math
import types

import numpy as np

__all__ = ["SCALAR", "ARRAY", "Namespace", "stack", "NotStackable"]


class NotStackable(ValueError):
    """Objects that differ in something other than numbers (a model switched on in one
    flight and off in another, a string, a length)."""


def Namespace(name, **functions):
    """The elementary functions of one kind of number (SCALAR, ARRAY) as attributes of a
    module object."""
    namespace = types.ModuleType(f"swqa_core.batch.{name}")
    for key, value in functions.items():
        setattr(namespace, key, value)
    return namespace


SCALAR = Namespace(
    "scalar", atan2=math.atan2, cos=math.cos, sin=math.sin, exp=math.exp, hypot=math.hypot,
    minimum=min, maximum=max, any=bool)
ARRAY = Namespace(
    "array", atan2=np.arctan2, cos=np.cos, sin=np.sin, exp=np.exp, hypot=np.hypot,
    minimum=np.minimum, maximum=np.maximum, any=np.any)


# -- stacking ---------------------------------------------------------------------------
_EXACT = (bool, int, str, type(None))
_NUMBERS = (float, np.float64)


def _stack_values(values, name):
    first = values[0]
    kind = type(first)
    if any(type(v) is not kind for v in values):
        raise NotStackable(f"{name}: of different types")
    if kind in _NUMBERS:
        array = np.array(values, dtype=float)
        return first if (array == first).all() else array
    if all(v is first for v in values) and not hasattr(kind, "xp"):
        return first
    if issubclass(kind, _EXACT) or callable(first) and not _stackable_object(first):
        if any(v != first for v in values):
            raise NotStackable(f"{name}: differs ({first!r}, ...)")
        return first
    if issubclass(kind, (tuple, list)):
        if any(len(v) != len(first) for v in values):
            raise NotStackable(f"{name}: of different lengths")
        items = [_stack_values([v[i] for v in values], f"{name}[{i}]")
                 for i in range(len(first))]
        return kind(*items) if hasattr(first, "_fields") else kind(items)   # NamedTuple
    if kind is np.ndarray:
        if any(v.shape != first.shape or v.dtype != first.dtype for v in values):
            raise NotStackable(f"{name}: arrays of different shapes")
        if all(np.array_equal(v, first) for v in values):
            return first
        return np.stack(values, axis=-1)
    if _stackable_object(first):
        return stack(values, name)
    raise NotStackable(f"{name}: {kind.__name__} cannot be stacked")


def _stackable_object(value):
    """A section dataclass, or an object of a class with ``xp`` or its own ``_stack``."""
    cls = type(value)
    return not isinstance(value, type) and (
        dataclasses.is_dataclass(cls) or hasattr(cls, "xp") or hasattr(cls, "_stack"))


@functools.lru_cache(maxsize=None)
def _field_names(cls):
    return tuple(f.name for f in dataclasses.fields(cls))


def _attributes(obj):
    """{name: value} of a dataclass's fields or of an object's attributes, but ``xp``."""
    cls = type(obj)
    if dataclasses.is_dataclass(cls):
        return {k: getattr(obj, k) for k in _field_names(cls)}
    return {k: v for k, v in vars(obj).items() if k != "xp"}


def stack(objects, name=None):
    """One object of the class of ``objects`` (F >= 1 of them, each built for one flight)
    whose attributes are the flights' attributes stacked (module docstring).

    Dataclasses (the scenario's sections) are stacked field by field, without their
    checks (each flight's were run when it was built). A class's ``_stack(objects)``
    classmethod replaces the generic rule. Raises NotStackable naming the first
    attribute that cannot be stacked.
    """
    objects = list(objects)
    cls = type(objects[0])
    name = name or cls.__name__
    if any(type(o) is not cls for o in objects):
        raise NotStackable(f"{name}: objects of different classes")
    if hasattr(cls, "_stack"):
        return cls._stack(objects)
    out = object.__new__(cls)
    attributes = [_attributes(o) for o in objects]
    for key in attributes[0]:
        stacked = _stack_values([a[key] for a in attributes], f"{name}.{key}")
        object.__setattr__(out, key, stacked)
    if hasattr(cls, "xp"):
        object.__setattr__(out, "xp", ARRAY)
    return out
