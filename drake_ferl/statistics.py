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


def logistic_survival_fit(x, survived) -> dict | None:
    """Maximum-likelihood fit of P(survive | x) = 1 / (1 + exp((x - x50) / scale)).

    Returns ``{"x50", "x90", "scale"}`` (x90: where the fitted survival is 90 %), or None
    when the data cannot place a crossing (every trial survived, or none did)."""
    import numpy as np
    from scipy.optimize import minimize

    x = np.asarray(x, dtype=float)
    y = np.asarray(survived, dtype=float)
    if x.size == 0 or y.min() == y.max():
        return None
    spread = max(float(np.ptp(x)), 1e-9)

    def negative_log_likelihood(params):
        x50, log_scale = params
        z = (x - x50) / (np.exp(log_scale) * spread)
        # log P(survive) = -log(1 + e^z), log P(fall) = z - log(1 + e^z)
        return float(np.sum(np.logaddexp(0.0, z) - (1.0 - y) * z))

    start = np.array([float(np.median(x)), np.log(0.1)])
    best = minimize(negative_log_likelihood, start, method="Nelder-Mead",
                    options={"xatol": 1e-9, "fatol": 1e-10, "maxiter": 4000})
    x50, scale = float(best.x[0]), float(np.exp(best.x[1]) * spread)
    return {"x50": x50, "x90": x50 - scale * math.log(9.0), "scale": scale}
