"""Random streams of the plant: one seed per scenario (``simulation.seed``), one fixed
stream per model, drawn in blocks.

    stream = Generator(PCG64(SeedSequence(seed, spawn_key=(STREAMS[model],))))

so the turbulence does not change when the sensor noise is switched on, and a flight is
the same whoever flies it (the offline simulator or the plant node) as long as each model
is asked for its draws in the same order. ``BlockNormals`` hands out the standard normals
of a stream in order from blocks drawn with ``standard_normal``; consecutive blocks are
the values of one large draw, so the values never depend on the block size nor on how
many a flight asks for.
"""

import numpy as np

__all__ = ["STREAMS", "random_stream", "BlockNormals"]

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
            self._values = self._rng.standard_normal(self._block).tolist()
            more = min(count - len(out), self._block)
            out += self._values[:more]
            self._next = more
        return out
