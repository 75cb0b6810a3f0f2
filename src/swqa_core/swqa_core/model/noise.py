"""Random streams of the plant: one seed per scenario (``simulation.seed``), one fixed
stream per model, drawn in blocks.

    stream = Generator(PCG64(SeedSequence(seed, spawn_key=(STREAMS[model],))))

so the turbulence does not change when the sensor noise is switched on, and a flight is
the same whoever flies it (the offline simulator or the plant node) as long as each model
is asked for its draws in the same order. ``BlockNormals`` hands out the standard normals
of a stream in order from blocks drawn with ``standard_normal``; consecutive blocks are
the values of one large draw, so the values never depend on the block size nor on how
many a flight asks for. ``swqa_core.batch.stack`` of the BlockNormals of F flights is a
``StackedNormals``: each flight's stream continues where it was, F values per draw.
"""

import numpy as np

__all__ = ["STREAMS", "random_stream", "BlockNormals", "StackedNormals"]

STREAMS = {"dryden": 1, "sensors": 2}


def random_stream(seed, model):
    """The numpy Generator of ``model`` (a key of STREAMS) for scenario seed ``seed``."""
    return np.random.Generator(np.random.PCG64(
        np.random.SeedSequence(int(seed), spawn_key=(STREAMS[model],))))


class BlockNormals:
    """Independent N(0, 1) floats of one stream, in order, drawn ``block`` at a time.

    ``take(count)`` returns the next ``count`` values as a list of Python floats (no numpy
    in the caller's per-step code); a model that needs rows of k values takes k at a time.
    """

    def __init__(self, rng, block=4096):
        self._rng = rng
        self._block = int(block)
        self._array = np.empty(0)     # the block as drawn; _values as floats
        self._values = []
        self._next = 0

    def take(self, count):
        """The next ``count`` values, a list of floats."""
        start, end = self._next, self._next + count
        if end <= len(self._values):
            self._next = end
            return self._values[start:end]
        out = self._values[start:]
        while len(out) < count:
            self._array = self._rng.standard_normal(self._block)
            self._values = self._array.tolist()
            more = min(count - len(out), self._block)
            out += self._values[:more]
            self._next = more
        return out

    @classmethod
    def _stack(cls, streams):
        """The StackedNormals of the streams of F flights (swqa_core.batch.stack)."""
        if any(s._next != streams[0]._next or len(s._values) != len(streams[0]._values)
               for s in streams):
            raise ValueError("streams at different positions cannot be stacked")
        return StackedNormals([s._rng for s in streams], np.array([s._array for s in streams]),
                              streams[0]._next)

    def _structure(self):
        return (BlockNormals, self._next, len(self._values))


class StackedNormals:
    """The N(0, 1) streams of F flights, in step: ``take(count)`` returns a (count, F)
    array whose column f holds the next ``count`` values of stream f, the values its
    BlockNormals would hand out.

    Parameters
    ----------
    rngs : F numpy Generators, each where its flight's BlockNormals left it.
    values : (F, k) array, the values each stream drew but did not hand out yet from
        column ``start`` on.
    start : int.
    block : int, values drawn per stream at a time (the values do not depend on it).
    """

    def __init__(self, rngs, values, start, block=8192):
        self._rngs = list(rngs)
        self._values = values
        self._next = int(start)
        self._block = int(block)

    def take(self, count):
        """(count, F) array of the next ``count`` values of each stream."""
        start, end = self._next, self._next + count
        if end <= self._values.shape[1]:
            self._next = end
            return self._values[:, start:end].T
        parts = [self._values[:, start:]]
        have = parts[0].shape[1]
        while have < count:
            self._values = np.array([rng.standard_normal(self._block) for rng in self._rngs])
            more = min(count - have, self._block)
            parts.append(self._values[:, :more])
            have += more
            self._next = more
        return np.concatenate(parts, axis=1).T
