"""The search over several speeds: each in turn, warm-started from the slower ones, and a
bisection for the fastest speed that has a feasible gait."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

from drake_ferl.config import GaitConfig
from drake_ferl.config_io import ConfigError
from drake_ferl.gait_search.multistart import optimize_at_speed
from drake_ferl.gait_search.problem import OptimizationResult, SearchSettings
from drake_ferl.whole_body import WholeBodyModel


def optimize_speeds(speeds: Sequence[float], base: GaitConfig | None = None,
          settings: SearchSettings | None = None, *, model: WholeBodyModel | None = None,
          progress=None) -> list[OptimizationResult]:
    """``optimize_at_speed`` at each speed, in ascending order, each warm-started from the best
    gaits found so far (the last feasible one first)."""
    results: list[OptimizationResult] = []
    warm: list[GaitConfig] = []
    for v in sorted(speeds):
        result = optimize_at_speed(v, base, settings, model=model, warm_starts=warm[:2])
        results.append(result)
        if result.feasible:
            warm.insert(0, result.config)
        if progress is not None:
            progress(result)
    return results


@dataclasses.dataclass(frozen=True)
class SpeedSearch:
    """The outcome of ``fastest_feasible``."""

    fastest: OptimizationResult | None  # the optimised gait at the fastest feasible speed
    first_infeasible: float | None  # the slowest speed tried that was found infeasible
    tried: tuple[tuple[float, bool, float], ...]  # (speed, feasible, worst normalised margin)


def fastest_feasible(low: float, high: float, tol: float = 0.005, base: GaitConfig | None = None,
                     settings: SearchSettings | None = None, *, model: WholeBodyModel | None = None,
                     progress=None) -> SpeedSearch:
    """Bisection on the speed for the fastest nominal speed in [low, high] with a feasible gait,
    then the margin-maximising gait there. Feasibility at a speed is phase 1's answer
    (verified); it is assumed to shrink with speed, which a sweep can confirm."""
    if not (math.isfinite(low) and math.isfinite(high) and 0 < low < high):
        raise ConfigError(f"speed range must satisfy 0 < low < high, got [{low}, {high}]")
    if not tol > 0:
        raise ConfigError(f"speed tolerance must be > 0, got {tol}")
    tried: list[tuple[float, bool, float]] = []
    warm: list[GaitConfig] = []

    def feasible_at(v: float) -> bool:
        try:
            r = optimize_at_speed(v, base, settings, model=model, warm_starts=warm[:2],
                                  maximise_margins=False)
        except RuntimeError:  # every gait found at v is out of reach: v is infeasible
            tried.append((v, False, -math.inf))
            return False
        tried.append((v, r.feasible, r.worst_margin))
        if r.feasible:
            warm.insert(0, r.config)
        if progress is not None:
            progress(r)
        return r.feasible

    if not feasible_at(low):
        return SpeedSearch(None, low, tuple(tried))
    lo, hi = low, high
    first_infeasible: float | None = None
    if feasible_at(high):
        lo = high
    else:
        first_infeasible = high
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            if feasible_at(mid):
                lo = mid
            else:
                hi = first_infeasible = mid
    best = optimize_at_speed(lo, base, settings, model=model, warm_starts=warm[:2])
    return SpeedSearch(best, first_infeasible, tuple(tried))

