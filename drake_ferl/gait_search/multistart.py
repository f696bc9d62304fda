"""The search at one speed: screening for starts, then COBYLA's two phases from each start
(phase 1: the worst normalised margin; phase 2: the objective under every constraint)."""

from __future__ import annotations

import dataclasses
import math
import time as _time
from collections.abc import Sequence
from typing import Any

import numpy as np

from drake_ferl.config import GaitConfig
from drake_ferl.config_io import ConfigError
from drake_ferl.feasibility import FeasibilityReport
from drake_ferl.gait_search.problem import (
    CONSTRAINTS,
    Evaluation,
    GaitProblem,
    OptimizationResult,
    PhaseRecord,
    SearchSettings,
    evaluation_of,
    friction_entry,
)
from drake_ferl.whole_body import WholeBodyModel


def _cobyla(fun, constraint, x0: np.ndarray, settings: SearchSettings, f_target: float = -np.inf):
    from scipy.optimize import minimize

    bounds = [(0.0, 1.0)] * (len(x0) - 1) + [(-10.0, 10.0)]  # the box, and the epigraph variable
    return minimize(fun, x0, method="COBYLA", bounds=bounds,
                    constraints=[{"type": "ineq", "fun": constraint}],
                    options={"rhobeg": settings.rhobeg, "tol": settings.rhoend,
                             "maxiter": settings.max_evals, "f_target": f_target, "catol": 1e-6})


def _phase1(problem: GaitProblem, z0: np.ndarray, stop_at: float | None) -> tuple[np.ndarray, Any]:
    """Maximise s subject to every normalised constraint margin >= s (epigraph form); stop
    early once s >= ``stop_at``."""
    d = len(z0)
    s0 = float(np.clip(problem.evaluate(z0).worst, -9.9, 9.9))
    result = _cobyla(lambda x: -x[d], lambda x: problem.evaluate(x[:d]).constraints - x[d],
                     np.append(z0, s0), problem.settings,
                     f_target=-np.inf if stop_at is None else -stop_at)
    return np.clip(result.x[:d], 0.0, 1.0), result


def _phase2(problem: GaitProblem, z0: np.ndarray) -> tuple[np.ndarray, Any]:
    """Maximise s + tie_break * mean(objective margins) subject to both objective margins >= s
    and every constraint >= 0."""
    d = len(z0)
    lam = problem.settings.tie_break

    def fun(x: np.ndarray) -> float:
        return -(x[d] + lam * float(problem.evaluate(x[:d]).objective_margins.mean()))

    def constraints(x: np.ndarray) -> np.ndarray:
        ev = problem.evaluate(x[:d])
        return np.concatenate([ev.objective_samples - x[d], ev.constraints])

    s0 = float(np.clip(problem.evaluate(z0).objective_margins.min(), -9.9, 9.9))
    result = _cobyla(fun, constraints, np.append(z0, s0), problem.settings)
    return np.clip(result.x[:d], 0.0, 1.0), result


def latin_hypercube(n: int, d: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` points of the unit box [0, 1]^d, one in each of n equal slices of every axis."""
    slices = np.stack([rng.permutation(n) for _ in range(d)], axis=1)
    return (slices + rng.uniform(0.0, 1.0, size=(n, d))) / max(n, 1)


def start_points(problem: GaitProblem, warm: Sequence[GaitConfig], rng: np.random.Generator
                 ) -> list[np.ndarray]:
    """The COBYLA starts: the best of the base gait, the warm starts and ``screen`` Latin-hypercube
    points of the box, each judged cheaply (``screen_samples``), kept ``start_spacing`` apart.

    Ranked feasible first (by objective), then by the worst margin: the max-min margins have
    many local maxima in distinct basins (e.g. long slow cycles with a wide sway, and short
    ones with a narrow sway), and a cheap global look finds better basins than random starts.
    """
    settings = problem.settings
    base = problem.to_unit(problem.base)
    points = [base] + [problem.to_unit(c) for c in warm]
    points += list(latin_hypercube(settings.screen, len(problem.free), rng))
    chosen: list[np.ndarray] = []
    scored = []
    for z in points:
        _, ev = problem.evaluate_config(problem.config_at(z), settings.screen_samples)
        scored.append(((ev.worst >= 0, ev.objective if ev.worst >= 0 else ev.worst), z))
    scored.sort(key=lambda item: item[0], reverse=True)
    for _, z in scored:
        if len(chosen) >= settings.starts:
            break
        if all(np.linalg.norm(z - c) >= settings.start_spacing for c in chosen):
            chosen.append(z)
    return chosen


def optimize_at_speed(speed: float, base: GaitConfig | None = None,
                      settings: SearchSettings | None = None, *, model: WholeBodyModel | None = None,
                      warm_starts: Sequence[GaitConfig] = (), maximise_margins: bool = True
                      ) -> OptimizationResult:
    """The gait with the most balance and torque margin at nominal speed ``speed`` (m/s).

    ``base`` gives the parameters that are not free and the first start. ``maximise_margins=
    False`` stops at the first start whose phase-1 point passes the verification (enough to
    answer "is this speed feasible?", as ``fastest_feasible`` asks). Raises ConfigError on a
    bad speed.
    """
    t_start = _time.perf_counter()
    if isinstance(speed, bool) or not isinstance(speed, (int, float)) or not math.isfinite(speed) \
            or speed <= 0:
        raise ConfigError(f"speed must be a finite number > 0 m/s, got {speed}")
    settings = settings or SearchSettings()
    base = base or GaitConfig()
    if model is None:
        from drake_ferl.whole_body import whole_body_model

        model = whole_body_model()
    problem = GaitProblem(float(speed), base, settings, model)
    rng = np.random.default_rng(settings.seed)
    starts = start_points(problem, warm_starts, rng)
    _, start_eval = problem.verify(problem.to_unit(base))
    phases: list[PhaseRecord] = []
    candidates: list[tuple[float, np.ndarray]] = []  # (objective, z), feasible when searched
    infeasible: list[tuple[float, np.ndarray]] = []  # (worst margin, z)
    chosen: tuple[FeasibilityReport, Evaluation] | None = None
    for k, z0 in enumerate(starts):
        z1, r1 = _phase1(problem, z0, stop_at=0.05 if maximise_margins else 0.0)
        e1 = problem.evaluate(z1)
        phases.append(PhaseRecord(1, k, int(r1.status), str(r1.message), int(r1.nfev), e1.worst))
        if e1.worst < 0:
            infeasible.append((e1.worst, z1))
            continue
        candidates.append((e1.objective, z1))
        if not maximise_margins:
            chosen = _verified(problem, z1)
            if chosen is not None:
                break
            continue
        z2, r2 = _phase2(problem, z1)
        e2 = problem.evaluate(z2)
        phases.append(PhaseRecord(2, k, int(r2.status), str(r2.message), int(r2.nfev), e2.objective))
        if e2.worst >= 0:
            candidates.append((e2.objective, z2))
    if chosen is None:
        for _, z in sorted(candidates, key=lambda c: -c[0]):
            chosen = _verified(problem, z)
            if chosen is not None:
                break
    if chosen is None:
        pool = infeasible + [(problem.evaluate(z).worst, z) for _, z in candidates]
        for _, z in sorted(pool, key=lambda c: -c[0]) + [(0.0, problem.to_unit(base))]:
            report, ev = problem.verify(z)
            if report is not None:
                chosen = (report, ev)
                break
        else:
            raise RuntimeError(f"check_gait failed on every gait found at {speed} m/s")
    report, ev = chosen
    result = OptimizationResult(
        speed=float(speed), feasible=_passes(report, ev), config=report.config, report=report,
        objective=ev.objective, worst_margin=ev.worst, start_config=start_eval.config,
        start_objective=start_eval.objective, start_worst_margin=start_eval.worst,
        start_feasible=bool(start_eval.worst >= 0), phases=tuple(phases),
        evaluations=problem.evaluations, seconds=_time.perf_counter() - t_start, message="",
        settings=settings, scales=problem.scales)
    return dataclasses.replace(result, message=describe(result, found_at_search=bool(candidates)))


def _passes(report: FeasibilityReport | None, ev: Evaluation) -> bool:
    """Feasible by the pass's verdict and (when required) by friction; no slack."""
    return bool(report is not None and report.feasible and ev.worst >= 0)


def _verified(problem: GaitProblem, z: np.ndarray) -> tuple[FeasibilityReport, Evaluation] | None:
    report, ev = problem.verify(z)
    return (report, ev) if _passes(report, ev) else None


def describe(result: OptimizationResult, found_at_search: bool = False) -> str:
    """One line: the verdict, and for an infeasible speed the best margins found."""
    c = result.config
    if result.feasible:
        m = result.report.checks
        return (f"feasible at {result.speed:g} m/s: balance margin {m['balance'].worst_margin:.1f} mm, "
                f"torque margin {m['effort'].worst_margin:.3f} N m, joint-rate margin "
                f"{m['joint_rates'].worst_margin:.2f} rad/s (period {c.period:g} s, step "
                f"{c.step_length:g} m)")
    names = tuple(n for n in CONSTRAINTS if result.settings.friction or n != "friction")
    ev = evaluation_of(result.report, result.settings, result.scales, names, slack=False)
    by_name = ev.constraints.reshape(len(names), -1).min(axis=1)
    failing = [n for n, g in zip(names, by_name, strict=True) if g < 0]
    worst = names[int(np.argmin(by_name))]
    margins = ", ".join(f"{n} {_fmt(result, n)}" for n in failing)
    note = ("; a gait feasible at the search's sampling failed the verification"
            if found_at_search else "")
    return (f"infeasible: no gait within the bounds reaches {result.speed:g} m/s; the best found "
            f"(period {c.period:g} s, step {c.step_length:g} m) has a worst normalised margin of "
            f"{result.worst_margin:.3f} ({worst}); failing: {margins}{note}")


def _fmt(result: OptimizationResult, name: str) -> str:
    if name == "friction":
        entry = friction_entry(result.report)
        return ("not evaluated" if not entry["evaluated"]
                else f"needs mu {entry['needed']:.2f} > {entry['sole_mu']:.2f}")
    check = result.report.checks[name]
    if check.worst_margin is None:
        return "not evaluated"
    return f"{check.worst_margin:.3g} {check.unit}"

