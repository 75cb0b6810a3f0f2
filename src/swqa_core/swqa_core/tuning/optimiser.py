"""CMA-ES (pycma) over the unit cube of the searched keys, seeded and replayable.

The search runs in unit coordinates u in [0, 1]^d (``SearchKey.value`` maps them to the
keys' values, linearly or on a log scale), with pycma's ``BoundTransform`` keeping every
candidate inside the cube; it minimises -J (evaluate.py). pycma draws its samples from
numpy's global random state; ``CmaSearch`` keeps a state of its own (seeded by the
tuning file's ``optimiser.seed``) and swaps it in for each call only, so nothing else
that draws from numpy's global state (a library, a test) changes the candidates, and the
same seed asks the same candidates. A stopped tuning is resumed by asking and telling
again every generation it stored (``replay``): pycma is deterministic given its draws
and the values told, so the optimiser's state after the replay is the state of the run
that was stopped, bit for bit.

pycma's own stopping rules on x and f are switched off (a campaign's P(success) is
piecewise constant: flat generations are normal, not convergence); the budget stops
the search (search.py), and so do pycma's numerical checks (a degenerate covariance).
"""

import contextlib

import numpy as np

__all__ = ["CmaSearch", "cma_version"]


def cma_version():
    import cma
    return cma.__version__


@contextlib.contextmanager
def _random_state(state):
    """numpy's global random state set to ``state`` (a RandomState) inside the block."""
    saved = np.random.get_state()
    np.random.set_state(state.get_state())
    try:
        yield
    finally:
        state.set_state(np.random.get_state())
        np.random.set_state(saved)


class CmaSearch:
    """CMA-ES in the unit cube: ``ask`` a generation, ``tell`` its values (to minimise).

    Parameters
    ----------
    x0 : (d,) array_like in [0, 1], the start (the base's design).
    sigma0 : float, the initial step in unit coordinates.
    popsize : int, candidates per generation.
    seed : int, seeds the optimiser's own random state.
    """

    def __init__(self, x0, sigma0, popsize, seed):
        import cma
        self._state = np.random.RandomState(seed)
        options = {"seed": np.nan, "bounds": [0.0, 1.0], "popsize": popsize,
                   "verbose": -9, "verb_log": 0, "verb_disp": 0, "tolfun": 0, "tolx": 0,
                   "tolfunhist": 0, "tolflatfitness": 10 ** 9, "tolstagnation": 10 ** 9,
                   "tolfunrel": 0, "tolxstagnation": 0, "maxiter": np.inf}
        start = np.clip(np.asarray(x0, dtype=float), 0.0, 1.0)
        with _random_state(self._state):
            self._es = cma.CMAEvolutionStrategy(start.tolist(), sigma0, options)
        self.generation = 0

    def ask(self):
        """(popsize, d) array of the next generation's candidates, each in [0, 1]^d."""
        with _random_state(self._state):
            return np.array([np.asarray(x, dtype=float) for x in self._es.ask()])

    def tell(self, candidates, values):
        """Tell the values (to minimise) of the generation just asked."""
        with _random_state(self._state):
            self._es.tell([np.asarray(x) for x in candidates], [float(v) for v in values])
        self.generation += 1

    def stop(self):
        """{reason: value} of pycma's checks that stopped it ({} while it runs)."""
        return dict(self._es.stop())

    @property
    def sigma(self):
        return float(self._es.sigma)

    def spread(self):
        """(d,) standard deviations of the search distribution per coordinate,
        sigma sqrt(diag C) [unit coordinates]."""
        return self.sigma * np.sqrt(np.diag(self._es.C))

    def mean(self):
        """(d,) mean of the search distribution (pycma's xmean, in the cube)."""
        return np.clip(np.asarray(self._es.mean, dtype=float), 0.0, 1.0)
