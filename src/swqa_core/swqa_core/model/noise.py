"""Random streams of the plant: one seed per scenario (``simulation.seed``), one fixed
stream per model, drawn in blocks.

    stream = Generator(PCG64(SeedSequence(seed, spawn_key=(STREAMS[model],))))

so the turbulence does not change when the sensor noise is switched on, and a flight is
the same whoever flies it (the offline simulator, the plant node or a campaign) as long
as each model is asked for its draws in the same order. ``BlockNormals`` hands out the
standard normals of a stream in order from blocks drawn with ``standard_normal``;
consecutive draws are the values of one large draw, so the values never depend on the
block size nor on how many a flight asks for at a time: the plant node asks for one
period's, a campaign for a whole flight's at once (the kernels take them as arrays).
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

    ``take_array(count)`` returns the next ``count`` values as a float array (a view of
    the block where it can: read it, do not keep it across calls), ``take(count)`` as a
    list of Python floats.
    """

    def __init__(self, rng, block=4096):
        self._rng = rng
        self._block = int(block)
        self._array = np.empty(0)     # the values drawn, handed out up to _next
        self._next = 0

    def take_array(self, count):
        """The next ``count`` values, a (count,) float array."""
        start, end = self._next, self._next + count
        if end <= len(self._array):
            self._next = end
            return self._array[start:end]
        rest = self._array[start:]
        need = count - len(rest)
        if need >= self._block:           # a long request: drawn at once, nothing left over
            self._array, self._next = np.empty(0), 0
            return np.concatenate([rest, self._rng.standard_normal(need)])
        self._array = self._rng.standard_normal(self._block)
        self._next = need
        return np.concatenate([rest, self._array[:need]]) if len(rest) else self._array[:need]

    def take_into(self, out):
        """The next len(out) values into the float array ``out``."""
        count = len(out)
        start = self._next
        have = min(count, len(self._array) - start)
        out[:have] = self._array[start:start + have]
        self._next = start + have
        if have < count:                  # the rest drawn into ``out`` at once
            self._rng.standard_normal(out=out[have:])
            self._array, self._next = np.empty(0), 0

    def take(self, count):
        """The next ``count`` values, a list of floats."""
        return self.take_array(count).tolist()
