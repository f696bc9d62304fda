"""Binomial statistics of survival counts: the Wilson score interval, for every experiment.

The Monte Carlo analysis and the push ceilings both count episodes that survived out of n, and
report the proportion with this same 95 % interval.
"""

from __future__ import annotations

import math

WILSON_Z = 1.959963984540054  # two-sided 95 % normal quantile


def wilson_interval(successes: int, n: int, z: float = WILSON_Z) -> tuple[float, float] | None:
    """Wilson score interval of a binomial proportion (None for n = 0)."""
    if n == 0:
        return None
    p = successes / n
    denominator = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z / denominator * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    # Exact ends at 0 and n successes (rounding would leave the bound a hair inside p).
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return low, high


def survival_summary(survived: int, n: int) -> dict:
    """``{"n", "survived", "p", "ci95"}`` of ``survived`` out of ``n`` (p and ci95 None for n = 0)."""
    interval = wilson_interval(survived, n)
    return {"n": n, "survived": survived, "p": survived / n if n else None,
            "ci95": list(interval) if interval else None}
