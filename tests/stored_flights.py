"""Stored campaign flights flown again: a campaign kept in docs/ (its tables) is what this
code flies when a sample of its flights, flown alone offline, gives the stored rows."""

import math

from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.campaign.engine import METRICS
from swqa_core.campaign.results import campaign_flight_scenario
from swqa_core.sim.simulate import simulate


def sample(rows):
    """Flight 0 and the first flight of the other kind (the first that did not succeed
    after a successful flight 0, the first success after a failed one), if any."""
    other = [r for r in rows if (r["outcome"] == "success") != (rows[0]["outcome"] == "success")]
    return [rows[0]] + other[:1]


def fly_again(directory, k, designs):
    """(scenario, metrics) of flight ``k`` of the campaign in ``directory`` flown alone,
    offline; ``designs`` caches the path and the lq design by what they depend on."""
    sc = campaign_flight_scenario(directory, k)
    key = (sc.design, sc.path, sc.filter, sc.controller.law)
    if key not in designs:
        path = sc.reference_path()
        designs[key] = (path, sc.controller_design(path) if sc.controller.law == "lq"
                        else None)
    path, design = designs[key]
    return sc, scenario_metrics(simulate(sc, path=path, design=design).record, sc)


def row_differences(row, metrics, tolerance=1e-9):
    """[(column, stored, flown)] where a stored row and a flight's metrics differ: every
    METRICS column to ``tolerance`` relative to max(1, |value|) (a column the table was
    stored without must be NaN in it), tracking_ok, the outcome and the criteria exactly."""
    out = []
    for name in METRICS:
        value = metrics.get(name, math.nan)
        stored = row.get(name)
        if isinstance(value, float) and math.isnan(value):
            same = stored is None or math.isnan(stored)
        elif name == "tracking_ok":
            same = stored == value
        else:
            same = abs(stored - value) <= tolerance * max(1.0, abs(value))
        if not same:
            out.append((name, stored, value))
    if row["outcome"] != metrics["outcome"]:
        out.append(("outcome", row["outcome"], metrics["outcome"]))
    if row["criteria"] != ",".join(metrics["criteria"]):
        out.append(("criteria", row["criteria"], ",".join(metrics["criteria"])))
    return out
