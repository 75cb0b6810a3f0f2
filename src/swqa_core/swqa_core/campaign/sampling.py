"""Each flight's varied values and seed, from the campaign seed alone.

Flight k = 0 .. total-1 lies in grid cell c = k // flights; the cells enumerate the grid
keys' Cartesian product in row-major order (the first grid key of the file varies
slowest). Every sampled key j (in the order of the file) draws the values of all flights
at once from its own stream

    Generator(PCG64(SeedSequence(seed, spawn_key=(1, j))))

and flight k's ``simulation.seed`` (its turbulence and sensor noise) is the first word
of SeedSequence(seed, spawn_key=(2, k)). So a flight's values do not depend on how the
flights are chunked, on the number of workers, nor on the other keys of the file.

    uniform [lo, hi]       lo + (hi - lo) U,  U ~ U[0, 1)
    normal (mean, std)     mean + std N(0, 1); truncated to [lo, hi] by the inverse CDF:
                           F^-1(Phi(a) + U (Phi(b) - Phi(a))), a, b the standardised ends
    choice (v_1..v_m)      v_I, I uniform on 1..m
"""

from dataclasses import dataclass

import numpy as np

from .spec import _split, transform

__all__ = ["FlightPlan", "plan_flights", "draw", "flight_seed"]


def flight_seed(seed, k):
    """``simulation.seed`` of flight ``k`` of a campaign of seed ``seed``."""
    return int(np.random.SeedSequence(seed, spawn_key=(2, k)).generate_state(1)[0])


def draw(d, count, rng):
    """``count`` numbers (or values, for choice) of Distribution ``d`` from ``rng``."""
    if d.kind == "uniform":
        lo, hi = d.params
        return rng.uniform(lo, hi, count)
    if d.kind == "normal":
        mean, std, lo, hi = d.params
        if np.isfinite(lo) or np.isfinite(hi):
            from scipy.stats import truncnorm
            return truncnorm.ppf(rng.random(count), (lo - mean) / std, (hi - mean) / std,
                                 loc=mean, scale=std)
        return rng.normal(mean, std, count)
    if d.kind == "choice":
        return [d.params[i] for i in rng.integers(len(d.params), size=count)]
    raise ValueError(f"{d.key}: a grid is enumerated, not drawn")


@dataclass(frozen=True)
class FlightPlan:
    """The values and seeds of every flight of a campaign.

    spec : CampaignSpec; base : {flat key: value} of the resolved base scenario.
    values : {varied key (as in the file): list of ``total`` values of the key} (after
        ``relative``; an element key's values are numbers).
    seeds : (total,) int array, each flight's simulation.seed.
    """

    spec: object
    base: dict
    values: dict
    seeds: np.ndarray

    @property
    def total(self):
        return len(self.seeds)

    def overrides(self, k):
        """{flat key: value} that make flight ``k`` of the base scenario (with_values)."""
        out = {"simulation.seed": int(self.seeds[k]), "name": f"{self.spec.name}_{k}"}
        for key, values in self.values.items():
            name, index = _split(key)
            if index is None:
                out[name] = values[k]
            else:
                vector = list(out.get(name, self.base[name]))
                vector[index] = values[k]
                out[name] = tuple(vector)
        return out

    def columns(self, indices):
        """{column: list} of the varied values of flights ``indices`` for the result
        table (one column per element of a whole vector key)."""
        out = {}
        for d in self.spec.vary:
            names = d.columns(self.base)
            values = [self.values[d.key][k] for k in indices]
            if len(names) == 1:
                out[names[0]] = values
            else:
                for i, column in enumerate(names):
                    out[column] = [float(v[i]) for v in values]
        return out


def plan_flights(spec, base=None):
    """The FlightPlan of CampaignSpec ``spec``; ``base``: the flat values of its resolved
    base scenario (resolved here when omitted)."""
    base = base if base is not None else spec.base_scenario().flat()
    total, n = spec.total, spec.flights
    grid = spec.grid
    shape = tuple(len(d.params) for d in grid)
    cell = np.arange(total) // n
    coordinates = np.unravel_index(cell, shape) if grid else ()
    values = {}
    for position, d in zip(coordinates, grid):
        values[d.key] = [_value(d, d.params[i], base) for i in position]
    for j, d in enumerate(spec.vary):
        if not d.sampled:
            continue
        rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(
            spec.seed, spawn_key=(1, j))))
        drawn = draw(d, total, rng)
        values[d.key] = [_value(d, x, base) for x in
                         (drawn.tolist() if isinstance(drawn, np.ndarray) else drawn)]
    values = {d.key: values[d.key] for d in spec.vary}          # in the file's order
    seeds = np.array([flight_seed(spec.seed, k) for k in range(total)], dtype=np.int64)
    return FlightPlan(spec, base, values, seeds)


def _value(d, x, base):
    value = transform(d, x, base)
    return list(value) if isinstance(value, tuple) and "[" not in d.key else value
