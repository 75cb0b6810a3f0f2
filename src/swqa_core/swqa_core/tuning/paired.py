"""Two designs on the same flights: the outcome rates of each, and the paired comparison.

Each design's rate of each outcome class is k of the n flights both flew, with its
Wilson score interval at 95 % (campaign.report.wilson_interval; with no event, the
one-sided bound 1 - 0.05^(1/n)). The paired comparison counts the discordant flights:

    saved  b   flights the second design (the tuned) flies to success and the first
               (the paper's) does not
    lost   c   flights the first flies to success and the second does not

McNemar's exact test of "both designs succeed equally often" conditions on the b + c
discordant flights, where b ~ Binomial(b + c, 1/2) under that hypothesis; its two-sided
p-value is

.. math:: p = \\min\\Big(1, 2 \\sum_{i=0}^{\\min(b, c)} \\binom{b+c}{i} 2^{-(b+c)}\\Big)

(1 when b + c = 0). A secondary metric is compared on the flights both flew where both
values are finite: the mean of each, and the mean paired difference (second - first)
with its 95 % interval, mean +- 1.96 sd / sqrt(n).
"""

import math

import numpy as np

from ..analysis.outcome import OUTCOMES, REFUSED
from ..campaign.report import Z95, mcnemar_exact, rate, rate_text

__all__ = ["mcnemar_exact", "rate", "paired_outcomes", "paired_metric", "rate_text"]


def paired_outcomes(first, second):
    """Rates and the paired comparison of two designs' outcomes on the same flights.

    Parameters
    ----------
    first, second : sequences of str, the outcome of each flight (same order).

    Returns
    -------
    dict with ``n`` (flights both flew), ``refused`` (flights either did not fly),
    ``first``/``second`` {class: rate}, ``saved`` b, ``lost`` c, ``both`` (successes of
    both), ``neither``, ``p`` (mcnemar_exact).
    """
    first, second = list(first), list(second)
    if len(first) != len(second):
        raise ValueError("the two designs must have flown the same flights")
    both_flew = [a != REFUSED and b != REFUSED for a, b in zip(first, second)]
    a = [x for x, ok in zip(first, both_flew) if ok]
    b = [x for x, ok in zip(second, both_flew) if ok]
    n = len(a)
    saved = sum(x != "success" and y == "success" for x, y in zip(a, b))
    lost = sum(x == "success" and y != "success" for x, y in zip(a, b))
    return {"n": n, "refused": len(first) - n,
            "first": {c: rate(sum(x == c for x in a), n) for c in OUTCOMES},
            "second": {c: rate(sum(y == c for y in b), n) for c in OUTCOMES},
            "saved": saved, "lost": lost,
            "both": sum(x == "success" and y == "success" for x, y in zip(a, b)),
            "neither": sum(x != "success" and y != "success" for x, y in zip(a, b)),
            "p": mcnemar_exact(saved, lost)}


def paired_metric(first, second):
    """{n, first, second, difference, interval} of a metric of two designs on the same
    flights: the means over the flights where both are finite, the mean difference
    (second - first) and its 95 % interval (NaN where fewer than two pairs)."""
    x, y = np.asarray(first, dtype=float), np.asarray(second, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    n = int(keep.sum())
    if n < 2:
        return {"n": n, "first": math.nan, "second": math.nan, "difference": math.nan,
                "interval": (math.nan, math.nan)}
    d = y - x
    half = Z95 * float(d.std(ddof=1)) / math.sqrt(n)
    mean = float(d.mean())
    return {"n": n, "first": float(x.mean()), "second": float(y.mean()), "difference": mean,
            "interval": (mean - half, mean + half)}
