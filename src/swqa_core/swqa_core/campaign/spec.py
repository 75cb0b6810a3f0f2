"""The campaign file: a base scenario, how many flights, a seed, and the keys to vary.

    base: S2                          # scenario name or path (relative to this file)
    overrides: {simulation.duration: 5.0}   # optional, applied to the base
    flights: 200                      # per grid cell (no grid: in all)
    seed: 1                           # every draw and every flight's simulation.seed
    chunk: 500                        # optional: flights per chunk of work (default 500)
    vary:
      aircraft.mass: {uniform: [-0.1, 0.1], relative: true}
      aircraft.inertia_y: {normal: {mean: 0.048, std: 0.002, truncate: [0.04, 0.056]}}
      aero.model: {choice: [paper, stall]}
      wind.gust.start: {grid: [1.0, 2.0, 3.0]}
      wind.gust.amplitude: {grid: [[-1.0, 0.5], [-2.0, 1.0]]}
      sensors.noise[4]: {uniform: [0.0, 0.01]}

Distributions: ``uniform: [lo, hi]``, ``normal: {mean, std}`` (optionally ``truncate:
[lo, hi]``), ``choice: [...]`` (equally likely), ``grid: [...]``. Grid keys form a
Cartesian product; every other key is drawn anew for each flight of each cell.
``relative: true`` reads a number x of the distribution as the fraction x of the base
value: value = base (1 + x) (of each element for a vector key). A vector key takes
vectors (choice, grid) or, relative, one number that scales it; ``key[i]`` varies one
element. Integer keys take choice and grid, booleans and strings choice and grid.

Every value is checked against the key's declaration (schema.param) when the file is
read: an unknown key, a value or a bound outside the key's range, a normal that can
leave it, a distribution the key's type cannot take, flights <= 0 or more than
MAX_FLIGHTS in all, more than MAX_CHUNKS chunks: ``ParameterError`` naming the file and
the key. Checks between keys (thrust_min < thrust_max) are the
scenario's, flight by flight (a flight that fails one is recorded with its reason).
"""

import math
from dataclasses import dataclass, field

import yaml

from ..errors import ParameterError
from ..schema import coerce, suggest
from ..scenario.config_paths import resolve_config_path
from ..scenario.loader import load_scenario, scenario_keys

__all__ = ["Distribution", "CampaignSpec", "load_campaign", "campaign_from_mapping",
           "read_file_mapping", "DISTRIBUTIONS", "resolve_campaign_path", "MAX_FLIGHTS",
           "MAX_CHUNKS", "MAX_SEED"]

DISTRIBUTIONS = ("uniform", "normal", "choice", "grid")
# At most this many flights per campaign (grid cells x flights). The driver holds one
# chunk at a time, but the report (and its summary) holds every row at once: measured
# 11-12 kB per flight of 10 s (the table as Python objects and arrays, three series
# every 0.02 s: 0.6 kB per second of flight), so 10^6 flights of 10 s need about 12 GB,
# half of a 24 GB machine (docs/campaigns.md, bench/campaign_driver.py --report).
MAX_FLIGHTS = 1_000_000
# At most this many chunks (a pair of files each in DIR/chunks, a future each).
MAX_CHUNKS = 100_000
# The campaign seed's upper bound: flight k's simulation.seed is seed * 2^32 + k (sampling),
# which must fit the result table's int64 column.
MAX_SEED = 2 ** 31 - 1
_FIELDS = ("name", "description", "base", "overrides", "flights", "seed", "chunk", "vary")
_SEED_KEY = "simulation.seed"


@dataclass(frozen=True)
class Distribution:
    """One varied key: ``kind`` in DISTRIBUTIONS and its parameters, as checked.

    key : the flat key, or ``key[i]`` for element i of a vector key.
    params : uniform (lo, hi); normal (mean, std, lo, hi) with lo, hi = -inf, inf when
        not truncated; choice and grid: the tuple of values (numbers as given when
        ``relative``).
    relative : value = base (1 + x) for a number x of the distribution.
    """

    key: str
    kind: str
    params: tuple
    relative: bool = False

    @property
    def sampled(self):
        """True for the keys drawn per flight (all but grid)."""
        return self.kind != "grid"

    def columns(self, base):
        """The result table's columns of this key: ``key``, or ``key[i]`` per element of
        a whole vector key; ``base``: the base scenario's flat values."""
        if self.key in base and isinstance(base[self.key], tuple):
            return tuple(f"{self.key}[{i}]" for i in range(len(base[self.key])))
        return (self.key,)


@dataclass(frozen=True)
class CampaignSpec:
    """A checked campaign file (module docstring). ``base_scenario()`` resolves the base."""

    name: str
    base: str
    flights: int
    seed: int
    vary: tuple
    description: str = ""
    overrides: dict = field(default_factory=dict)
    chunk: int = 500
    source: str = "mapping"

    def with_chunk(self, chunk, where="--chunk"):
        """This spec with ``chunk`` flights per chunk (checked as the file's is)."""
        chunk = _integer(chunk, where, low=1)
        _check_chunks(self.total, chunk, where)
        return CampaignSpec(**{**self.__dict__, "chunk": chunk})

    def base_scenario(self):
        """The resolved base scenario (the base and the overrides)."""
        return load_scenario(self.base, overrides=self.overrides,
                             override_source=f"campaign {self.source}: overrides")

    @property
    def grid(self):
        return tuple(d for d in self.vary if not d.sampled)

    @property
    def cells(self):
        """Number of grid cells (1 without a grid)."""
        return math.prod(len(d.params) for d in self.grid)

    @property
    def total(self):
        """Flights in all: cells x flights."""
        return self.cells * self.flights

    def to_mapping(self):
        """The spec as a mapping that ``campaign_from_mapping`` reads back identically."""
        vary = {}
        for d in self.vary:
            if d.kind == "normal":
                mean, std, lo, hi = d.params
                params = {"mean": mean, "std": std}
                if math.isfinite(lo) or math.isfinite(hi):
                    params["truncate"] = [lo, hi]
            else:
                params = [list(v) if isinstance(v, tuple) else v for v in d.params]
            vary[d.key] = {d.kind: params, **({"relative": True} if d.relative else {})}
        return {"name": self.name, "description": self.description, "base": self.base,
                "overrides": dict(self.overrides), "flights": self.flights,
                "seed": self.seed, "chunk": self.chunk, "vary": vary}


def resolve_campaign_path(name_or_path):
    """A campaign given as a path, or as a name under ``config/campaigns/``."""
    return resolve_config_path("campaigns", name_or_path)


def read_file_mapping(path, what):
    """The mapping of a campaign-like YAML file (``what``: 'campaign', 'tuning'), its
    ``base`` made a path when it names a file beside it, its ``name`` the file's stem by
    default; a file that is not a YAML mapping is refused naming it."""
    try:
        mapping = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ParameterError(f"{what} {path} is not valid YAML: {exc}") from None
    if not isinstance(mapping, dict):
        raise ParameterError(f"{what} {path} must hold a mapping")
    base = mapping.get("base")
    if isinstance(base, str):
        near = path.parent / base
        if near.suffix in (".yaml", ".yml") and near.is_file():
            mapping = dict(mapping, base=str(near))
    mapping.setdefault("name", path.stem)
    return mapping


def load_campaign(name_or_path):
    """The CampaignSpec of a campaign file (a path, or a name under config/campaigns/)."""
    path = resolve_campaign_path(name_or_path)
    return campaign_from_mapping(read_file_mapping(path, "campaign"), source=str(path))


def campaign_from_mapping(mapping, source="mapping", base=None):
    """Check a campaign mapping (module docstring) and return its CampaignSpec.
    ``base``: the resolved base Scenario to check against (a result directory's), instead
    of resolving the mapping's base and overrides."""
    where = f"campaign {source}"
    unknown = [k for k in mapping if k not in _FIELDS]
    if unknown:
        raise ParameterError(f"{where}: unknown field {unknown[0]}{suggest(unknown[0], _FIELDS)}"
                             f"; fields: {', '.join(_FIELDS)}")
    for required in ("base", "flights", "vary"):
        if required not in mapping:
            raise ParameterError(f"{where}: missing field {required}")
    flights = _integer(mapping["flights"], f"{where}: flights", low=1)
    _check_total(flights, flights, 1, where)
    seed = _integer(mapping.get("seed", 0), f"{where}: seed", low=0, high=MAX_SEED)
    chunk = _integer(mapping.get("chunk", 500), f"{where}: chunk", low=1)
    overrides = mapping.get("overrides") or {}
    if not isinstance(overrides, dict):
        raise ParameterError(f"{where}: overrides must be a mapping of flat keys")
    if not isinstance(mapping["base"], str):
        raise ParameterError(f"{where}: base must be a scenario name or path")
    spec = CampaignSpec(name=str(mapping.get("name", "campaign")), base=mapping["base"],
                        flights=flights, seed=seed, vary=(), chunk=chunk,
                        description=str(mapping.get("description") or ""),
                        overrides=dict(overrides), source=source)
    try:
        base = (base or spec.base_scenario()).flat()
    except FileNotFoundError as exc:
        raise ParameterError(f"{where}: base: {exc}") from None
    vary = mapping["vary"]
    if not isinstance(vary, dict) or not vary:
        raise ParameterError(f"{where}: vary must map at least one scenario key to a "
                             f"distribution")
    out = [_distribution(key, text, base, f"{where}: vary.{key}") for key, text in vary.items()]
    whole = {d.key for d in out}
    for d in out:
        if "[" in d.key and d.key.split("[")[0] in whole:
            raise ParameterError(f"{where}: vary.{d.key}: {d.key.split('[')[0]} is varied "
                                 f"as a whole too")
    spec = CampaignSpec(**{**spec.__dict__, "vary": tuple(out)})
    _check_total(spec.total, flights, spec.cells, where)
    _check_chunks(spec.total, chunk, f"{where}: chunk")
    return spec


def _check_total(total, flights, cells, where):
    if total > MAX_FLIGHTS:
        what = f"flights = {flights}" if cells == 1 else \
            f"flights = {flights} per cell x {cells} grid cells = {total} flights"
        cap = f"{MAX_FLIGHTS:_}".replace("_", " ")
        raise ParameterError(
            f"{where}: {what}: at most {cap} flights per campaign (the report holds every "
            f"row at once, about 12 kB per flight of 10 s); split it into campaigns of "
            f"other seeds")


def _check_chunks(total, chunk, where):
    chunks = -(-total // chunk)
    if chunks > MAX_CHUNKS:
        raise ParameterError(
            f"{where} = {chunk}: {total} flights would make {chunks} chunks, at most "
            f"{MAX_CHUNKS} (two files each): give at least {-(-total // MAX_CHUNKS)} "
            f"flights per chunk")


def _integer(value, where, low, high=None):
    if isinstance(value, bool) or not isinstance(value, int) or value < low or (
            high is not None and value > high):
        bound = f">= {low}" if high is None else f"in {low}..{high}"
        raise ParameterError(f"{where} = {value!r}: must be an integer {bound}")
    return value


def _split(key):
    """(flat key, element index or None) of ``key`` or ``key[i]``."""
    if key.endswith("]") and "[" in key:
        name, _, index = key[:-1].partition("[")
        try:
            return name, int(index)
        except ValueError:
            return key, None
    return key, None


def _distribution(key, text, base, where):
    known = scenario_keys()
    name, index = _split(str(key))
    if name not in known:
        raise ParameterError(f"{where}: unknown scenario key {name}{suggest(name, known)}; "
                             f"swqa-scenario keys lists them")
    if name == _SEED_KEY:
        raise ParameterError(f"{where}: {_SEED_KEY} is set per flight from the campaign seed")
    spec = known[name]
    if index is not None and (spec.kind != "vector" or not 0 <= index < spec.length):
        raise ParameterError(f"{where}: {name} has no element {index}")
    if not isinstance(text, dict):
        raise ParameterError(f"{where}: must be a mapping such as {{uniform: [lo, hi]}}")
    kinds = [k for k in text if k in DISTRIBUTIONS]
    extra = [k for k in text if k not in DISTRIBUTIONS and k != "relative"]
    if len(kinds) != 1 or extra:
        raise ParameterError(f"{where}: give one of {', '.join(DISTRIBUTIONS)} (and "
                             f"optionally relative: true), got {', '.join(map(str, text))}")
    kind, relative = kinds[0], text.get("relative", False)
    if not isinstance(relative, bool):
        raise ParameterError(f"{where}: relative must be true or false")
    element = index is not None
    numeric = spec.kind == "float" or element or (spec.kind == "vector" and relative)
    if kind in ("uniform", "normal") and not numeric:
        what = {"int": "an integer", "bool": "a boolean", "str": "a string",
                "vector": "a vector (vary an element key[i], or scale it: relative)"}
        raise ParameterError(f"{where}: {name} is {what[spec.kind]}: {kind} cannot draw it; "
                             f"use choice or grid")
    if relative and not numeric:
        raise ParameterError(f"{where}: relative needs a number or a vector key")
    base_value = base[name][index] if element else base[name]
    if relative and (not any(base_value) if isinstance(base_value, tuple) else base_value == 0):
        raise ParameterError(f"{where}: relative to a base value of {base_value}: give "
                             f"absolute values")
    params = _parameters(kind, text[kind], where, numeric and (relative or kind in
                                                               ("uniform", "normal")))
    d = Distribution(str(key), kind, params, relative)
    for x, label in _support(d):
        _check(d, x, base, where, label)
    return d


def _parameters(kind, value, where, numbers):
    if kind == "uniform":
        if not (isinstance(value, (list, tuple)) and len(value) == 2):
            raise ParameterError(f"{where}: uniform needs [lo, hi]")
        lo, hi = (_float(v, f"{where}: uniform") for v in value)
        if not lo < hi:
            raise ParameterError(f"{where}: uniform [{lo:g}, {hi:g}]: lo must be below hi")
        return (lo, hi)
    if kind == "normal":
        if not isinstance(value, dict) or set(value) - {"mean", "std", "truncate"} or \
                not {"mean", "std"} <= set(value):
            raise ParameterError(f"{where}: normal needs {{mean, std}} and optionally "
                                 f"truncate: [lo, hi]")
        mean, std = _float(value["mean"], f"{where}: mean"), _float(value["std"], f"{where}: std")
        if not std > 0:
            raise ParameterError(f"{where}: std = {std:g}: must be > 0")
        lo, hi = -math.inf, math.inf
        if "truncate" in value:
            bounds = value["truncate"]
            if not (isinstance(bounds, (list, tuple)) and len(bounds) == 2):
                raise ParameterError(f"{where}: truncate needs [lo, hi]")
            lo, hi = (_float(v, f"{where}: truncate", finite=False) for v in bounds)
            if not lo < hi or hi < mean - 8 * std or lo > mean + 8 * std:
                raise ParameterError(f"{where}: truncate [{lo:g}, {hi:g}] leaves nothing "
                                     f"of N({mean:g}, {std:g}^2)")
        return (mean, std, lo, hi)
    if not isinstance(value, (list, tuple)) or not value:
        raise ParameterError(f"{where}: {kind} needs a non-empty list of values")
    if numbers:
        return tuple(_float(v, f"{where}: {kind}") for v in value)
    return tuple(tuple(v) if isinstance(v, list) else v for v in value)


def _float(value, where, finite=True):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (
            finite and not math.isfinite(value)) or math.isnan(value):
        raise ParameterError(f"{where}: {value!r} is not a finite number")
    return float(value)


def _support(d):
    """(value of the distribution, label) pairs that bound what it can draw."""
    if d.kind == "uniform":
        return [(d.params[0], "uniform lo"), (d.params[1], "uniform hi")]
    if d.kind == "normal":
        return [(d.params[2], "normal's lower end"), (d.params[3], "normal's upper end")]
    return [(v, f"{d.kind} value") for v in d.params]


def _check(d, x, base, where, label):
    """Coerce the value that ``x`` gives for ``d``'s key (ParameterError naming it); an
    infinite end of a normal must not cross a bound of the key."""
    name, index = _split(d.key)
    spec = scenario_keys()[name]
    value = transform(d, x, base)
    elements = value if isinstance(value, tuple) else (value,)
    if any(isinstance(v, float) and math.isinf(v) for v in elements):
        for v in elements:
            if (v == math.inf and (spec.le is not None or spec.lt is not None)) or (
                    v == -math.inf and (spec.ge is not None or spec.gt is not None)):
                raise ParameterError(f"{where}: a normal not truncated on that side can draw "
                                     f"values outside the range of {name} "
                                     f"({spec.range_text()}): give truncate: [lo, hi]")
        return
    if index is not None:
        vector = list(base[name])
        vector[index] = value
        value = vector
    coerce(spec, value, f"{where}, {label}")


def transform(d, x, base):
    """The key's value for the number or value ``x`` of ``d``'s distribution: x itself,
    or base (1 + x) when relative (each element of a vector key; zeros stay zero)."""
    if not d.relative:
        return x
    name, index = _split(d.key)
    value = base[name]
    if index is not None:
        value = value[index]
    if isinstance(value, tuple):
        return tuple(v * (1.0 + x) if v else v for v in value)
    return value * (1.0 + x)
