"""Each flight's varied values and seed, from the campaign seed and the key's name alone,
computed for any flight without the others.

Flight k = 0 .. total-1 lies in grid cell c = k // flights; the cells enumerate the grid
keys' Cartesian product in row-major order (the first grid key of the file varies
slowest). Every sampled key draws from its own stream, named by the key: the key's text
(``aircraft.mass``, ``sensors.noise[4]``) is hashed,

    h_1 .. h_4 = the first 16 bytes of SHA-256(key text, UTF-8), four big-endian 32-bit words

and its flights are drawn in blocks of BLOCK = 1024 flights: the values of flights
b BLOCK .. (b + 1) BLOCK - 1 are the first BLOCK draws of

    Generator(PCG64(SeedSequence(seed, spawn_key=(1, h_1, h_2, h_3, h_4, b))))

Flight k's ``simulation.seed`` (its turbulence and sensor noise) is seed * 2^32 + k:
distinct for every flight of every campaign seed (seed < 2^31, fewer than 2^32 flights).
So a flight's values do not depend on how the flights are chunked, on the number of
workers, on the other keys of the file nor on their order: adding, removing or moving a
key leaves every other key's values of each flight as they were (a grid key added moves
flight k to another cell, not the other keys' values of flight k). Any flight costs O(1): one block per
key (cached), the seed by arithmetic; nothing is built for the whole campaign.

    uniform [lo, hi]       lo + (hi - lo) U,  U ~ U[0, 1)
    normal (mean, std)     mean + std N(0, 1); truncated to [lo, hi] by the inverse CDF:
                           F^-1(Phi(a) + U (Phi(b) - Phi(a))), a, b the standardised ends
    choice (v_1..v_m)      v_I, I uniform on 1..m

Result directories written before the draws were named by the key (campaign.yaml
without ``format: 2``) drew by position: key j of the file (grid keys counted) from
SeedSequence(seed, spawn_key=(1, j)), all flights at once, and flight k's seed was the
first word of SeedSequence(seed, spawn_key=(2, k)). ``FlightPlan(..., rule="position")``
reads them that way, so their flights stay what was flown.
"""

import functools
import hashlib

import numpy as np

from .spec import _split, transform

__all__ = ["FlightPlan", "FlightSeeds", "plan_flights", "draw", "flight_seed", "key_words",
           "BLOCK", "RULES"]

BLOCK = 1024                  # flights per block of a key's stream
RULES = ("name", "position")  # how the draws are keyed: this code's, and the old one
_SEED_STRIDE = 2 ** 32        # simulation.seed = seed * _SEED_STRIDE + k


def key_words(key):
    """(h_1, h_2, h_3, h_4): the first 16 bytes of SHA-256 of the key's text (UTF-8) as
    four big-endian 32-bit integers: the name of its stream. ``key``: ``name`` or
    ``name[i]`` (written canonically: ``sensors.noise[ 4]`` is ``sensors.noise[4]``)."""
    name, index = _split(key)
    text = name if index is None else f"{name}[{index}]"
    digest = hashlib.sha256(text.encode("utf-8")).digest()
    return tuple(int.from_bytes(digest[i:i + 4], "big") for i in range(0, 16, 4))


def flight_seed(seed, k):
    """``simulation.seed`` of flight ``k`` of a campaign of seed ``seed``: seed * 2^32 + k."""
    return int(seed) * _SEED_STRIDE + int(k)


def draw(d, count, rng):
    """``count`` numbers of Distribution ``d`` from ``rng`` (a (count,) array), or for
    choice ``count`` of its values (a list)."""
    x = _draw(d, count, rng)
    return [d.params[i] for i in x.tolist()] if d.kind == "choice" else x


def _draw(d, count, rng):
    """``draw``, but the indices 0 .. m-1 of the values of a choice (an int array)."""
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
        return rng.integers(len(d.params), size=count)
    raise ValueError(f"{d.key}: a grid is enumerated, not drawn")


@functools.lru_cache(maxsize=256)
def _block(seed, d, block):
    """The (BLOCK,) read-only draws of Distribution ``d`` for flights block*BLOCK ..
    (block + 1)*BLOCK - 1 (module docstring); cached, thread-safe."""
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(
        seed, spawn_key=(1, *key_words(d.key), block))))
    out = _draw(d, BLOCK, rng)
    out.setflags(write=False)
    return out


class FlightSeeds:
    """The ``simulation.seed`` of every flight, computed when indexed: ``seeds[k]`` (an
    int) or ``seeds[indices]`` (an int64 array); ``len(seeds)`` flights."""

    def __init__(self, seed, total, rule="name"):
        self.seed, self.total, self.rule = int(seed), int(total), rule

    def __len__(self):
        return self.total

    def __getitem__(self, k):
        if isinstance(k, slice):
            k = range(*k.indices(self.total))
        if np.ndim(k) == 0:
            return int(self._of(np.array([_index(k, self.total)]))[0])
        return self._of(_indices(k, self.total))

    def _of(self, indices):
        if self.rule == "position":
            return np.array([np.random.SeedSequence(self.seed, spawn_key=(2, int(k)))
                             .generate_state(1)[0] for k in indices], dtype=np.int64)
        return np.int64(self.seed) * np.int64(_SEED_STRIDE) + indices


class FlightPlan:
    """The values and seeds of the flights of a campaign, each computed when asked for.

    Parameters
    ----------
    spec : CampaignSpec
    base : dict
        {flat key: value} of the resolved base scenario.
    rule : str
        How the draws are keyed, one of RULES: ``name`` (this code; module docstring) or
        ``position`` (result directories written before, read as they were flown).

    Attributes
    ----------
    total : int
        Flights in all.
    seeds : FlightSeeds
        Each flight's simulation.seed, indexable by a flight or an array of flights.
    """

    def __init__(self, spec, base, rule="name"):
        if rule not in RULES:
            raise ValueError(f"draws keyed by {rule!r}: one of {', '.join(RULES)}")
        self.spec, self.base, self.rule = spec, base, rule
        self.total = spec.total
        self.seeds = FlightSeeds(spec.seed, self.total, rule)

    def values(self, indices):
        """{varied key (as in the file, in its order): list of the values of flights
        ``indices``} (after ``relative``; an element key's values are numbers, a whole
        vector key's lists)."""
        indices = _indices(indices, self.total)
        grid = self.spec.grid
        coordinates = {}
        if grid:
            cells = np.unravel_index(indices // self.spec.flights,
                                     tuple(len(d.params) for d in grid))
            coordinates = {d.key: position for d, position in zip(grid, cells)}
        out = {}
        for j, d in enumerate(self.spec.vary):
            if not d.sampled:
                picked = [d.params[i] for i in coordinates[d.key].tolist()]
            elif d.kind == "choice":
                picked = [d.params[i] for i in self._numbers(j, d, indices).tolist()]
            else:
                picked = self._numbers(j, d, indices).tolist()
            out[d.key] = [_value(d, x, self.base) for x in picked]
        return out

    def _numbers(self, j, d, indices):
        """The draws of sampled key ``d`` (j-th of the file) for flights ``indices``."""
        if self.rule == "position":
            if not len(indices):
                return np.zeros(0)
            rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(
                self.spec.seed, spawn_key=(1, j))))
            return _draw(d, int(indices.max()) + 1, rng)[indices]
        blocks, offsets = np.divmod(indices, BLOCK)
        out = None
        for b in np.unique(blocks).tolist():
            numbers = _block(self.spec.seed, d, b)
            if out is None:
                out = np.empty(len(indices), dtype=numbers.dtype)
            mask = blocks == b
            out[mask] = numbers[offsets[mask]]
        return out if out is not None else np.zeros(0)

    def overrides(self, k):
        """{flat key: value} that make flight ``k`` of the base scenario (with_values)."""
        return self.overrides_of([k])[0]

    def overrides_of(self, indices):
        """``overrides`` of each of flights ``indices``, in order (a list)."""
        indices = _indices(indices, self.total)
        values = self.values(indices)
        seeds = self.seeds[indices].tolist()
        out = []
        for i, k in enumerate(indices.tolist()):
            o = {"simulation.seed": seeds[i], "name": f"{self.spec.name}_{k}"}
            for key, column in values.items():
                name, index = _split(key)
                if index is None:
                    o[name] = column[i]
                else:
                    vector = list(o.get(name, self.base[name]))
                    vector[index] = column[i]
                    o[name] = tuple(vector)
            out.append(o)
        return out

    def columns(self, indices):
        """{column: list} of the varied values of flights ``indices`` for the result
        table (one column per element of a whole vector key)."""
        values = self.values(indices)
        out = {}
        for d in self.spec.vary:
            names = d.columns(self.base)
            if len(names) == 1:
                out[names[0]] = values[d.key]
            else:
                for i, column in enumerate(names):
                    out[column] = [float(v[i]) for v in values[d.key]]
        return out


def plan_flights(spec, base=None, rule="name"):
    """The FlightPlan of CampaignSpec ``spec`` (nothing is computed until a flight is
    asked for); ``base``: the flat values of its resolved base scenario (resolved here
    when omitted); ``rule``: one of RULES."""
    base = base if base is not None else spec.base_scenario().flat()
    return FlightPlan(spec, base, rule)


def _index(k, total):
    k = int(k)
    if not 0 <= k < total:
        raise IndexError(f"flight {k}: the campaign has flights 0..{total - 1}")
    return k


def _indices(indices, total):
    """``indices`` (a range, list or array of flights) as an int64 array, checked."""
    if isinstance(indices, range):
        out = np.arange(indices.start, indices.stop, indices.step, dtype=np.int64)
    else:
        out = np.asarray(indices, dtype=np.int64).reshape(-1)
    if len(out) and (out.min() < 0 or out.max() >= total):
        bad = out[(out < 0) | (out >= total)][0]
        raise IndexError(f"flight {bad}: the campaign has flights 0..{total - 1}")
    return out


def _value(d, x, base):
    value = transform(d, x, base)
    return list(value) if isinstance(value, tuple) and "[" not in d.key else value
