"""The tuning run: CMA-ES over the searched keys, each generation flown as one batch on
the training flights; then the sensitivity profile, the held-out validation, the record
and the tuned scenario file.

    generation g     ask the popsize candidates; fly every chunk of every candidate at
                     once (evaluate.Executor: in this process, worker processes or a Dask
                     scheduler); store each candidate with its rows as it completes;
                     tell the optimiser -J of each
    budget           a new generation starts only if it fits: g popsize + popsize <=
                     evaluations, and the wall time spent on the search (over every
                     run) is below wall_time
    best             the candidate of largest J (the lowest index among equals)
    sensitivity      each key at -step and +step from the best (unit coordinates,
                     clipped to the bounds), the others at the best's: on the same
                     training flights; never told to the optimiser
    validation       the base's design and the best, each flown on the held-out campaign
                     (campaign.parallel.run_campaign into DIR/validation/)

The reference, the base's design, is flown on the training flights too (``paper``), in
the first batch, so the report can set the training rates beside the held-out ones.

Stopping and running again resumes: the candidates on disk are asked and told again
(optimiser.CmaSearch replays bit for bit, and each stored candidate's coordinates must be
the ones asked), a generation stopped half-way flies its missing candidates only, a
validation campaign continues from its chunks.
"""

import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from ..campaign.engine import DesignCache, fly_flights
from ..campaign.parallel import run_campaign
from ..campaign.results import chunk_table
from ..campaign.sampling import plan_flights
from ..errors import ParameterError
from ..scenario.loader import nested, to_yaml
from .evaluate import (Executor, campaign_text, candidate_campaign, design_summary,
                       fly_chunk, min_margin, score)
from .optimiser import CmaSearch
from .store import TuningDirectory, write_csv

__all__ = ["Candidate", "tune", "PAIRED_METRICS", "scenario_file_text", "write_record"]

# The metrics the paired tables keep of each design (beside the secondary).
PAIRED_METRICS = ("time_to_level", "iae_y", "altitude_lost", "alpha_abs_max_deg",
                  "stall_time", "stall_margin", "level_margin", "pitch_rate_margin",
                  "pitch_attitude_margin", "altitude_loss_margin", "max_thrust",
                  "final_airspeed")
PAPER = "paper"


@dataclass
class Candidate:
    """An evaluated candidate: ``label`` (NNNNN, ``paper``, ``sK-``/``sK+``),
    ``generation`` and ``member`` (-1 outside the search), unit coordinates ``x``,
    ``values`` {flat key: value}, its Score and its rows {column: list}."""

    label: str
    generation: int
    member: int
    x: tuple
    values: dict
    score: object
    rows: dict


def tune(spec, directory, workers=0, address=None, evaluations=None, wall_time=None,
         validate=True, progress=sys.stderr):
    """Run (or continue) the tuning of TuningSpec ``spec`` in ``directory``.

    Parameters
    ----------
    spec : TuningSpec.
    directory : path of the tuning directory (store.py).
    workers, address : where the flights fly (evaluate.Executor).
    evaluations, wall_time : the budget [candidates], [s]; None: the file's.
    validate : fly the held-out campaign and write the record (False: the search only).
    progress : a stream for one line per generation, or None.

    Returns
    -------
    dict : the record's result (result.yaml), with ``candidates`` [Candidate].
    """
    evaluations = spec.evaluations if evaluations is None else evaluations
    wall_time = spec.wall_time if wall_time is None else wall_time
    if evaluations is None and wall_time is None:
        raise ParameterError("swqa-tune: no budget: give evaluations or a wall time")
    base = spec.base_scenario()
    flat = base.flat()
    store = TuningDirectory(directory)
    store.create(spec, base)
    store.clean()
    popsize = spec.population
    search = CmaSearch(spec.start(flat), spec.sigma0, popsize, spec.seed)
    candidates, reason = [], None
    say = (lambda line: print(line, file=progress, flush=True)) if progress else (lambda _: None)
    with Executor(workers, address) as executor:
        paper = _stored(store, PAPER, spec)
        if paper is not None:
            _check_flights(spec, flat, paper.rows, store)
        generation = 0
        while True:
            asked = search.ask()
            labels = [f"{generation * popsize + i:05d}" for i in range(popsize)]
            have = {label: _stored(store, label, spec) for label in labels}
            if not any(have.values()):
                spent = store.wall_time("search")
                if evaluations is not None and (generation + 1) * popsize > evaluations:
                    reason = f"budget: {evaluations} evaluations"
                    break
                if wall_time is not None and spent >= wall_time:
                    reason = f"budget: {wall_time:g} s of wall time"
                    break
            for label, x in zip(labels, asked):
                if have[label] is not None and not np.allclose(have[label].x, x, rtol=0,
                                                               atol=1e-12):
                    raise ParameterError(
                        f"{store.path}: candidate {label} on disk is not the one the "
                        f"optimiser asks now (another pycma or numpy?): remove the directory")
            todo = [(label, x.tolist(), generation, i) for i, (label, x) in
                    enumerate(zip(labels, asked)) if have[label] is None]
            if paper is None:
                todo.append((PAPER, spec.start(flat), -1, -1))
            started = time.perf_counter()
            flown = _evaluate(spec, base, store, executor, todo)
            if todo:
                store.add_wall_time("search", time.perf_counter() - started)
            have.update({c.label: c for c in flown})
            paper = have.pop(PAPER, paper)
            members = [have[label] for label in labels]
            search.tell(asked, [-c.score.value for c in members])
            candidates += members
            if any(label in {c.label for c in flown} for label in labels):
                say(_progress_line(generation, candidates, members, evaluations,
                                   store.wall_time("search")))
            generation += 1
            stopped = search.stop()
            if stopped:
                reason = "pycma: " + ", ".join(f"{k} {v}" for k, v in stopped.items())
                break
        best = max(candidates, key=lambda c: (c.score.value, -int(c.label))) \
            if candidates else None
        if best is None:
            raise ParameterError(f"swqa-tune: the budget leaves no generation to fly "
                                 f"({popsize} candidates each)")
        profile = []
        if spec.sensitivity_step:
            started = time.perf_counter()
            todo = _profile_todo(spec, best)
            have = {label: _stored(store, label, spec) for label, *_ in todo}
            for label, x, *_ in todo:       # of an earlier best (a continued search)
                if have[label] is not None and list(have[label].x) != x:
                    have[label] = None
            flown = _evaluate(spec, base, store, executor,
                              [t for t in todo if have[t[0]] is None])
            if flown:
                store.add_wall_time("sensitivity", time.perf_counter() - started)
            have.update({c.label: c for c in flown})
            profile = [have[label] for label, *_ in todo]
            say(f"swqa-tune: sensitivity profile: {len(profile)} candidates")
        result = {"best": best, "paper": paper, "candidates": candidates,
                  "budget": {"evaluations": evaluations, "wall_time": wall_time},
                  "profile": profile, "search": search, "reason": reason,
                  "executor": executor.where}
        if validate:
            started = time.perf_counter()
            result["validation"] = _validate(spec, store, best, executor, say)
            store.add_wall_time("validation", time.perf_counter() - started)
    if validate:
        result["record"] = write_record(spec, store, result, base)
    return result


def _check_flights(spec, flat, rows, store):
    """ParameterError when the training flights drawn today are not those on disk."""
    plan = plan_flights(spec.training, flat)
    table = plan.columns(range(plan.total))
    same = list(rows["seed"]) == [int(plan.seeds[k]) for k in range(plan.total)] and all(
        list(rows[name]) == [float(v) if isinstance(v, (int, float)) else v for v in column]
        for name, column in table.items())
    if not same:
        raise ParameterError(f"{store.path}: the training flights drawn today are not the "
                             f"ones its candidates flew (the campaign sampling changed?): "
                             f"remove the directory")


def _progress_line(generation, candidates, members, evaluations, spent):
    best = max(candidates, key=lambda c: (c.score.value, -int(c.label)))
    top = max(members, key=lambda c: c.score.value).score
    budget = f"/{evaluations}" if evaluations is not None else ""
    return (f"swqa-tune: generation {generation}: {len(candidates)}{budget} candidates, "
            f"{spent:.0f} s; this generation: best {_counts(top)}, median "
            f"{median_text(members)}; best so far: candidate {best.label}, "
            f"{_counts(best.score)}")


def median_text(members):
    """The median J of a generation, as successes of the flights ('refused' below 0)."""
    value = float(np.median([c.score.value for c in members]))
    n = members[0].score.flights
    return "refused" if value < 0 else f"{math.floor(n * value)}/{n}"


def _counts(s):
    if s.refused:
        return f"refused (min lambda_k* {s.margin:.3g})"
    return f"{s.successes}/{s.flights} = {s.rate:.1%} (secondary {s.secondary:.4g})"


def _stored(store, label, spec):
    """The Candidate ``label`` on disk, or None."""
    if not store.has(label):
        return None
    info, rows = store.read_candidate(label)
    return Candidate(label, info["generation"], info["member"], tuple(info["x"]),
                     info["values"], score(rows["outcome"], rows[spec.secondary], spec.goal,
                                           _nan(info["margin"])), rows)


def _nan(value):
    return math.nan if value is None else float(value)


def _evaluate(spec, base, store, executor, todo):
    """Fly the candidates ``todo`` [(label, x, generation, member)] on the training
    flights as one batch; store and return each as a Candidate."""
    flat = base.flat()
    jobs, tasks = {}, []
    for label, x, generation, member in todo:
        values = {} if label == PAPER else spec.values(x, flat)
        info = {"generation": generation, "member": member, "x": list(map(float, x)),
                "values": values}
        try:
            campaign = candidate_campaign(spec, values, label)
            scenario = campaign.base_scenario()
        except ParameterError as exc:      # the values break a check between keys
            jobs[label] = (info, None, {0: _refused_rows(spec, flat, exc)}, 1)
            continue
        summary = design_summary(scenario)
        info["margin"] = None if math.isnan(min_margin(summary)) else min_margin(summary)
        text = campaign_text(campaign, scenario)
        ranges = [(start, min(start + campaign.chunk, campaign.total))
                  for start in range(0, campaign.total, campaign.chunk)]
        jobs[label] = (info, text, {}, len(ranges))
        tasks += [((label, i), fly_chunk, (text, start, stop))
                  for i, (start, stop) in enumerate(ranges)]
    out = []
    for label, (info, _, parts, count) in jobs.items():
        if len(parts) == count:
            info.setdefault("margin", None)
            out.append(_store(spec, store, label, info, parts))
    for (label, i), rows in executor.map(tasks):
        info, _, parts, count = jobs[label]
        parts[i] = rows
        if len(parts) == count:
            out.append(_store(spec, store, label, info, parts))
    return out


def _store(spec, store, label, info, parts):
    rows = {name: sum((parts[i][name] for i in sorted(parts)), []) for name in parts[0]}
    store.write_candidate(label, rows, info)
    return Candidate(label, info["generation"], info["member"], tuple(info["x"]),
                     info["values"], score(rows["outcome"], rows[spec.secondary], spec.goal,
                                           _nan(info["margin"])), rows)


def _refused_rows(spec, flat, exc):
    """The rows of a candidate whose scenario is refused: every flight refused."""
    plan = plan_flights(spec.training, flat)
    outcome = fly_flights([exc] * plan.total, DesignCache(), np.zeros(0))
    table = chunk_table(plan, range(plan.total), outcome)
    return {name: (np.asarray(c).tolist() if isinstance(c, np.ndarray) else list(c))
            for name, c in table.items()}


def _profile_todo(spec, best):
    """[(label, x, -1, -1)] of the one-at-a-time profile around ``best``: each key at
    -step and +step (clipped), where that changes its value."""
    todo = []
    for i, key in enumerate(spec.search):
        for sign, tag in ((-1.0, "-"), (1.0, "+")):
            x = list(best.x)
            x[i] = min(max(x[i] + sign * spec.sensitivity_step, 0.0), 1.0)
            if key.value(x[i]) != key.value(best.x[i]):
                todo.append((f"s{i:02d}{tag}", x, -1, -1))
    return todo


def _validate(spec, store, best, executor, say):
    """Fly the held-out campaign with the base's design and the best's: {paper, tuned}
    result directories."""
    out = {}
    for name, values, label in ((PAPER, {}, "paper"), ("tuned", best.values,
                                                        f"c{best.label}")):
        campaign = candidate_campaign(spec, values, label, part="validation")
        target = store.path / "validation" / label
        if not (target / "flights.parquet").is_file():      # a finished one is kept
            run_campaign(campaign, target, progress=False, **executor.campaign_arguments)
        say(f"swqa-tune: validation: {campaign.total} held-out flights of the "
            f"{'base' if name == PAPER else 'tuned'} design -> {target}")
        out[name] = target
    return out


# -- the record -------------------------------------------------------------------------
def write_record(spec, store, result, base):
    """Write candidates.csv, training.csv, validation.csv, result.yaml and the tuned
    scenario file into the tuning directory; returns result.yaml's mapping."""
    import pyarrow.parquet as pq
    best, paper = result["best"], result["paper"]
    write_csv(store.path / "candidates.csv",
              _candidate_columns(spec, result["candidates"] + result["profile"]))
    write_csv(store.path / "training.csv", paired_columns(spec, paper.rows, best.rows))
    tables = {name: pq.read_table(path / "flights.parquet").to_pydict()
              for name, path in result["validation"].items()}
    write_csv(store.path / "validation.csv",
              paired_columns(spec, tables[PAPER], tables["tuned"]))
    tuned = candidate_campaign(spec, best.values, f"c{best.label}").base_scenario()
    search = result["search"]
    record = {
        "name": spec.name,
        "best": {"candidate": best.label, "generation": best.generation,
                 "member": best.member, "x": list(best.x), "values": best.values},
        "search": {"evaluations": len(result["candidates"]),
                   "generations": len(result["candidates"]) // spec.population,
                   "popsize": spec.population, "stopped": result["reason"],
                   "budget": result["budget"],
                   "sigma": search.sigma, "spread": search.spread().tolist(),
                   "mean": search.mean().tolist(), "where": result["executor"]},
        "wall_time": {part: store.wall_time(part)
                      for part in ("search", "sensitivity", "validation")},
        "designs": {PAPER: _plain(design_summary(base)),
                    "tuned": _plain(design_summary(tuned))},
        "scenario_file": f"{spec.name}_tuned.yaml",
        # resolved as the candidate's flights were: the base file with the values
        "tuned_scenario": yaml.safe_load(to_yaml(tuned)),
    }
    (store.path / "result.yaml").write_text(yaml.safe_dump(record, sort_keys=False,
                                                           width=100))
    (store.path / record["scenario_file"]).write_text(
        scenario_file_text(spec, best.values, [
            f"The design tuned by swqa-tune ({spec.source}): candidate {best.label} of "
            f"{len(result['candidates'])},",
            f"{best.score.successes}/{best.score.flights} training flights to success "
            f"(flown with the overrides {spec.overrides or '{}'}).",
            "docs/tuning.md: how it was chosen, and how it does on held-out flights."]))
    return record


def _plain(summary):
    """A design_summary with complex numbers as [re, im] (YAML)."""
    out = dict(summary)
    for name in ("closed_loop", "filter"):
        if out[name] is not None:
            out[name] = [[v.real, v.imag] for v in out[name]]
    return out


def _candidate_columns(spec, candidates):
    columns = {"candidate": [c.label for c in candidates],
               "generation": [c.generation for c in candidates],
               "member": [c.member for c in candidates]}
    for i, key in enumerate(spec.search):
        columns[key.key] = [key.value(c.x[i]) for c in candidates]
    for i, key in enumerate(spec.search):
        columns[f"u:{key.key}"] = [c.x[i] for c in candidates]
    columns["objective"] = [c.score.value for c in candidates]
    columns["successes"] = [c.score.successes for c in candidates]
    columns["flown"] = [c.score.flown for c in candidates]
    columns["flights"] = [c.score.flights for c in candidates]
    columns["p_success"] = [c.score.rate for c in candidates]
    columns[f"mean:{spec.secondary}"] = [c.score.secondary for c in candidates]
    columns["min_margin"] = [c.score.margin for c in candidates]
    columns["refused"] = [c.score.refused for c in candidates]
    return columns


def paired_columns(spec, first, second):
    """{column: list} of two designs' rows on the same flights (the base's design
    first): flight, seed, the varied values, then per design its outcome, criteria and
    the secondary and PAIRED_METRICS."""
    if first["flight"] != second["flight"] or first["seed"] != second["seed"]:
        raise ValueError("the two designs did not fly the same flights")
    names = list(first)
    varied = names[names.index("seed") + 1:names.index("outcome")]
    columns = {name: list(first[name]) for name in ("flight", "seed", *varied)}
    metrics = [spec.secondary] + [m for m in PAIRED_METRICS if m != spec.secondary]
    for label, rows in ((PAPER, first), ("tuned", second)):
        columns[f"{label}:outcome"] = list(rows["outcome"])
        columns[f"{label}:criteria"] = list(rows["criteria"])
        for m in metrics:
            columns[f"{label}:{m}"] = [math.nan if v is None else float(v) for v in rows[m]]
    return columns


def scenario_file_text(spec, values, comments):
    """The tuned design as a scenario file: ``base`` (the tuning's), a description, and
    the searched keys' sections (``design:``, ``filter:``, ``path:``). It resolves as a
    candidate's flights did (the base file with the values as overrides): a key that
    follows a searched one (``disturbance.t_N`` follows ``path.t_N``) follows it here
    too."""
    lines = [f"# {c}" for c in comments]
    base = Path(spec.base)
    body = {"base": str(base.resolve()) if base.suffix in (".yaml", ".yml") else spec.base,
            "description": f"{spec.base} with the design tuned by swqa-tune for P(success) "
                           f"({spec.name})."}
    body.update(nested({k: (list(v) if isinstance(v, (list, tuple)) else v)
                        for k, v in values.items()}))
    return "\n".join(lines) + "\n" + yaml.dump(body, Dumper=_Dumper, sort_keys=False,
                                               default_flow_style=False, width=100)


class _Dumper(yaml.SafeDumper):
    """Sections as blocks, vectors on one line."""


_Dumper.add_representer(list, lambda dumper, data: dumper.represent_sequence(
    "tag:yaml.org,2002:seq", data, flow_style=True))
