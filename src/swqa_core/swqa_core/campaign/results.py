"""The result directory of a campaign.

    DIR/campaign.yaml           the campaign (its file, checked), the resolved base
                                scenario, the project version, the chunking
    DIR/chunks/NNNNN.parquet    the rows of chunk NNNNN (flights [N c, (N + 1) c)), each
    DIR/chunks/NNNNN.npz        file written whole (to a temporary name, then renamed):
                                a chunk is done when its parquet file is there
    DIR/flights.parquet         one row per flight, in flight order, once every chunk is
    DIR/flights.csv             in: flight, seed, every varied key's value (a column per
                                element of a vector key), outcome (success, incomplete,
                                lost_control, fell or refused), criteria (the broken
                                ones, comma-separated), reasons (each with its margin
                                and crossing time, or why the flight was refused),
                                every metric (engine.METRICS)

Every run of a directory reads the base scenario back from campaign.yaml (its resolved
form), so a resumed run, a report and ``campaign_flight_scenario`` see the very flights
of the first run.
"""

import os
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

__all__ = ["CampaignDirectory", "campaign_flight_scenario", "chunk_table", "COLUMNS_FIRST"]

COLUMNS_FIRST = ("flight", "seed")


class CampaignDirectory:
    """A result directory: ``create`` or ``open`` it, then read and write its chunks."""

    def __init__(self, path):
        self.path = Path(path)
        self.chunks = self.path / "chunks"

    # -- campaign.yaml ------------------------------------------------------------------
    def describe(self, spec, base):
        """The text of campaign.yaml for CampaignSpec ``spec`` and resolved ``base``."""
        return yaml.safe_dump({
            "campaign": spec.to_mapping(), "version": project_version(),
            "flights": spec.total, "chunk": spec.chunk,
            "series": {"step": SERIES_STEP, "names": list(SERIES)},
            "base": yaml.safe_load(to_yaml(base))}, sort_keys=False, width=100)

    def create(self, spec, base):
        """Write campaign.yaml, or check that the directory holds this same campaign
        (a resumed run); ParameterError naming what differs otherwise."""
        text = self.describe(spec, base)
        file = self.path / "campaign.yaml"
        if file.is_file():
            old = yaml.safe_load(file.read_text())
            new = yaml.safe_load(text)
            differ = [k for k in new if old.get(k) != new[k]]
            if differ:
                raise ParameterError(
                    f"{self.path} holds another campaign ({', '.join(differ)} differ): "
                    f"remove it, or give another directory")
            return
        self.chunks.mkdir(parents=True, exist_ok=True)
        _write_atomic(file, text.encode())

    def open(self):
        """(CampaignSpec, resolved base Scenario, FlightPlan) of campaign.yaml."""
        file = self.path / "campaign.yaml"
        if not file.is_file():
            raise FileNotFoundError(f"{self.path} is not a campaign result directory (no "
                                    f"campaign.yaml)")
        stored = yaml.safe_load(file.read_text())
        base = load_scenario(stored["base"])
        spec = campaign_from_mapping(stored["campaign"], source=str(file), base=base)
        return spec, base, plan_flights(spec, base.flat())

    # -- chunks -------------------------------------------------------------------------
    @staticmethod
    def ranges(total, chunk):
        """[(start, stop), ...] of the chunks of ``total`` flights."""
        return [(start, min(start + chunk, total)) for start in range(0, total, chunk)]

    def done(self):
        """Indices of the chunks on disk."""
        self._clean()
        return {int(p.stem) for p in self.chunks.glob("*.parquet")}

    def _clean(self):
        for stray in self.chunks.glob("*.tmp*"):        # of a run killed while writing
            stray.unlink()

    def write_chunk(self, index, table, series):
        """Store chunk ``index``: ``table`` {column: list or array}, ``series`` {name:
        (F, S) array} (the parquet file last: it marks the chunk done)."""
        import pyarrow as pa
        import pyarrow.parquet as pq
        buffer = pa.BufferOutputStream()
        pq.write_table(pa.table(table), buffer)
        npz = self.chunks / f"{index:05d}.npz"
        tmp = npz.with_suffix(".tmp.npz")
        np.savez(tmp, **series)
        os.replace(tmp, npz)
        _write_atomic(self.chunks / f"{index:05d}.parquet", buffer.getvalue().to_pybytes())

    def table(self):
        """The pyarrow Table of every chunk on disk, in flight order."""
        import pyarrow as pa
        import pyarrow.parquet as pq
        parts = [pq.read_table(self.chunks / f"{i:05d}.parquet") for i in sorted(self.done())]
        return pa.concat_tables(parts) if parts else None

    def series(self):
        """{name: (flights, S) float32} of every chunk on disk, in flight order."""
        parts = [np.load(self.chunks / f"{i:05d}.npz") for i in sorted(self.done())]
        return {name: np.concatenate([p[name] for p in parts]) for name in SERIES}

    def assemble(self):
        """Write flights.parquet and flights.csv from the chunks; returns the Table."""
        import pyarrow.csv as csv
        import pyarrow.parquet as pq
        table = self.table()
        buffer_path = self.path / "flights.parquet"
        pq.write_table(table, buffer_path.with_suffix(".tmp.parquet"))
        os.replace(buffer_path.with_suffix(".tmp.parquet"), buffer_path)
        csv.write_csv(table, self.path / "flights.tmp.csv")
        os.replace(self.path / "flights.tmp.csv", self.path / "flights.csv")
        return table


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
