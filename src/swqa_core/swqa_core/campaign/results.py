"""The result directory of a campaign.

    DIR/campaign.yaml           the campaign (its file, checked), the resolved base
                                scenario, the project version, the format (2: draws keyed
                                by name, chunks named by their flights)
    DIR/chunks/S-E.parquet      the rows of flights [S, E) (S, E ten digits), each file
    DIR/chunks/S-E.npz          written whole (to a temporary name, then renamed): a
                                chunk is done when its parquet file is there
    DIR/flights.parquet         one row per flight, in flight order, once every chunk is
    DIR/flights.csv             in: flight, seed, every varied key's value (a column per
                                element of a vector key), outcome (success, incomplete,
                                lost_control, fell or refused), criteria (the broken
                                ones, comma-separated), reasons (each with its margin
                                and crossing time, or why the flight was refused),
                                every metric (engine.METRICS)

Every run of a directory reads the base scenario back from campaign.yaml (its resolved
form), so a resumed run, a report and ``campaign_flight_scenario`` see the very flights
of the first run. A resumed run may chunk differently: the flights not yet on disk are
cut into chunks of the new size (a flight's row does not depend on its chunk).

A directory kept in the repository (a doc's stored campaigns) is pruned to campaign.yaml
and the chunk tables (``prune_to_tables``): every number of the report is in them, the
series (the figures' bands) are not.

A directory of format 1 (campaign.yaml without ``format``, chunks named by their index
NNNNN, flights [N chunk, (N + 1) chunk)) was written by the code that drew by the keys'
positions in the file: it is read as it was flown (sampling, ``rule="position"``) but not
resumed, since this code's draws differ.
"""

import os
import re
from pathlib import Path

import numpy as np
import yaml

from ..errors import ParameterError
from ..scenario import load_scenario
from ..scenario.loader import to_yaml
from ..version import project_version
from .engine import METRICS, SERIES, SERIES_STEP
from .sampling import plan_flights
from .spec import campaign_from_mapping

__all__ = ["CampaignDirectory", "campaign_flight_scenario", "chunk_table", "holds_finished",
           "prune_to_tables", "COLUMNS_FIRST", "FORMAT"]

COLUMNS_FIRST = ("flight", "seed")
FORMAT = 2                    # campaign.yaml's format: draws keyed by name, chunks by flights
_RANGE = re.compile(r"^(\d+)-(\d+)$")       # format 2: S-E
_INDEX = re.compile(r"^(\d+)$")              # format 1: NNNNN
_ROW_GROUP = 65536            # rows per row group of flights.parquet (about 30 MB in memory)


class CampaignDirectory:
    """A result directory: ``create`` or ``open`` it, then read and write its chunks."""

    def __init__(self, path):
        self.path = Path(path)
        self.chunks = self.path / "chunks"

    # -- campaign.yaml ------------------------------------------------------------------
    def describe(self, spec, base):
        """The text of campaign.yaml for CampaignSpec ``spec`` and resolved ``base``."""
        return yaml.safe_dump({
            "format": FORMAT, "campaign": spec.to_mapping(), "version": project_version(),
            "flights": spec.total,
            "series": {"step": SERIES_STEP, "names": list(SERIES)},
            "base": yaml.safe_load(to_yaml(base))}, sort_keys=False, width=100)

    def create(self, spec, base):
        """Write campaign.yaml, or check that the directory holds this same campaign
        (a resumed run; the chunking may differ); ParameterError naming what differs, or
        why the directory cannot hold it, otherwise."""
        text = self.describe(spec, base)
        file = self.path / "campaign.yaml"
        if self.path.exists() and not self.path.is_dir():
            raise ParameterError(f"{self.path} is a file, not a result directory: give a "
                                 f"directory (a new one, or one of this campaign)")
        if file.is_file():
            self._check_same(self._stored(), yaml.safe_load(text))
            return
        if self.path.is_dir() and any(p.name != "chunks" or not p.is_dir() or any(p.iterdir())
                                      for p in self.path.iterdir()):
            raise ParameterError(f"{self.path} is not empty and holds no campaign (no "
                                 f"campaign.yaml): give a new or empty directory")
        try:
            self.chunks.mkdir(parents=True, exist_ok=True)
            _write_atomic(file, text.encode())
        except OSError as exc:
            raise ParameterError(f"cannot create the result directory {self.path}: "
                                 f"{exc.strerror or exc}") from None

    def _check_same(self, old, new):
        if old.get("format", 1) != FORMAT:
            raise ParameterError(
                f"{self.path} holds a campaign flown by swqa_sil {old.get('version', '?')} "
                f"(format {old.get('format', 1)}: draws by the keys' positions in the file); "
                f"this version ({new['version']}) draws each key by its name, so its flights "
                f"would differ: give another directory (this one stays readable: "
                f"swqa-campaign report, swqa-run --from-campaign)")
        differ = [k for k in new if _comparable(k, old.get(k)) != _comparable(k, new[k])]
        if differ == ["version"]:
            raise ParameterError(
                f"{self.path} holds this campaign flown by swqa_sil {old['version']}; this "
                f"is {new['version']}: one table would mix two versions' flights: give "
                f"another directory")
        if differ:
            raise ParameterError(f"{self.path} holds another campaign ({', '.join(differ)} "
                                 f"differ): remove it, or give another directory")

    def _stored(self):
        """The mapping of campaign.yaml."""
        file = self.path / "campaign.yaml"
        if not file.is_file():
            raise FileNotFoundError(f"{self.path} is not a campaign result directory (no "
                                    f"campaign.yaml)")
        try:
            stored = yaml.safe_load(file.read_text())
        except yaml.YAMLError as exc:
            raise ParameterError(f"{file} is not valid YAML: {exc}") from None
        if not isinstance(stored, dict) or not {"campaign", "base", "flights"} <= set(stored):
            raise ParameterError(f"{file} is not a campaign description (campaign, base, "
                                 f"flights)")
        return stored

    def open(self):
        """(CampaignSpec, resolved base Scenario, FlightPlan) of campaign.yaml; the plan
        draws as the directory's format says (module docstring)."""
        stored = self._stored()
        base = load_scenario(stored["base"])
        spec = campaign_from_mapping(stored["campaign"], source=str(self.path /
                                                                    "campaign.yaml"), base=base)
        rule = "name" if stored.get("format", 1) == FORMAT else "position"
        return spec, base, plan_flights(spec, base.flat(), rule=rule)

    # -- chunks -------------------------------------------------------------------------
    def _files(self):
        """[(start, stop, file stem)] of the chunks on disk, in flight order."""
        self._clean()
        stored = None
        out = []
        for p in self.chunks.glob("*.parquet"):
            match = _RANGE.match(p.stem)
            if match:
                out.append((int(match[1]), int(match[2]), p.stem))
                continue
            if _INDEX.match(p.stem):                        # format 1
                if stored is None:
                    stored = self._stored()
                chunk, total = int(stored["chunk"]), int(stored["flights"])
                start = int(p.stem) * chunk
                out.append((start, min(start + chunk, total), p.stem))
        out.sort()
        for (_, stop, a), (start, _, b) in zip(out, out[1:]):
            if start < stop:
                raise ParameterError(f"{self.chunks}: chunks {a} and {b} overlap")
        return out

    def done(self):
        """[(start, stop)] of the chunks on disk (flights [start, stop)), in flight order."""
        return [(start, stop) for start, stop, _ in self._files()]

    def todo(self, total, chunk):
        """[(start, stop)] of the chunks still to fly: the flights of [0, total) not on
        disk, cut at the multiples of ``chunk`` (the same chunks each run of one chunk
        size; another size cuts only what is not done)."""
        out, at = [], 0
        for start, stop in self.done() + [(total, total)]:
            while at < start:
                end = min(start, (at // chunk + 1) * chunk)
                out.append((at, end))
                at = end
            at = max(at, stop)
        return out

    def _clean(self):
        for stray in self.chunks.glob("*.tmp*"):        # of a run killed while writing
            stray.unlink()

    def write_chunk(self, flights, table, series):
        """Store the chunk of flights [start, stop) = ``flights``: ``table`` {column: list
        or array}, ``series`` {name: (F, S) array} (the parquet file last: it marks the
        chunk done)."""
        import pyarrow as pa
        import pyarrow.parquet as pq
        start, stop = flights
        buffer = pa.BufferOutputStream()
        pq.write_table(pa.table(table), buffer)
        stem = f"{start:010d}-{stop:010d}"
        npz = self.chunks / f"{stem}.npz"
        tmp = npz.with_suffix(".tmp.npz")
        np.savez(tmp, **series)
        os.replace(tmp, npz)
        _write_atomic(self.chunks / f"{stem}.parquet", buffer.getvalue().to_pybytes())

    def table(self):
        """The pyarrow Table of every chunk on disk, in flight order (None without any)."""
        import pyarrow as pa
        import pyarrow.parquet as pq
        parts = [pq.read_table(self.chunks / f"{stem}.parquet") for *_, stem in self._files()]
        return pa.concat_tables(parts, promote_options="default") if parts else None

    def series(self):
        """{name: (flights, S) float32} of every chunk on disk, in flight order."""
        parts = [np.load(self.chunks / f"{stem}.npz") for *_, stem in self._files()]
        return {name: np.concatenate([p[name] for p in parts]) for name in SERIES}

    def assemble(self):
        """Write flights.parquet and flights.csv from the chunks, one chunk in memory at a
        time; returns the number of rows. ParameterError when flights are missing."""
        import pyarrow as pa
        import pyarrow.csv as csv
        import pyarrow.parquet as pq
        files = self._files()
        total = int(self._stored()["flights"])
        at = 0
        for start, stop, _ in files:
            if start != at:
                break
            at = stop
        if at != total:
            raise ParameterError(f"{self.chunks}: flights {at}.. are not on disk yet: run "
                                 f"the campaign again to fly them")
        paths = [self.chunks / f"{stem}.parquet" for *_, stem in files]
        schema = pq.read_schema(paths[0])       # a column all None in one chunk is null
        for p in paths[1:]:
            schema = pa.unify_schemas([schema, pq.read_schema(p)], promote_options="default")
        parquet, text = self.path / "flights.tmp.parquet", self.path / "flights.tmp.csv"
        group, rows = [], 0         # row groups of _ROW_GROUP rows: the footer stays small
        with pq.ParquetWriter(parquet, schema) as pw, csv.CSVWriter(text, schema) as cw:
            for i, p in enumerate(paths):
                part = pq.read_table(p).cast(schema)
                cw.write_table(part)
                group.append(part)
                rows += part.num_rows
                if rows >= _ROW_GROUP or i == len(paths) - 1:
                    pw.write_table(pa.concat_tables(group), row_group_size=max(rows, 1))
                    group, rows = [], 0
        os.replace(parquet, self.path / "flights.parquet")
        os.replace(text, self.path / "flights.csv")
        return total


def _comparable(name, value):
    """The part of a campaign.yaml field that must match on a resumed run: all of it but
    the campaign's chunk."""
    if name == "campaign" and isinstance(value, dict):
        return {k: v for k, v in value.items() if k != "chunk"}
    return value


def _write_atomic(path, data):
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def chunk_table(plan, indices, outcome):
    """{column: list or array} of the rows of flights ``indices`` (COLUMNS_FIRST, the
    varied keys, outcome, criteria, reasons, METRICS) from their engine.FlightOutcome."""
    table = {"flight": np.asarray(indices, dtype=np.int64),
             "seed": plan.seeds[np.asarray(indices, dtype=np.int64)]}
    table.update(plan.columns(indices))
    table["outcome"] = list(outcome.outcome)
    table["criteria"] = [",".join(c) for c in outcome.criteria]
    table["reasons"] = list(outcome.reasons)
    for name in METRICS:
        values = outcome.metrics[name]
        if name == "tracking_ok":
            values = [None if np.isnan(v) else bool(v) for v in values]
        table[name] = values
    return table


def campaign_flight_scenario(result_dir, k):
    """The resolved Scenario of flight ``k`` of the campaign in ``result_dir``: the base
    of its campaign.yaml with the flight's varied values and seed (what the campaign
    flew; ``swqa-run --from-campaign DIR --flight K`` flies it through the graph)."""
    spec, base, plan = CampaignDirectory(result_dir).open()
    if not 0 <= k < plan.total:
        raise ParameterError(f"flight {k}: the campaign in {result_dir} has flights 0.."
                             f"{plan.total - 1}")
    return base.with_values(plan.overrides(k), source=f"campaign {result_dir}, flight {k}")


def prune_to_tables(directory):
    """Keep campaign.yaml and chunks/*.parquet of a finished result directory."""
    directory = Path(directory)
    for name in ("flights.parquet", "flights.csv"):
        (directory / name).unlink(missing_ok=True)
    for npz in (directory / "chunks").glob("*.npz"):
        npz.unlink()


def holds_finished(directory, spec):
    """True when every flight of campaign ``spec`` is in ``directory``; False when it
    holds none or a part; ParameterError when it holds another campaign (the stored one
    is not to be taken for this one)."""
    out = CampaignDirectory(directory)
    if not (out.path / "campaign.yaml").is_file():
        return False
    stored, _, _ = out.open()
    if stored.to_mapping() != spec.to_mapping():
        raise ParameterError(f"{directory} holds another campaign than {spec.name}'s "
                             f"(campaign.yaml differs): remove it to fly this one")
    return sum(b - a for a, b in out.done()) == spec.total
