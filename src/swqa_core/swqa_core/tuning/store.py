"""The tuning directory: every evaluated candidate with its rows, and the record.

    DIR/tuning.yaml               the tuning file (checked), the resolved base scenario,
                                  pycma's and numpy's versions, the project's versions
                                  that ran it
    DIR/candidates/NNNNN.parquet  candidate NNNNN's training flights, one row per flight
                                  (the columns of a campaign's table, campaign.results),
                                  its generation, member, unit coordinates and values in
                                  the file's metadata; written whole (a temporary name,
                                  then renamed): a candidate is evaluated when its file is
                                  there. ``paper.parquet``: the base's design on the same
                                  flights; ``sK-.parquet``, ``sK+.parquet``: the profile of
                                  key K around the best (sensitivity)
    DIR/progress.yaml             the wall time spent on the search, the sensitivity
                                  profile and the validation [s], across runs
    DIR/validation/paper, cNNNNN  the held-out campaign flown by the base's design and by
                                  candidate NNNNN (campaign result directories: swqa-campaign
                                  report reads them)

and the record, which the report is made from alone (small: docs/tuning/ keeps the
shipped example's):

    DIR/candidates.csv            one row per candidate: generation, member, each key's
                                  value and unit coordinate, J, successes, flown, flights,
                                  P(success), the secondary's mean, min lambda_k*, refusal
    DIR/training.csv              the training flights, the base's design and the best
                                  side by side (outcome, criteria, metrics of each)
    DIR/validation.csv            the same for the held-out flights
    DIR/result.yaml               the best candidate, its values, the budget used, why the
                                  search stopped, the wall times, the optimiser's final
                                  spread, the designs' eigenvalues and (IV.4) margins
    DIR/<name>_tuned.yaml         the tuned design as a scenario file over the base

A rerun of the same tuning file on the same directory continues from the candidates on
disk; a directory holding another tuning (another file or base, another pycma or numpy,
other training flights) is refused.
"""

import csv
import json
import math
import os
from pathlib import Path

import numpy as np
import yaml

from ..errors import ParameterError
from ..scenario.loader import to_yaml
from ..version import project_version
from .optimiser import cma_version

__all__ = ["TuningDirectory", "write_csv", "read_csv", "RECORD_FILES"]

RECORD_FILES = ("tuning.yaml", "candidates.csv", "training.csv", "validation.csv",
                "result.yaml")


class TuningDirectory:
    """A tuning's directory (module docstring)."""

    def __init__(self, path):
        self.path = Path(path)
        self.candidates = self.path / "candidates"

    # -- tuning.yaml ----------------------------------------------------------------
    @staticmethod
    def describe(spec, base):
        """The mapping of tuning.yaml for TuningSpec ``spec`` and its resolved base."""
        return {"tuning": spec.to_mapping(), "version": project_version(),
                "optimiser": {"cma": cma_version(), "numpy": np.__version__},
                "base": yaml.safe_load(to_yaml(base))}

    def create(self, spec, base):
        """Write tuning.yaml, or check that the directory holds this same tuning: the
        same file but for its budget (stored as last run), the same base and optimiser
        (pycma and numpy: the replay depends on them). A
        run of another version of the project continues it and is added to
        ``versions`` (each candidate's rows are what the version that flew it flew;
        search.py checks that the training flights drawn are still the same)."""
        new = self.describe(spec, base)
        file = self.path / "tuning.yaml"
        if file.is_file():
            old = yaml.safe_load(file.read_text())
            differ = [k for k in ("tuning", "optimiser", "base")
                      if _identity(k, old.get(k)) != _identity(k, new[k])]
            if differ:
                raise ParameterError(f"{self.path} holds another tuning ({', '.join(differ)} "
                                     f"differ): remove it, or give another directory")
            if new["version"] not in old["versions"] or old["tuning"] != new["tuning"]:
                if new["version"] not in old["versions"]:
                    old["versions"].append(new["version"])
                old["tuning"] = new["tuning"]         # its budget, as last run
                _write_atomic(file, yaml.safe_dump(old, sort_keys=False, width=100).encode())
            return
        self.candidates.mkdir(parents=True, exist_ok=True)
        new["versions"] = [new.pop("version")]
        _write_atomic(file, yaml.safe_dump(new, sort_keys=False, width=100).encode())

    def stored(self):
        """The mapping of tuning.yaml."""
        file = self.path / "tuning.yaml"
        if not file.is_file():
            raise FileNotFoundError(f"{self.path} is not a tuning directory (no tuning.yaml)")
        return yaml.safe_load(file.read_text())

    # -- candidates -----------------------------------------------------------------
    def candidate_path(self, label):
        return self.candidates / f"{label}.parquet"

    def has(self, label):
        return self.candidate_path(label).is_file()

    def write_candidate(self, label, rows, info):
        """Store a candidate's rows ({column: list}) and ``info`` (generation, member,
        x, values: JSON in the parquet file's metadata)."""
        import pyarrow as pa
        import pyarrow.parquet as pq
        table = pa.table(rows).replace_schema_metadata(
            {b"swqa.candidate": json.dumps(info).encode()})
        tmp = self.candidates / f"{label}.parquet.tmp"
        pq.write_table(table, tmp)
        os.replace(tmp, self.candidate_path(label))

    def read_candidate(self, label):
        """(info, {column: list}) of a stored candidate."""
        import pyarrow.parquet as pq
        table = pq.read_table(self.candidate_path(label))
        info = json.loads(table.schema.metadata[b"swqa.candidate"])
        return info, table.to_pydict()

    def clean(self):
        """Remove the files a run killed while writing left behind."""
        for stray in self.candidates.glob("*.tmp"):
            stray.unlink()

    # -- progress -------------------------------------------------------------------
    def wall_time(self, part="search"):
        """[s] spent on ``part`` (search, sensitivity, validation) so far, over every
        run."""
        file = self.path / "progress.yaml"
        times = yaml.safe_load(file.read_text()) if file.is_file() else {}
        return float(times.get(part, 0.0))

    def add_wall_time(self, part, seconds):
        """Add ``seconds`` to the time spent on ``part``; returns the new total [s]."""
        file = self.path / "progress.yaml"
        times = yaml.safe_load(file.read_text()) if file.is_file() else {}
        times[part] = float(times.get(part, 0.0)) + seconds
        _write_atomic(file, yaml.safe_dump(times).encode())
        return times[part]


def _identity(part, value):
    """What must match for a directory to continue a tuning: the file but its budget
    (a larger budget continues the search), the optimiser's versions, the base."""
    if part == "tuning" and isinstance(value, dict):
        return {k: v for k, v in value.items() if k != "budget"}
    return value


def write_csv(path, columns):
    """Write {column: list} as CSV: floats as repr (they read back exactly), None and
    NaN as empty fields."""
    names = list(columns)
    count = len(columns[names[0]]) if names else 0
    tmp = Path(path).with_name(Path(path).name + ".tmp")
    with open(tmp, "w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(names)
        for i in range(count):
            writer.writerow([_text(columns[n][i]) for n in names])
    os.replace(tmp, path)


def _text(value):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    return str(value)


def read_csv(path, text=()):
    """{column: list} of a CSV that ``write_csv`` wrote; columns named in ``text`` stay
    strings, the others are read as numbers (empty: NaN)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names, body = rows[0], rows[1:]
    out = {}
    for j, name in enumerate(names):
        values = [r[j] for r in body]
        out[name] = values if name in text else [_number(v) for v in values]
    return out


def _number(text):
    if text == "":
        return math.nan
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        return float(text)


def _write_atomic(path, data):
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)
