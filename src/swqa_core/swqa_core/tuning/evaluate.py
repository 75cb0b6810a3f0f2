"""A candidate design flown on the training flights, and its score.

A candidate is the base scenario with the searched keys set (``TuningSpec.values``). Its
training campaign is the spec's training campaign with those values among the
overrides: the same ``vary``, flights and seed for every candidate, so every candidate
flies the very same flights (the plant's values and each flight's ``simulation.seed``:
common random numbers), and two candidates differ by their design alone.

A chunk of a candidate's flights is a task (``fly_chunk``): it rebuilds the flights from
the text of the candidate's campaign (the campaign mapping and the resolved base, as a
campaign's campaign.yaml holds them) and flies them with the campaign engine
(``campaign.engine.fly_flights``), in this process or on a Dask worker (``Executor``).
A design that the candidate's scenario refuses ((IV.4) fails at some k, a filter that is
not Hurwitz) gives refused rows, as in any campaign: it is scored, never raised.

The score to maximise (``score``), with n training flights, k successes, s the mean of
the secondary metric over the flown flights (s' = s to minimise, -s to maximise):

.. math::

    J = \\frac{k + b}{n}, \\qquad b = \\frac{1}{2}\\Big(1 - \\frac{s'}{1 + |s'|}\\Big)
    \\in (0, 1),

so that one more success always outweighs the secondary, which breaks ties (b = 0 when
no flight flew). A refused design scores below every design that flies: with m = min_k
lambda_k* (k = 1..N) of (IV.4),

.. math::

    J = -1 + \\frac{m}{1 + |m|} \\in (-2, -1] \\quad (m \\le 0), \\qquad J = -2
    \\quad \\text{otherwise (the margins cannot be computed, or another check failed)},

which still points the search back towards (IV.4): CMA-ES uses the ranks of J only.
"""

import hashlib
import math
from dataclasses import dataclass

import numpy as np
import yaml

from ..analysis.outcome import REFUSED
from ..campaign.engine import DesignCache, fly_flights
from ..campaign.results import chunk_table
from ..campaign.worker import flight_scenarios, planned
from ..campaign.spec import campaign_from_mapping
from ..errors import SwqaError
from ..scenario.loader import to_yaml

__all__ = ["Score", "score", "candidate_campaign", "campaign_text", "fly_chunk",
           "design_summary", "Executor"]


@dataclass(frozen=True)
class Score:
    """What a candidate achieved on the training flights (module docstring).

    flights, flown, successes : counts (a refused flight counts against P(success)).
    secondary : mean of the secondary metric over the flown flights (NaN: none flew).
    margin : min lambda_k* of (IV.4) over k = 1..N (NaN: not computable).
    refused : why the design was refused ('' when it flew).
    value : J.
    """

    flights: int
    flown: int
    successes: int
    secondary: float
    margin: float
    refused: str
    value: float

    @property
    def rate(self):
        """P(success) over the training flights."""
        return self.successes / self.flights if self.flights else math.nan


def score(outcome, secondary, goal, margin):
    """The Score of a candidate's rows.

    Parameters
    ----------
    outcome : sequence of str, each flight's outcome (``refused`` included).
    secondary : (F,) array_like of the secondary metric per flight (NaN where none).
    goal : 'min' or 'max'.
    margin : float, min lambda_k* (k = 1..N) of the candidate's design, NaN if unknown.

    Returns
    -------
    Score : J of the module docstring; a candidate none of whose flights flew (the
        design refused) scores by ``margin``.
    """
    outcome = list(outcome)
    n = len(outcome)
    flew = np.array([o != REFUSED for o in outcome], dtype=bool)
    k = sum(o == "success" for o in outcome)
    values = np.asarray(secondary, dtype=float)[flew]
    values = values[np.isfinite(values)]
    s = float(values.mean()) if values.size else math.nan
    if not flew.any():
        refused = "every flight refused"
        if math.isfinite(margin) and margin <= 0.0:
            value = -1.0 + margin / (1.0 + abs(margin))
        else:
            value = -2.0
        return Score(n, 0, 0, s, margin, refused, value)
    sign = 1.0 if goal == "min" else -1.0
    bonus = 0.0 if math.isnan(s) else 0.5 * (1.0 - sign * s / (1.0 + abs(s)))
    return Score(n, int(flew.sum()), int(k), s, margin, "", (k + bonus) / n)


def candidate_campaign(spec, values, label, part="training"):
    """The CampaignSpec of the training (or validation) flights of a candidate whose
    searched keys are ``values`` ({flat key: value}; {} for the base's design)."""
    campaign = getattr(spec, part)
    mapping = campaign.to_mapping()
    mapping["overrides"] = {**mapping["overrides"], **values}
    mapping["name"] = f"{spec.name}_{label}"
    return campaign_from_mapping(mapping, source=f"{spec.source} ({part}, {label})")


def campaign_text(campaign, base):
    """The text a chunk task rebuilds the flights from: the campaign mapping and its
    resolved base scenario (YAML; floats as repr, so exactly)."""
    return yaml.safe_dump({"campaign": campaign.to_mapping(),
                           "base": yaml.safe_load(to_yaml(base))}, sort_keys=False, width=100)


def fly_chunk(text, start, stop):
    """The table rows (campaign.results.chunk_table) of flights [start, stop) of the
    campaign whose ``campaign_text`` is ``text``: what a task runs, in this process or
    on a worker. No series are kept (a candidate's report needs its rows only)."""
    base, plan = planned(text, source="a candidate")
    scenarios = flight_scenarios(base, plan, range(start, stop))
    outcome = fly_flights(scenarios, DesignCache(), np.zeros(0))
    table = chunk_table(plan, range(start, stop), outcome)
    return {name: (np.asarray(column).tolist() if isinstance(column, np.ndarray) else
                   list(column)) for name, column in table.items()}


def design_summary(scenario):
    """{margins, closed_loop, filter, refused} of the scenario's design: lambda_k* of
    (IV.4) for k = 0..N on the check model, sigma(A-bar - B F), eig(A_kappa), and why the
    design is refused ('' when it is not). Values it cannot compute are None."""
    out = {"margins": None, "closed_loop": None, "filter": None, "refused": ""}
    try:
        scenario.controller_design()
    except SwqaError as exc:
        out["refused"] = str(exc)
    try:
        design = scenario.controller_design(enforce=False)
    except SwqaError:          # the filter failed: the margins of the LQ design alone
        out["margins"] = _margins(scenario)
        return out
    out["margins"] = [float(v) for v in design.margins]
    out["closed_loop"] = [complex(v) for v in design.design.closed_loop_eigenvalues]
    if design.bj_filter is not None and design.filter_config.enabled:
        out["filter"] = [complex(v) for v in design.bj_filter.eigenvalues]
    return out


def _margins(scenario):
    """lambda_k* of (IV.4), k = 0..N, of the scenario's LQ design on its check model (as
    design.controller_design computes them), or None when they cannot be computed."""
    from ..design.linear_model import input_matrix, model_matrices
    from ..design.lq_design import lq_design, stability_margins
    config = scenario.design
    try:
        path = scenario.reference_path()
        models = model_matrices(path, config.check_model)
        check = lq_design(models[config.j], input_matrix(path.model.params),
                          np.diag(config.Q0), np.diag(config.R))
        return [float(v) for v in stability_margins(check, models)]
    except (SwqaError, IndexError):
        return None


def min_margin(summary):
    """min lambda_k* over k = 1..N of a design_summary, NaN when not computed."""
    margins = summary["margins"]
    return min(margins[1:]) if margins else math.nan


class Executor:
    """Where the tasks run: in this process (``workers`` 0, no ``address``), on a
    campaign.pool.WorkerPool of ``workers`` processes (started on entering, closed on
    leaving), or on the Dask scheduler at ``address``.

    ``map(tasks)`` runs [(key, function, args)] and yields (key, result) as each ends;
    ``campaign_arguments`` are what ``campaign.parallel.run_campaign`` takes to run on
    the same workers.
    """

    def __init__(self, workers=0, address=None):
        if workers < 0:
            raise ValueError("workers must be >= 0")
        self.workers, self.address = workers, address
        self._pool = self._client = None

    @property
    def where(self):
        return (f"Dask scheduler {self.address}" if self.address else
                f"{self.workers} worker processes" if self.workers else "in-process")

    def __enter__(self):
        if self.address is not None:
            from dask.distributed import Client
            self._client = Client(self.address)
        elif self.workers:
            from ..campaign.pool import WorkerPool
            self._pool = WorkerPool(self.workers).__enter__()
        return self

    def __exit__(self, *exc):
        if self._client is not None:
            self._client.close()
        if self._pool is not None:
            self._pool.__exit__(*exc)
        self._client = self._pool = None
        return False

    @property
    def campaign_arguments(self):
        """{address} or {pool} for run_campaign: this executor's workers, if any."""
        if self._client is not None:
            return {"address": self._client.scheduler.address}
        if self._pool is not None:
            return {"pool": self._pool}
        return {}

    def map(self, tasks):
        if self._pool is not None:
            yield from self._map_pool(tasks)
            return
        if self._client is None:
            for key, function, args in tasks:
                yield key, function(*args)
            return
        from dask.distributed import as_completed
        futures = {self._client.submit(function, *args, key=f"swqa-tune-{key}-"
                                       f"{hashlib.sha256(repr(args).encode()).hexdigest()[:12]}",
                                       pure=False): key
                   for key, function, args in tasks}
        for future in as_completed(futures):
            yield futures[future], future.result()

    def _map_pool(self, tasks):
        from concurrent.futures import as_completed
        from concurrent.futures.process import BrokenProcessPool
        futures = {self._pool.submit(function, *args): key for key, function, args in tasks}
        for future in as_completed(futures):
            try:
                result = future.result()
            except BrokenProcessPool as exc:
                raise SwqaError(f"{self._pool.failure(exc)} while evaluating "
                                f"{futures[future]}; run the same command again to "
                                f"continue") from None
            yield futures[future], result
