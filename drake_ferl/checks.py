"""A feasibility check as one object, and the result it returns.

Each check is a ``Check`` subclass that holds everything about it: its ``name`` (the report's
and the JSON's key), the ``unit`` of its margin, how it runs (``run``) and how it describes its
result in the report's one line (``describe_result``). The seven checks of the sampled cycle are
in ``feasibility_checks``, ``walks_alone`` in ``walk_alone``. Defining a subclass registers
it, so the report prints any result through ``describe`` without knowing its check.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar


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


class Check:
    """One check: its name, the unit of its margin, how it runs and how it reads."""

    name: ClassVar[str]
    unit: ClassVar[str]
    registry: ClassVar[dict[str, type[Check]]] = {}

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "name" in cls.__dict__:  # a concrete check, not an intermediate base
            Check.registry[cls.name] = cls

    @classmethod
    def result(cls, feasible: bool, worst_margin: float | None, worst_time: float | None,
               worst_phase: float | None, where: str, **extra: Any) -> CheckResult:
        """This check's result (name and unit filled in)."""
        return CheckResult(cls.name, bool(feasible), worst_margin, cls.unit, worst_time,
                           worst_phase, where, extra=extra)

    @classmethod
    def not_evaluated(cls, reason: str, **extra: Any) -> CheckResult:
        """A failed result of a check that could not run, saying why."""
        return CheckResult(cls.name, False, None, cls.unit, None, None, reason, evaluated=False,
                           extra=extra)

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        """The report's detail of an evaluated result: its margin, where and when."""
        return f"worst margin {check.worst_margin} {check.unit} ({check.where})"


def describe(check: CheckResult) -> str:
    """The report's detail for ``check``, in its own check's words."""
    if not check.evaluated:
        return f"not evaluated: {check.where}"
    return Check.registry.get(check.name, Check).describe_result(check)


def worst_at(check: CheckResult) -> str:
    """Where the worst margin is: 'at T s (phase P, WHERE)'."""
    return f"at {check.worst_time:.3f} s (phase {check.worst_phase:.3f}, {check.where})"
