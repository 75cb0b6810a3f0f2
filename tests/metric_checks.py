"""Comparing two metric dicts (swqa_core.analysis.metrics) as a test must: numbers to a
tolerance, NaN equal to NaN (a criterion never crossed), classes and booleans exactly,
the broken criteria as sequences (a JSON list is a tuple's round trip)."""

import math


def metric_differences(got, expected, tolerance):
    """[(key, got, expected)] of the metrics that differ beyond ``tolerance``
    (absolute and relative) or in kind; [] when ``got`` matches ``expected``."""
    out = []
    for key, want in expected.items():
        have = got.get(key, "missing")
        if isinstance(want, (tuple, list)):
            same = isinstance(have, (tuple, list)) and list(have) == list(want)
        elif isinstance(want, (str, bool)) or want is None:
            same = have == want
        elif isinstance(have, (int, float)) and not isinstance(have, bool):
            if math.isnan(want) or math.isnan(have):
                same = math.isnan(want) and math.isnan(have)
            else:
                same = abs(have - want) <= tolerance * max(1.0, abs(want))
        else:
            same = False
        if not same:
            out.append((key, have, want))
    return out
