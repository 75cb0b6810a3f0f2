"""The tuning file: the base scenario, the plant's uncertainty, the design keys to search,
the objective, the optimiser and the budget.

    description: "..."
    base: S2_real                      # a scenario name or path (relative to this file)
    overrides: {simulation.duration: 10.0}     # optional: applied to the base first
    vary:                              # the uncertainty, exactly as a campaign's vary
      aircraft.mass: {uniform: [-0.10, 0.10], relative: true}
      wind.dryden.sigma_u: {uniform: [-0.5, 0.5], relative: true}
    training: {flights: 200, seed: 11}         # every candidate flies these same flights
    validation: {flights: 1000, seed: 12}      # held out: flown by the best and the base
    search:                            # design keys (design.*, filter.*, path.*) and bounds
      design.Q0[0]: {bounds: [0.1, 10.0], log: true}
      design.R[0]: {bounds: [0.005, 0.5], log: true}
      filter.rho_x: {bounds: [1.0, 20.0], log: true}
      path.t_N: {bounds: [3.0, 8.0]}
      path.N: {bounds: [6, 14]}        # an integer key: rounded to the nearest integer
    objective:                         # maximise P(success); ties broken by the secondary
      secondary: {metric: iae_y, goal: min}
    optimiser: {method: cma, seed: 1, sigma0: 0.2}     # popsize: optional
    budget: {evaluations: 110}         # and/or wall_time [s]
    sensitivity: {step: 0.25}          # optional: one-at-a-time profile around the best

A searched key is a number of the sections ``design``, ``filter`` or ``path`` (a float or
an integer key, or one element ``key[i]`` of a vector key); its bounds are checked
against the key's own range (schema.param), and the base's value must lie within them:
it is where the search starts. ``log: true`` searches the logarithm (both bounds > 0).

The training and the validation campaigns are campaign specs (swqa_core.campaign.spec):
the base with the overrides, the ``vary`` section, their own flights and seed. The two
seeds must differ, and no simulation seed of a validation flight may be one of the
training flights': the held-out flights are other flights of the same distributions.

Every error is a ParameterError naming the file and the field.
"""

import math
from dataclasses import dataclass, field

from ..campaign.engine import METRICS
from ..campaign.sampling import flight_seed
from ..campaign.spec import campaign_from_mapping, read_file_mapping
from ..errors import ParameterError
from ..scenario.config_paths import config_dir, resolve_config_path
from ..scenario.loader import scenario_keys
from ..schema import coerce, suggest

__all__ = ["SearchKey", "TuningSpec", "load_tuning", "tuning_from_mapping", "METHODS",
           "GOALS", "SEARCH_SECTIONS", "resolve_tuning_path"]

METHODS = ("cma",)
GOALS = ("min", "max")
SEARCH_SECTIONS = ("design", "filter", "path")
_FIELDS = ("name", "description", "base", "overrides", "vary", "training", "validation",
           "search", "objective", "optimiser", "budget", "sensitivity")
_TEXT_METRICS = ("tracking_ok",)
SIGNIFICANT = 6          # digits a candidate's values are rounded to (a readable file)


@dataclass(frozen=True)
class SearchKey:
    """One searched design key and its bounds.

    key : the flat key, or ``key[i]`` for element i of a vector key.
    lo, hi : the bounds, in the key's unit (lo < hi).
    log : search log(value) uniformly between log(lo) and log(hi).
    integer : an integer key: the value is rounded to the nearest integer.
    """

    key: str
    lo: float
    hi: float
    log: bool = False
    integer: bool = False

    @property
    def name(self):
        """The flat scenario key (without an element index)."""
        return self.key.split("[")[0]

    @property
    def index(self):
        """The element index of a vector key, or None."""
        return int(self.key[:-1].split("[")[1]) if "[" in self.key else None

    def value(self, u):
        """The key's value at unit coordinate ``u`` in [0, 1]:

        .. math:: v = lo + u (hi - lo) \\quad\\text{or, log,}\\quad
                  v = \\exp(\\ln lo + u (\\ln hi - \\ln lo)),

        rounded to the nearest integer for an integer key, else to SIGNIFICANT digits.
        """
        u = min(max(float(u), 0.0), 1.0)
        if self.log:
            v = math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo)))
        else:
            v = self.lo + u * (self.hi - self.lo)
        if self.integer:
            return int(round(v))
        return float(f"{v:.{SIGNIFICANT}g}")

    def unit(self, value):
        """The unit coordinate of ``value`` (the inverse of ``value``, unrounded)."""
        if self.log:
            return (math.log(value) - math.log(self.lo)) / (math.log(self.hi) - math.log(self.lo))
        return (value - self.lo) / (self.hi - self.lo)

    def of(self, flat):
        """This key's value in the flat values ``flat`` of a scenario."""
        value = flat[self.name]
        return value[self.index] if self.index is not None else value


@dataclass(frozen=True)
class TuningSpec:
    """A checked tuning file (module docstring).

    training, validation : CampaignSpec of the flights every candidate flies and of the
        held-out flights, both of the base with the overrides.
    search : tuple of SearchKey, in the file's order (the optimiser's coordinates).
    secondary, goal : the metric (a column of the campaign table, engine.METRICS) whose
        mean over the flown flights breaks ties of P(success), and ``min`` or ``max``.
    seed, sigma0, popsize : the optimiser's seed, initial step in unit coordinates, and
        candidates per generation (None: CMA-ES's 4 + floor(3 ln d)).
    evaluations, wall_time : the budget: candidates in all (whole generations), and [s]
        of flying (None: no limit); at least one is given.
    sensitivity_step : unit-coordinate step of the one-at-a-time profile around the best
        (each key at -step and +step, the others at the best's values), or None.
    """

    name: str
    base: str
    training: object
    validation: object
    search: tuple
    secondary: str
    goal: str = "min"
    description: str = ""
    overrides: dict = field(default_factory=dict)
    method: str = "cma"
    seed: int = 1
    sigma0: float = 0.2
    popsize: int = None
    evaluations: int = None
    wall_time: float = None
    sensitivity_step: float = None
    source: str = "mapping"
    mapping: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def dimensions(self):
        return len(self.search)

    @property
    def population(self):
        """Candidates per generation."""
        return self.popsize or 4 + int(3 * math.log(self.dimensions))

    def base_scenario(self):
        """The resolved base scenario (the base and the overrides): the paper's design
        where the file's base is one of the paper's scenarios."""
        return self.training.base_scenario()

    def values(self, x, base_flat):
        """{flat key: value} of the searched keys at unit coordinates ``x`` (d,): vector
        keys whole, their other elements the base's (``base_flat``)."""
        out = {}
        for key, u in zip(self.search, x):
            value = key.value(u)
            if key.index is None:
                out[key.name] = value
            else:
                vector = list(out.get(key.name, base_flat[key.name]))
                vector[key.index] = value
                out[key.name] = vector
        return out

    def start(self, base_flat):
        """The unit coordinates of the base's values: where the search starts."""
        return [key.unit(key.of(base_flat)) for key in self.search]

    def to_mapping(self):
        """The file's mapping as checked (what a tuning directory stores)."""
        return dict(self.mapping)


def resolve_tuning_path(name_or_path):
    """A tuning file given as a path, or as a name under ``config/tuning/``."""
    try:
        return resolve_config_path("tuning", name_or_path)
    except FileNotFoundError:
        raise FileNotFoundError(f"no tuning {str(name_or_path)!r}: not a file and not in "
                                f"{config_dir() / 'tuning'}") from None


def load_tuning(name_or_path):
    """The TuningSpec of a tuning file (a path, or a name under config/tuning/)."""
    path = resolve_tuning_path(name_or_path)
    return tuning_from_mapping(read_file_mapping(path, "tuning"), source=str(path))


def tuning_from_mapping(mapping, source="mapping"):
    """Check a tuning mapping (module docstring) and return its TuningSpec."""
    where = f"tuning {source}"
    if not isinstance(mapping, dict):
        raise ParameterError(f"{where} must hold a mapping")
    unknown = [k for k in mapping if k not in _FIELDS]
    if unknown:
        raise ParameterError(f"{where}: unknown field {unknown[0]}{suggest(unknown[0], _FIELDS)}"
                             f"; fields: {', '.join(_FIELDS)}")
    for required in ("base", "vary", "training", "validation", "search", "objective",
                     "budget"):
        if required not in mapping:
            raise ParameterError(f"{where}: missing field {required}")
    name = str(mapping.get("name", "tuning"))
    overrides = mapping.get("overrides") or {}
    if not isinstance(overrides, dict):
        raise ParameterError(f"{where}: overrides must be a mapping of flat keys")
    training = _campaign(mapping, "training", name, overrides, where)
    base = training.base_scenario()
    validation = _campaign(mapping, "validation", name, overrides, where, base)
    if validation.seed == training.seed:
        raise ParameterError(f"{where}: validation.seed = training.seed = {training.seed}: "
                             f"the held-out flights must be other flights")
    shared = ({flight_seed(training.seed, k) for k in range(training.total)}
              & {flight_seed(validation.seed, k) for k in range(validation.total)})
    if shared:
        raise ParameterError(f"{where}: {len(shared)} validation flights share their "
                             f"simulation seed with a training flight: choose another seed")
    flat = base.flat()
    varied = {d.key.split("[")[0] for d in training.vary} | {d.key for d in training.vary}
    search = _search(mapping["search"], flat, varied, f"{where}: search")
    secondary, goal = _objective(mapping["objective"], f"{where}: objective")
    method, seed, sigma0, popsize = _optimiser(mapping.get("optimiser") or {},
                                               f"{where}: optimiser", len(search))
    evaluations, wall_time = _budget(mapping["budget"], f"{where}: budget",
                                     popsize or 4 + int(3 * math.log(len(search))))
    step = _sensitivity(mapping.get("sensitivity"), f"{where}: sensitivity")
    return TuningSpec(name=name, base=mapping["base"], training=training,
                      validation=validation, search=search, secondary=secondary, goal=goal,
                      description=str(mapping.get("description") or ""),
                      overrides=dict(overrides), method=method, seed=seed, sigma0=sigma0,
                      popsize=popsize, evaluations=evaluations, wall_time=wall_time,
                      sensitivity_step=step, source=source, mapping=dict(mapping))


def _mapping(value, where, fields):
    if not isinstance(value, dict):
        raise ParameterError(f"{where} must be a mapping of {', '.join(fields)}")
    unknown = [k for k in value if k not in fields]
    if unknown:
        raise ParameterError(f"{where}: unknown field {unknown[0]}"
                             f"{suggest(str(unknown[0]), fields)}; fields: {', '.join(fields)}")
    return value


def _campaign(mapping, part, name, overrides, where, base=None):
    """The CampaignSpec of ``training`` or ``validation``."""
    given = _mapping(mapping[part], f"{where}: {part}", ("flights", "seed", "chunk"))
    for required in ("flights", "seed"):
        if required not in given:
            raise ParameterError(f"{where}: {part}: missing field {required}")
    campaign = {"name": f"{name}_{part}", "base": mapping["base"], "overrides": overrides,
                "flights": given["flights"], "seed": given["seed"], "vary": mapping["vary"],
                "chunk": given.get("chunk", given["flights"])}
    return campaign_from_mapping(campaign, source=f"{where.removeprefix('tuning ')} "
                                 f"({part})", base=base)


def _number(value, where, integer=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (
            integer and not isinstance(value, int)) or not math.isfinite(value):
        raise ParameterError(f"{where} = {value!r}: must be a finite "
                             f"{'integer' if integer else 'number'}")
    return value


def _search(search, flat, varied, where):
    if not isinstance(search, dict) or not search:
        raise ParameterError(f"{where} must map at least one design key to its bounds")
    known = scenario_keys()
    out = []
    for text, bounds in search.items():
        key = str(text)
        at = f"{where}.{key}"
        name, _, index = key.partition("[")
        if name not in known:
            raise ParameterError(f"{at}: unknown scenario key {name}{suggest(name, known)}; "
                                 f"swqa-scenario keys lists them")
        spec = known[name]
        if name.split(".")[0] not in SEARCH_SECTIONS:
            raise ParameterError(f"{at}: not a design key: search the sections "
                                 f"{', '.join(SEARCH_SECTIONS)} (the plant's keys are vary's)")
        if key in varied or name in varied:
            raise ParameterError(f"{at}: {name} is varied too: a key is searched or varied")
        element = None
        if index:
            try:
                element = int(index.rstrip("]"))
            except ValueError:
                raise ParameterError(f"{at}: write an element as key[i]") from None
            if spec.kind != "vector" or not 0 <= element < spec.length or not index.endswith("]"):
                raise ParameterError(f"{at}: {name} has no element {index.rstrip(']')}")
        elif spec.kind == "vector":
            raise ParameterError(f"{at}: {name} is a vector: search its elements, "
                                 f"{name}[0] .. {name}[{spec.length - 1}]")
        elif spec.kind not in ("float", "int"):
            raise ParameterError(f"{at}: {name} is not a number: it cannot be searched")
        bounds = _mapping(bounds, at, ("bounds", "log"))
        pair = bounds.get("bounds")
        if not (isinstance(pair, (list, tuple)) and len(pair) == 2):
            raise ParameterError(f"{at}: give bounds: [lo, hi]")
        integer = spec.kind == "int"
        lo, hi = (_number(v, f"{at}: bounds", integer) for v in pair)
        if not lo < hi:
            raise ParameterError(f"{at}: bounds [{lo:g}, {hi:g}]: lo must be below hi")
        log = bounds.get("log", False)
        if not isinstance(log, bool):
            raise ParameterError(f"{at}: log must be true or false")
        if log and lo <= 0:
            raise ParameterError(f"{at}: log bounds must be > 0, got lo = {lo:g}")
        for bound, label in ((lo, "lo"), (hi, "hi")):
            if element is not None:
                vector = list(flat[name])
                vector[element] = bound
                coerce(spec, vector, f"{at}, bound {label}")
            else:
                coerce(spec, bound, f"{at}, bound {label}")
        s = SearchKey(key, float(lo), float(hi), log, integer)
        value = s.of(flat)
        if not lo <= value <= hi:
            raise ParameterError(f"{at}: the base's value {value:g} lies outside the bounds "
                                 f"[{lo:g}, {hi:g}]: the search starts there")
        out.append(s)
    return tuple(out)


def _objective(objective, where):
    objective = _mapping(objective, where, ("secondary",))
    secondary = _mapping(objective.get("secondary"), f"{where}.secondary", ("metric", "goal"))
    metric = secondary.get("metric")
    numeric = [m for m in METRICS if m not in _TEXT_METRICS]
    if metric not in numeric:
        raise ParameterError(f"{where}.secondary.metric = {metric!r}: not a metric of the "
                             f"campaign table{suggest(str(metric), numeric)}")
    goal = secondary.get("goal", "min")
    if goal not in GOALS:
        raise ParameterError(f"{where}.secondary.goal = {goal!r}: one of {', '.join(GOALS)}")
    return metric, goal


def _optimiser(optimiser, where, dimensions):
    optimiser = _mapping(optimiser, where, ("method", "seed", "sigma0", "popsize"))
    method = optimiser.get("method", "cma")
    if method not in METHODS:
        raise ParameterError(f"{where}.method = {method!r}: unknown; valid: {', '.join(METHODS)}")
    seed = _number(optimiser.get("seed", 1), f"{where}.seed", integer=True)
    if not 0 <= seed < 2 ** 32:
        raise ParameterError(f"{where}.seed = {seed}: must be in [0, 2^32)")
    sigma0 = float(_number(optimiser.get("sigma0", 0.2), f"{where}.sigma0"))
    if not 0 < sigma0 <= 1:
        raise ParameterError(f"{where}.sigma0 = {sigma0:g}: must be in (0, 1] (unit "
                             f"coordinates)")
    popsize = optimiser.get("popsize")
    if popsize is not None:
        popsize = _number(popsize, f"{where}.popsize", integer=True)
        if popsize < 2:
            raise ParameterError(f"{where}.popsize = {popsize}: must be >= 2")
    if dimensions < 2:
        raise ParameterError(f"{where}: CMA-ES needs at least two searched keys")
    return method, seed, sigma0, popsize


def _budget(budget, where, population):
    budget = _mapping(budget, where, ("evaluations", "wall_time"))
    evaluations, wall_time = budget.get("evaluations"), budget.get("wall_time")
    if evaluations is None and wall_time is None:
        raise ParameterError(f"{where}: give evaluations, wall_time or both")
    if evaluations is not None:
        evaluations = _number(evaluations, f"{where}.evaluations", integer=True)
        if evaluations < population:
            raise ParameterError(f"{where}.evaluations = {evaluations}: less than one "
                                 f"generation ({population} candidates)")
    if wall_time is not None:
        wall_time = float(_number(wall_time, f"{where}.wall_time"))
        if wall_time <= 0:
            raise ParameterError(f"{where}.wall_time = {wall_time:g}: must be > 0 [s]")
    return evaluations, wall_time


def _sensitivity(sensitivity, where):
    if sensitivity is None:
        return None
    sensitivity = _mapping(sensitivity, where, ("step",))
    step = float(_number(sensitivity.get("step", 0.25), f"{where}.step"))
    if not 0 < step <= 1:
        raise ParameterError(f"{where}.step = {step:g}: must be in (0, 1] (unit coordinates)")
    return step

