"""The scenario schema: every scenario key is a field of a section dataclass, declared once.

    @dataclass(frozen=True)
    class PathConfig:
        t_N: float = param(5.0, "s", "transition time of the path (V.1)", gt=0.0)

``param`` attaches the unit, the allowed range or values and a one-line description to a
field; its annotation gives the type (``float``, ``int``, ``bool``, ``str``, ``tuple``
for a fixed-length vector of floats, or ``list`` for a list of strings, which node
settings take: topic names). A field whose type is itself a section
dataclass (declared with ``section``) is a nested section; with ``follows`` a nested
section takes, key by key, the resolved value of another section as its default (the
design model of the controller follows the real aircraft unless told otherwise). With
``presets`` a key's default depends on the ``preset`` key of its own section: the
preset gives the value of every key of the section that a scenario does not set, a key
set in a scenario wins (the baselines' ``stock`` and ``path`` parameter sets).

Everything else is derived from these declarations: ``keys`` (the flat ``section.key``
view that ROS parameters use), ``coerce`` (type and range checks whose errors name the
key and where its value came from), ``build`` (the typed section objects of a flat
mapping) and ``flatten`` (the resolved form of a built object). Cross-key checks live in
each section's ``__post_init__`` and raise ``ConstraintError`` naming the keys.

Leaf module: it imports nothing of swqa_core but the errors, so every section module can
use it.
"""

import dataclasses
import difflib
import functools
import math
import typing
from dataclasses import dataclass, field

from .errors import ParameterError

__all__ = ["Key", "ConstraintError", "param", "section", "keys", "key_map", "coerce",
           "build", "flatten", "suggest", "unknown_value", "describe", "preset_value",
           "PRESET_FIELD", "from_default"]

PRESET_FIELD = "preset"   # the field of a section that selects its keys' preset defaults

_KINDS = {float: "float", int: "int", bool: "bool", str: "str", tuple: "vector",
          list: "strings"}


class ConstraintError(ParameterError):
    """A cross-key check of a section failed; ``keys`` are the flat names involved."""

    def __init__(self, message, keys=()):
        super().__init__(message)
        self.keys = tuple(keys)


@dataclass(frozen=True)
class Key:
    """One scenario key: flat dotted name, type, unit, default, description and limits."""

    name: str
    kind: str                 # float | int | bool | str | vector | strings
    default: object
    unit: str
    doc: str
    choices: tuple = ()
    length: typing.Optional[int] = None     # vectors: number of elements
    ge: typing.Optional[float] = None
    gt: typing.Optional[float] = None
    le: typing.Optional[float] = None
    lt: typing.Optional[float] = None
    finite: bool = True       # False: +-inf allowed (meaning "no limit")
    follows: typing.Optional[str] = None    # flat key whose resolved value is the default
    presets: tuple = ()       # ((preset, value), ...): the default under that preset
    preset_key: typing.Optional[str] = None  # flat key of the preset that selects it

    def range_text(self):
        parts = []
        for op, bound in ((">=", self.ge), (">", self.gt), ("<=", self.le), ("<", self.lt)):
            if bound is not None:
                parts.append(f"{op} {bound:g}")
        if self.choices:
            parts.append("one of " + ", ".join(self.choices))
        if self.length:
            parts.append(f"{self.length} values")
        return ", ".join(parts)


def param(default, unit, doc, *, choices=(), length=None, ge=None, gt=None, le=None,
          lt=None, finite=True, follows=None, presets=None):
    """A scenario key as a dataclass field (see the module docstring).

    ``follows``: the flat name of the key whose resolved value is this one's default.
    ``presets``: {preset: value}, the key's default when the ``preset`` key of its
    section names that preset (``default`` under any other).
    """
    if follows is not None and presets:
        raise TypeError("a key either follows another or has presets, not both")
    spec = dict(unit=unit, doc=doc, choices=tuple(choices), length=length, ge=ge, gt=gt,
                le=le, lt=lt, finite=finite, follows=follows,
                presets=tuple((presets or {}).items()))
    return field(default=default, metadata={"swqa": spec})


def section(cls, doc, follows=None):
    """A nested section of type ``cls``; ``follows``: flat prefix it defaults to."""
    return field(default_factory=cls, metadata={"swqa_section": {"doc": doc,
                                                                 "follows": follows}})


@functools.lru_cache(maxsize=None)
def _fields(cls):
    """((field, type hint), ...) of the keys and sections of ``cls``."""
    hints = typing.get_type_hints(cls)
    return tuple((f, hints[f.name]) for f in dataclasses.fields(cls)
                 if not f.metadata.get("swqa_internal"))


def _preset_choices(cls):
    """The choices of ``cls``'s ``preset`` field, or None when it has none."""
    for f, _ in _fields(cls):
        if f.name == PRESET_FIELD and "swqa" in f.metadata:
            return f.metadata["swqa"]["choices"]
    return None


def keys(cls, prefix="", follows=None):
    """Every leaf Key of section dataclass ``cls``, depth first, in declaration order."""
    out = []
    choices = _preset_choices(cls)
    for f, hint in _fields(cls):
        name = prefix + f.name
        if "swqa_section" in f.metadata:
            sub = f.metadata["swqa_section"]["follows"]
            out += keys(hint, name + ".", sub if sub is None else sub + ".")
            continue
        spec = f.metadata.get("swqa")
        if spec is None:
            raise TypeError(f"{cls.__name__}.{f.name} is neither a param nor a section")
        origin = typing.get_origin(hint) or hint
        spec = dict(spec)
        if follows is not None:
            spec["follows"] = follows + f.name
        if spec["presets"]:
            unknown = [p for p, _ in spec["presets"] if p not in (choices or ())]
            if unknown:
                raise TypeError(f"{cls.__name__}.{f.name}: presets {unknown} are not choices of "
                                f"{cls.__name__}.{PRESET_FIELD}")
            spec["preset_key"] = prefix + PRESET_FIELD
        out.append(Key(name=name, kind=_KINDS[origin], default=f.default, **spec))
    return out


def preset_value(key, preset):
    """(value, source) of ``key`` not set by a scenario whose preset is ``preset``: the
    preset's value (source ``preset <name>``) or the key's default (source ``default``)."""
    for name, value in key.presets:
        if name == preset:
            return coerce(key, value, f"preset {name}"), f"preset {name}"
    return key.default, "default"


def from_default(source):
    """True for a value no scenario set: a default or a preset's value."""
    return source == "default" or source.startswith("preset ")


def key_map(cls):
    """{flat name: Key} of ``cls``."""
    return {k.name: k for k in keys(cls)}


def suggest(name, known):
    """' (did you mean a, b?)' for a misspelt key, or ''."""
    close = difflib.get_close_matches(name, list(known), n=3, cutoff=0.6)
    return f" (did you mean {', '.join(close)}?)" if close else ""


def unknown_value(where, valid):
    """The one message for a value outside its choices: '<where>: unknown; valid: a, b'."""
    return f"{where}: unknown; valid: {', '.join(valid)}"


def _number(key, value, source):
    where = f"{key.name} = {value!r} ({source})"
    if isinstance(value, str) and key.kind == "float" and "/" in value:
        num, _, den = value.partition("/")      # "475/1918", as the paper writes it
        try:
            value = float(num) / float(den)
        except (ValueError, ZeroDivisionError):
            raise ParameterError(f"{where}: not a number or a fraction a/b") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{where}: must be a number")
    number = float(value)
    if math.isnan(number) or (key.finite and math.isinf(number)):
        raise ParameterError(f"{where}: must be finite")
    for op, bound, ok in ((">=", key.ge, lambda v, b: v >= b), (">", key.gt, lambda v, b: v > b),
                          ("<=", key.le, lambda v, b: v <= b), ("<", key.lt, lambda v, b: v < b)):
        if bound is not None and not ok(number, bound):
            raise ParameterError(f"{where}: must be {op} {bound:g}")
    return number


def coerce(key, value, source="default"):
    """``value`` as ``key``'s type, checked; ParameterError naming the key and ``source``."""
    where = f"{key.name} = {value!r} ({source})"
    if key.kind == "float":
        return _number(key, value, source)
    if key.kind == "int":
        if isinstance(value, float) and value.is_integer() and not isinstance(value, bool):
            value = int(value)
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParameterError(f"{where}: must be an integer")
        _number(key, value, source)
        return int(value)
    if key.kind == "bool":
        if not isinstance(value, bool):
            raise ParameterError(f"{where}: must be true or false")
        return value
    if key.kind == "str":
        if not isinstance(value, str):
            raise ParameterError(f"{where}: must be a string")
        if key.choices and value not in key.choices:
            raise ParameterError(unknown_value(where, key.choices))
        return value
    if key.kind == "strings":
        if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
            raise ParameterError(f"{where}: must be a list of strings")
        return tuple(value)
    if not isinstance(value, (list, tuple)):
        raise ParameterError(f"{where}: must be a list of {key.length} numbers")
    if key.length is not None and len(value) != key.length:
        raise ParameterError(f"{where}: must have {key.length} values, has {len(value)}")
    element = dataclasses.replace(key, kind="float")
    return tuple(_number(dataclasses.replace(element, name=f"{key.name}[{i}]"), v, source)
                 for i, v in enumerate(value))


def build(cls, values, sources=None, prefix=""):
    """The ``cls`` object of a flat mapping of already coerced values (every key present).

    A ConstraintError of a section's own checks gets the sources of its keys appended.
    """
    kwargs = {}
    for f, hint in _fields(cls):
        name = prefix + f.name
        if "swqa_section" in f.metadata:
            kwargs[f.name] = build(hint, values, sources, name + ".")
        else:
            kwargs[f.name] = values[name]
    return _checked(cls, kwargs, sources)


def rebuild(obj, values, sources, changed, prefix=""):
    """``obj`` (a built section object) with the flat ``values`` of the keys ``changed``
    (a set of flat names): the sections holding none of them are the very objects of
    ``obj`` (already checked), the others are built again, their own checks run, as
    ``build`` does. A campaign makes each flight's scenario this way."""
    cls = type(obj)
    kwargs = {}
    for f, hint in _fields(cls):
        name = prefix + f.name
        if "swqa_section" in f.metadata:
            inner = name + "."
            if any(c.startswith(inner) for c in changed):
                kwargs[f.name] = rebuild(getattr(obj, f.name), values, sources, changed, inner)
            else:
                kwargs[f.name] = getattr(obj, f.name)
        else:
            kwargs[f.name] = values[name]
    return _checked(cls, kwargs, sources)


def _checked(cls, kwargs, sources):
    """``cls(**kwargs)``; a ConstraintError of its own checks gets the sources of its keys
    appended."""
    try:
        return cls(**kwargs)
    except ConstraintError as exc:
        origin = "; ".join(f"{k} from {sources[k]}" for k in exc.keys
                           if sources and k in sources)
        raise ConstraintError(f"{exc}" + (f" ({origin})" if origin else ""), exc.keys) from None


def flatten(obj, prefix=""):
    """{flat name: value} of a built section object (vectors as tuples)."""
    out = {}
    for f, _ in _fields(type(obj)):
        value = getattr(obj, f.name)
        if "swqa_section" in f.metadata:
            out.update(flatten(value, prefix + f.name + "."))
        else:
            out[prefix + f.name] = value
    return out


def describe(key):
    """The one-line description of a key: '[unit] doc; range'."""
    unit = f"[{key.unit}] " if key.unit else ""
    extra = key.range_text()
    follows = f"; default: {key.follows}" if key.follows else ""
    presets = "".join(f"; preset {name}: {_text(value)}" for name, value in key.presets)
    return f"{unit}{key.doc}" + (f"; {extra}" if extra else "") + follows + presets


def _text(value):
    return f"{value:g}" if isinstance(value, float) and not isinstance(value, bool) else str(value)
