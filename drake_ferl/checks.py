"""The result of one feasibility check, and how each named check describes it.

A check is a function that returns a ``CheckResult``; next to it, a describer registered with
``@describes(name)`` turns that result into the report's one line of detail, so that a check's
computation and its wording live together (the feasibility pass's six checks in
``feasibility``, ``walks_alone`` in ``walk_alone``), and the report prints any check through
``describe`` without knowing it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any


@dataclasses.dataclass(frozen=True)
class CheckResult:
    """The verdict of one check, its worst margin and where in the cycle it occurs."""

    name: str
    feasible: bool
    worst_margin: float | None  # in ``unit``; None when the check could not be evaluated
    unit: str
    worst_time: float | None  # s into the sampled cycle
    worst_phase: float | None  # the same as a fraction of the period, in [0, 1)
    where: str  # the gait phase there, and the joint or foot concerned
    evaluated: bool = True
    extra: dict[str, Any] = dataclasses.field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        data = {"feasible": self.feasible, "worst_margin": self.worst_margin, "unit": self.unit,
                "worst_time": self.worst_time, "worst_phase": self.worst_phase,
                "where": self.where, "evaluated": self.evaluated}
        data.update(self.extra)
        return data



_DESCRIBERS: dict[str, Callable[[CheckResult], str]] = {}


def describes(name: str) -> Callable[[Callable[[CheckResult], str]], Callable[[CheckResult], str]]:
    """Register the function that describes the results of check ``name``."""
    def register(function: Callable[[CheckResult], str]) -> Callable[[CheckResult], str]:
        _DESCRIBERS[name] = function
        return function

    return register


def describe(check: CheckResult) -> str:
    """The report's detail for ``check`` (its margin, where and when)."""
    if not check.evaluated:
        return f"not evaluated: {check.where}"
    describer = _DESCRIBERS.get(check.name)
    if describer is None:
        return f"worst margin {check.worst_margin} {check.unit} ({check.where})"
    return describer(check)


def worst_at(check: CheckResult) -> str:
    """Where the worst margin is: 'at T s (phase P, WHERE)'."""
    return f"at {check.worst_time:.3f} s (phase {check.worst_phase:.3f}, {check.where})"
