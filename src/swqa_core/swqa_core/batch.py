"""One formula for one flight or for many: Python floats, or (F,) arrays of F flights.

The per-step formulas of the plant (dynamics, aerodynamics, wind, disturbance,
actuators, sensors), of the control laws and of the metrics are each written once,
against a namespace ``xp`` of elementary functions:

    SCALAR  math's functions and the builtins on Python floats: one flight (the plant
            and controller nodes, swqa-simulate). The reference path, and the fastest
            for one flight in CPython.
    ARRAY   numpy's ufuncs on (F,) arrays: F flights in one pass of the same code (the
            campaign engine, swqa_core.campaign.engine).

Both have: atan2, cos, sin, exp, fmod, hypot, minimum, maximum, any (of a condition),
``norm`` (sqrt as the divisor of a direction), ``principal`` (an angle to (-pi, pi], left
untouched when it is there already), ``matvec`` (A x), ``vector`` (a (6,) or (6, F)
array of components) and ``unpack`` (the components of one). Data-dependent branches
are written as ``any`` of a condition (both paths exact for the flights it does not
hold for) or as a per-flight choice at construction (then it is part of ``structure``).

A class whose per-step methods are written so declares ``xp = SCALAR``. ``stack`` makes
one object of such objects, each built for one flight by its own constructor (so every
setup formula stays scalar and is computed once per flight): numbers that differ become
(F,) arrays, numbers that agree stay as they are, and the result's ``xp`` is ARRAY.
Strings, booleans, integers and array shapes must agree (they choose code paths:
``structure`` gives the key that groups flights which can be stacked).

Arithmetic (+ - * /), sqrt, comparisons, min/max and fmod are exact in both namespaces,
so a flight computes the same IEEE operations in either. numpy's SIMD exp, atan2 and
hypot may differ from the C library's in the last bit (not between array positions or
lengths), and small matrix products are summed term by term for arrays (BLAS's blocking
depends on the array's width): a flight of a batch equals its scalar run to ~1e-11
(measured; tests/test_campaign.py holds it to 1e-9), not bit for bit, and never depends
on the other flights of its batch.
"""

import dataclasses
import functools
import math
import types

import numpy as np

__all__ = ["SCALAR", "ARRAY", "Namespace", "stack", "structure", "NotStackable",
           "wrap_angle"]

_TWO_PI = 2.0 * math.pi


class NotStackable(ValueError):
    """Objects that differ in something other than numbers (a model switched on in one
    flight and off in another, a string, a length)."""


def Namespace(name, **functions):
    """The elementary functions of one kind of number (SCALAR, ARRAY) as attributes of a
    module object: the attribute lookup CPython makes fastest (``xp.exp`` costs what a
    global ``exp`` does), since the plant's derivative makes several per RK4 stage."""
    namespace = types.ModuleType(f"swqa_core.batch.{name}")
    for key, value in functions.items():
        setattr(namespace, key, value)
    return namespace


def _matvec_scalar(a, x):
    return a @ x


def _matvec_array(a, x):
    """A x for x (n, F) (or (n,), all flights alike: a column) and A (m, n), or (m, n, F)
    one matrix per flight: sum_k A[:, k] x[k] term by term in the order k = 0..n-1, so
    that each flight's sums are the same whatever F. Returns (m, F)."""
    x = np.asarray(x)
    x = x.reshape(x.shape[0], -1)
    per_flight = a.ndim == 3
    acc = (a[:, 0] if per_flight else a[:, :1]) * x[0]
    for k in range(1, a.shape[1]):
        acc = acc + (a[:, k] if per_flight else a[:, k:k + 1]) * x[k]
    return acc


def _in_range_scalar(angle, _pi=math.pi):
    """``angle`` if it is in (-pi, pi], else wrap_angle(angle)."""
    return angle if -_pi < angle <= _pi else wrap_angle(angle)


def _in_range_array(angle):
    outside = (angle <= -math.pi) | (angle > math.pi)
    return np.where(outside, wrap_angle(angle, ARRAY), angle) if outside.any() else angle


def _norm_array(squared):
    """sqrt(squared), 1 where it is 0: the divisor of a direction (v_x/V, v_z/V), which
    a flight at V = 0 takes as any (its forces are 0). A scalar 0 raises
    ZeroDivisionError in the division instead, which the formula catches."""
    return np.sqrt(squared) + (squared == 0.0)


SCALAR = Namespace(
    "scalar", norm=math.sqrt, atan2=math.atan2, cos=math.cos, sin=math.sin, exp=math.exp,
    fmod=math.fmod, hypot=math.hypot, minimum=min, maximum=max, any=bool,
    matvec=_matvec_scalar, principal=_in_range_scalar, vector=np.array,
    unpack=np.ndarray.tolist)
ARRAY = Namespace(
    "array", norm=_norm_array, atan2=np.arctan2, cos=np.cos, sin=np.sin, exp=np.exp,
    fmod=np.fmod, hypot=np.hypot, minimum=np.minimum, maximum=np.maximum, any=np.any,
    matvec=_matvec_array, principal=_in_range_array,
    vector=lambda items: np.array(np.broadcast_arrays(*items)).reshape(len(items), -1),
    unpack=list)


def wrap_angle(angle, xp=SCALAR):
    """An angle [rad] wrapped to (-pi, pi]: fmod(angle + pi, 2 pi), moved into (0, 2 pi],
    minus pi. (``xp.principal(angle)`` leaves an angle already in range untouched.)"""
    wrapped = xp.fmod(angle + math.pi, _TWO_PI)
    wrapped = wrapped + _TWO_PI * (wrapped <= 0.0)
    return wrapped - math.pi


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
    """{name: value} of a dataclass's fields or of an object's attributes, but ``xp`` and
    its class's ``_derived``."""
    cls = type(obj)
    skip = getattr(cls, "_derived", ()) + ("xp",)
    if dataclasses.is_dataclass(cls):
        return {k: getattr(obj, k) for k in _field_names(cls) if k not in skip}
    return {k: v for k, v in vars(obj).items() if k not in skip}


def stack(objects, name=None):
    """One object of the class of ``objects`` (F >= 1 of them, each built for one flight)
    whose attributes are the flights' attributes stacked (module docstring).

    Dataclasses (the scenario's sections) are stacked field by field, without their
    checks (each flight's were run when it was built). A class may customise: its
    ``_stack(objects)`` classmethod replaces the generic rule; attributes named in its
    ``_derived`` are not stacked but rebuilt by its ``_derive()`` once ``xp`` is ARRAY;
    its ``_structure()`` replaces ``structure``'s generic key. Raises NotStackable naming
    the first attribute that cannot be stacked.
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
    if hasattr(cls, "_derived"):
        out._derive()
    return out


def structure(value):
    """A hashable key of everything of ``value`` but its floats: objects with equal keys
    can be stacked (strings, booleans, integers, lengths, shapes and the types agree)."""
    kind = type(value)
    if kind in _NUMBERS:
        return float
    if issubclass(kind, _EXACT):
        return (kind, value)
    if issubclass(kind, (tuple, list)):
        return (kind,) + tuple(structure(v) for v in value)
    if kind is np.ndarray:
        return (np.ndarray, value.shape, value.dtype.str)
    if hasattr(kind, "_structure"):
        return value._structure()
    if _stackable_object(value):
        return (kind,) + tuple((k, structure(v)) for k, v in _attributes(value).items())
    if kind is np.random.Generator:
        return kind
    if callable(value):
        return value
    raise NotStackable(f"{kind.__name__} has no structure key")
