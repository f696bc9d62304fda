"""The gait search's problem: the free parameters and their bounds, the required margins, the
settings, and ``GaitProblem``, which maps a point of the unit box to a gait, judges it by the
feasibility pass and returns the objective and the per-sample constraints."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from drake_ferl.config import GaitConfig
from drake_ferl.config_io import ConfigError, to_dict
from drake_ferl.feasibility import MIN_SAMPLES, CycleTrace, FeasibilityReport, check_gait
from drake_ferl.feasibility_checks import (
    CHECKS,
    CLEARANCE_TOLERANCE,
    clearance_margins,
    swing_sole_low,
)
from drake_ferl.gait import SinusoidalGait
from drake_ferl.gait_posing import reach_margin
from drake_ferl.whole_body import WholeBodyModel

FREE_PARAMETERS = ("period", "step_height", "stance_width", "stance_height", "stance_x",
                   "sway_amplitude", "sway_phase", "double_support_ratio")
CONSTRAINTS = (*CHECKS, "friction")
OBJECTIVE_CHECKS = ("balance", "effort")
METHOD = "COBYLA"
_STENCIL = 1e-5  # s, gait.py's central-difference step for the joint rates
_ROUND = {"period": 4, "step_length": 6, "step_height": 5, "stance_width": 5, "stance_height": 5,
          "stance_x": 5, "sway_amplitude": 5, "sway_phase": 4, "double_support_ratio": 4}


@dataclasses.dataclass(frozen=True)
class GaitBounds:
    """The search box: (lower, upper) of every parameter the optimiser may choose.

    The step length is not free (``speed * period / 2``); the reach check bounds it.
    """

    period: tuple[float, float] = (0.5, 2.0)  # s; 0.6 s cycles already fell alone in design.md 5;
    # beyond 2 s the steps of a useful speed outgrow the legs' reach
    step_height: tuple[float, float] = (0.015, 0.04)  # m; >= 15 mm so that the 3 mm sole spheres
    # clear the ground while the trunk rocks (an estimate); above 40 mm the reach margin goes
    stance_width: tuple[float, float] = (0.010, 0.035)  # m; each sole's inner edge is 3.6 mm
    # inside its ankle-roll axis (SDF), so 10 mm leaves a 13 mm gap between the soles
    stance_height: tuple[float, float] = (0.185, 0.228)  # m; hip-roll axes above the soles,
    # 0.233 m with straight legs; khr3hv.md suggests a hip-pitch height of 0.17-0.18 m (0.21-0.22)
    stance_x: tuple[float, float] = (-0.015, 0.03)  # m; both ankles ahead (+) of the hips (the
    # sole's centre is 21 mm behind the ankle, the trunk's CoM ahead of the hips)
    sway_amplitude: tuple[float, float] = (0.0, 0.06)  # m; each sole's centre is 24 mm outward
    # of its ankle, so at most stance_width + 24 mm from the mid-plane
    sway_phase: tuple[float, float] = (0.0, 0.5 * math.pi)  # rad; delays the sway's peak from
    # the end of double support (0, the default gait's) by up to a quarter cycle
    double_support_ratio: tuple[float, float] = (0.1, 0.6)  # of each half cycle

    def __post_init__(self) -> None:
        for name in FREE_PARAMETERS:
            lo, hi = getattr(self, name)
            if not lo < hi:
                raise ConfigError(f"bounds.{name} must have lower < upper, got ({lo}, {hi})")
        if self.period[0] <= 0 or not 0 <= self.double_support_ratio[0] <= self.double_support_ratio[1] < 1:
            raise ConfigError("bounds: period must be > 0 and double_support_ratio in [0, 1)")

    def interval(self, name: str) -> tuple[float, float]:
        return getattr(self, name)

    def to_dict(self) -> dict[str, list[float]]:
        return {name: list(getattr(self, name)) for name in FREE_PARAMETERS}


@dataclasses.dataclass(frozen=True)
class RequiredMargins:
    """Slack each constraint keeps during the search (in the check's unit), so that the gait
    still passes at the verification's denser sampling and after rounding."""

    reach: float = 0.5  # mm
    kinematics: float = 0.01  # rad
    joint_rates: float = 0.1  # rad/s
    balance: float = 0.5  # mm
    effort: float = 0.02  # N m
    contact: float = 0.2  # N
    clearance: float = 0.0  # mm: a swing sole starts and ends on the ground (at best 0)
    friction: float = 0.03  # friction coefficient: needed ratio <= mu - this


@dataclasses.dataclass(frozen=True)
class SearchSettings:
    """How hard the optimiser searches; every default lives here."""

    starts: int = 6  # COBYLA runs, from the best points of the screening
    screen: int = 384  # Latin-hypercube points of the box screened (with the base and warm starts)
    start_spacing: float = 0.3  # least distance between two starts, in the unit box
    seed: int = 0  # seeds the Generator of the screening's random points
    screen_samples: int = 60  # samples per cycle in the screening
    samples: int = 160  # samples per cycle during the search
    verify_samples: int = 400  # samples per cycle of the final check (the feasibility CLI's)
    max_evals: int = 300  # gait evaluations per COBYLA phase and start
    rhobeg: float = 0.2  # initial trust-region radius, in the unit box
    rhoend: float = 1e-3  # final radius: 1/1000 of each interval
    tie_break: float = 0.1  # weight of the mean of the two objective margins
    friction: bool = True  # also require the needed friction ratio <= the sole's mu
    reach_scale: float = 10.0  # mm: one normalised unit of reach margin
    kinematics_scale: float = 0.2  # rad: one normalised unit of joint-limit margin
    clearance_scale: float = 5.0  # mm: one normalised unit of swing-sole clearance
    free: tuple[str, ...] = FREE_PARAMETERS  # the parameters chosen; the rest come from the base
    required: RequiredMargins = dataclasses.field(default_factory=RequiredMargins)
    bounds: GaitBounds = dataclasses.field(default_factory=GaitBounds)

    def __post_init__(self) -> None:
        if self.starts < 1:
            raise ConfigError(f"starts must be >= 1, got {self.starts}")
        if self.screen < 0:
            raise ConfigError(f"screen must be >= 0, got {self.screen}")
        if self.start_spacing < 0:
            raise ConfigError(f"start_spacing must be >= 0, got {self.start_spacing}")
        for name in ("screen_samples", "samples", "verify_samples"):
            if getattr(self, name) < MIN_SAMPLES:
                raise ConfigError(f"{name} must be >= {MIN_SAMPLES}, got {getattr(self, name)}")
        if self.max_evals < 10:
            raise ConfigError(f"max_evals must be >= 10, got {self.max_evals}")
        if not 0 < self.rhoend < self.rhobeg <= 1:
            raise ConfigError(f"need 0 < rhoend < rhobeg <= 1, got {self.rhoend}, {self.rhobeg}")
        unknown = [n for n in self.free if n not in FREE_PARAMETERS]
        if unknown or not self.free or len(set(self.free)) != len(self.free):
            raise ConfigError(f"free parameters must be distinct names among "
                              f"{', '.join(FREE_PARAMETERS)}; got {', '.join(self.free) or 'none'}")
        if self.tie_break < 0:
            raise ConfigError(f"tie_break must be >= 0, got {self.tie_break}")


@dataclasses.dataclass(frozen=True)
class Evaluation:
    """One candidate gait as the search sees it."""

    config: GaitConfig
    margins: dict[str, float | None]  # per constraint, in the check's unit (None: not evaluated)
    constraints: np.ndarray  # normalised (margin - required) / scale, per constraint and sample
    objective_samples: np.ndarray  # normalised balance, then torque margins per sample, no slack
    objective_margins: np.ndarray  # their minima: the normalised [balance, torque] margins
    objective: float  # min of objective_margins + tie_break * their mean

    @property
    def worst(self) -> float:
        """The worst normalised constraint margin (>= 0: feasible at the search's sampling)."""
        return float(self.constraints.min())


@dataclasses.dataclass(frozen=True)
class PhaseRecord:
    """What one COBYLA run did."""

    phase: int  # 1: maximise the worst constraint margin, 2: maximise the objective
    start: int
    status: int
    message: str
    evaluations: int
    value: float  # phase 1: the worst normalised margin; phase 2: the objective

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True)
class OptimizationResult:
    """The best gait found at one speed, verified by the feasibility pass."""

    speed: float
    feasible: bool  # the verified report says feasible (and the friction constraint holds)
    config: GaitConfig  # the best feasible gait, or the least infeasible one found
    report: FeasibilityReport  # check_gait of ``config`` at verify_samples, no slack
    objective: float  # of ``config`` (at the verification's sampling)
    worst_margin: float  # its worst normalised constraint margin (verification sampling)
    start_config: GaitConfig  # the base gait at this speed (clipped into the box): the reference point
    start_objective: float
    start_worst_margin: float
    start_feasible: bool
    phases: tuple[PhaseRecord, ...]
    evaluations: int  # gait evaluations in all
    seconds: float
    message: str  # one line: what was found
    settings: SearchSettings
    scales: dict[str, float]  # one normalised unit of each margin

    @property
    def normalized_margins(self) -> dict[str, float | None]:
        return {n: (None if m is None else m / self.scales[n])
                for n, m in _margins_of(self.report).items()}

    def to_dict(self) -> dict[str, Any]:
        """JSON form: the chosen parameters, the margins per check, the speed, the optimiser."""
        checks = self.report.to_dict()
        margins = {name: checks[name] for name in CHECKS}
        margins["friction"] = friction_entry(self.report)
        statuses = [p.message for p in self.phases]
        return {
            "speed": self.speed,
            "nominal_speed": self.config.nominal_speed,
            "feasible": self.feasible,
            "message": self.message,
            "parameters": {n: getattr(self.config, n) for n in ("step_length", *self.settings.free)},
            "gait": to_dict(self.config),
            "objective": self.objective,
            "objective_definition": "min(balance / half sole width, torque margin / effort limit)"
                                    f" + {self.settings.tie_break} * their mean",
            "worst_normalized_margin": self.worst_margin,
            "margins": margins,
            "normalized_margins": self.normalized_margins,
            "failed": self.report.failed,
            "start": {"gait": to_dict(self.start_config), "objective": self.start_objective,
                      "worst_normalized_margin": self.start_worst_margin,
                      "feasible": self.start_feasible},
            "optimizer": {
                "method": METHOD,
                "status": "feasible" if self.feasible else "infeasible",
                "evaluations": self.evaluations,
                "iterations": sum(p.evaluations for p in self.phases),
                "phases": [p.to_dict() for p in self.phases],
                "last_message": statuses[-1] if statuses else None,
                "seconds": self.seconds,
            },
            "settings": _settings_dict(self.settings),
        }


def _settings_dict(settings: SearchSettings) -> dict[str, Any]:
    data = dataclasses.asdict(settings)
    data["free"] = list(settings.free)
    data["bounds"] = settings.bounds.to_dict()
    return data


def friction_entry(report: FeasibilityReport) -> dict[str, Any]:
    contact = report.checks["contact"]
    if not contact.evaluated:
        return {"evaluated": False, "worst_margin": None}
    mu, ratio = contact.extra["sole_friction"], contact.extra["max_friction_ratio"]
    return {"evaluated": True, "worst_margin": mu - ratio, "unit": "friction coefficient",
            "needed": ratio, "sole_mu": mu, "worst_time": contact.extra["max_friction_ratio_time"],
            "feasible": bool(ratio <= mu)}


def _margins_of(report: FeasibilityReport) -> dict[str, float | None]:
    margins: dict[str, float | None] = {n: report.checks[n].worst_margin for n in CHECKS}
    margins["friction"] = friction_entry(report)["worst_margin"]
    return margins


def margin_scales(model: WholeBodyModel, settings: SearchSettings | None = None) -> dict[str, float]:
    """One normalised unit of each margin; from the robot model wherever the robot defines it.

    balance: half the width of a sole's contact points (the most a ZMP on one foot can have);
    joint_rates, effort: the smallest servo limit; contact: the robot's weight; friction: 1;
    reach, kinematics, clearance: the settings' scales.
    """
    settings = settings or SearchSettings()
    robot = model.robot
    half_width = min(0.5 * float(np.ptp(s.p_F_points[:, 1])) for s in model.soles.values())
    return {"reach": settings.reach_scale, "kinematics": settings.kinematics_scale,
            "joint_rates": float(robot.velocity_limit.min()), "balance": 1e3 * half_width,
            "effort": float(robot.effort_limit.min()),
            "contact": float(model.mass * -model.gravity[2]), "friction": 1.0,
            "clearance": settings.clearance_scale}


def sample_margins(report: FeasibilityReport) -> dict[str, np.ndarray] | None:
    """Each constraint's margin at every sample of the cycle (in the check's unit; the worst
    joint or foot of the sample), or None when some ankle target is out of reach. The minimum
    of each is the check's worst margin."""
    tr, robot = report.trace, report.robot
    if tr.torque is None:
        return None
    loaded = np.abs(tr.wrench).sum(axis=-1) > 0
    normal = tr.normal_force
    tangential = np.hypot(tr.wrench[:, :, 3], tr.wrench[:, :, 4])
    pushing = loaded & (normal > 0)
    ratio = np.where(pushing, tangential / np.where(pushing, normal, 1.0), 0.0).max(axis=1)
    balance = 1e3 * tr.balance_margin
    return {
        "reach": 1e3 * tr.reach_margin.min(axis=1),
        "kinematics": np.minimum(tr.q - robot.lower, robot.upper - tr.q).min(axis=1),
        "joint_rates": (robot.velocity_limit - np.abs(tr.qdot)).min(axis=1),
        # No ZMP (the ground would have to pull): as bad as a ZMP a sole's length outside.
        "balance": np.where(np.isfinite(balance), balance, -1e3 * robot.legs["left"].sole_size[0]),
        "effort": (robot.effort_limit - np.abs(tr.torque)).min(axis=1),
        "contact": np.where(loaded, normal, np.inf).min(axis=1),
        "friction": report.checks["contact"].extra["sole_friction"] - ratio,
        "clearance": _clearance_margins(tr),
    }


def _clearance_margins(trace: CycleTrace) -> np.ndarray:
    """The clearance check's margin at each sample; a sample with both feet down takes the
    best swing sample's (it has nothing to clear)."""
    low = clearance_margins(swing_sole_low(trace.sole_points, trace.stance))
    best = float(np.nanmax(low)) if np.isfinite(low).any() else CLEARANCE_TOLERANCE
    return np.where(np.isfinite(low), low, best)


def evaluation_of(report: FeasibilityReport, settings: SearchSettings, scales: dict[str, float],
                  constraint_names: Sequence[str] = CONSTRAINTS, slack: bool = True) -> Evaluation:
    """Normalised constraint margins and objective of a feasibility report.

    The constraints are per sample (one value per sample and constraint, the worst joint of the
    sample): a minimum over the samples would have a kink wherever the worst sample moves, and
    COBYLA's linear models fit each sample's smooth margin much better. When some ankle target
    is out of reach every value is the normalised reach margin minus one: worse than the reach
    itself, and improving with it, so the search is pulled back into reach rather than meeting
    a cliff.
    """
    margins = _margins_of(report)
    required = dataclasses.asdict(settings.required) if slack else dict.fromkeys(CONSTRAINTS, 0.0)
    per_sample = sample_margins(report)
    n = report.samples
    if per_sample is None:
        fallback = (margins["reach"] - required["reach"]) / scales["reach"] - 1.0
        constraints = np.full(n * len(constraint_names), fallback)
        objective_samples = np.full(n * len(OBJECTIVE_CHECKS), fallback)
    else:
        constraints = np.concatenate([(per_sample[k] - required[k]) / scales[k]
                                      for k in constraint_names])
        objective_samples = np.concatenate([per_sample[k] / scales[k] for k in OBJECTIVE_CHECKS])
    objective_margins = objective_samples.reshape(len(OBJECTIVE_CHECKS), n).min(axis=1)
    objective = float(objective_margins.min() + settings.tie_break * objective_margins.mean())
    return Evaluation(report.config, margins, constraints, objective_samples, objective_margins,
                      objective)


class GaitProblem:
    """The optimisation problem at one speed: unit-box variables to gait, margins and objective."""

    def __init__(self, speed: float, base: GaitConfig, settings: SearchSettings,
                 model: WholeBodyModel) -> None:
        self.speed, self.base, self.settings, self.model = speed, base, settings, model
        self.free = settings.free
        self.lower = np.array([settings.bounds.interval(n)[0] for n in self.free])
        self.upper = np.array([settings.bounds.interval(n)[1] for n in self.free])
        # The paper's swing path keeps the sole level above its lifted ankle: its clearance
        # margin is ~0 by construction, and COBYLA would treat it as an active constraint.
        skipped = {*(() if settings.friction else ("friction",)),
                   *(("clearance",) if base.swing_space == "cartesian" else ())}
        self.constraint_names = tuple(n for n in CONSTRAINTS if n not in skipped)
        self.scales = margin_scales(model, settings)
        self.evaluations = 0
        self._cache: dict[bytes, Evaluation] = {}

    def to_unit(self, config: GaitConfig) -> np.ndarray:
        """The unit-box point of a gait's free parameters (clipped into the box)."""
        x = np.array([getattr(config, n) for n in self.free])
        return np.clip((x - self.lower) / (self.upper - self.lower), 0.0, 1.0)

    def config_at(self, z: np.ndarray) -> GaitConfig:
        """The gait at unit-box point ``z``, rounded as the YAML will hold it."""
        x = self.lower + np.clip(z, 0.0, 1.0) * (self.upper - self.lower)
        values = {n: round(float(v), _ROUND[n]) for n, v in zip(self.free, x, strict=True)}
        period = values.get("period", self.base.period)
        values["step_length"] = round(0.5 * self.speed * period, _ROUND["step_length"])
        return dataclasses.replace(self.base, **values)

    def evaluate(self, z: np.ndarray) -> Evaluation:
        """The search's evaluation (search sampling, with slack) at ``z``, cached."""
        z = np.clip(np.asarray(z, dtype=float), 0.0, 1.0)
        key = z.tobytes()
        if key not in self._cache:
            self._cache[key] = self.evaluate_config(self.config_at(z))[1]
        return self._cache[key]

    def evaluate_config(self, config: GaitConfig, samples: int | None = None, slack: bool = True
                        ) -> tuple[FeasibilityReport | None, Evaluation]:
        """Check one gait; ``slack=False`` judges it with no required margins (the verdict).

        The report is None when ``check_gait`` raised: an ankle target that is just reachable
        at every sample can be out of reach at the rates' central-difference stencil (t +- 10
        us), and the pass's rate evaluation then raises ValueError; with the ZMP trunk plan,
        planning itself raises when the legs cannot reach. Such a gait counts as out of reach
        (by its reach margin without the trunk plan's shift, when the plan cannot be made)."""
        self.evaluations += 1
        samples = samples or self.settings.samples
        try:
            report = check_gait(config, samples=samples, model=self.model)
        except ValueError:
            return None, self._at_reach_edge(config, samples, slack)
        return report, evaluation_of(report, self.settings, self.scales, self.constraint_names, slack)

    def _at_reach_edge(self, config: GaitConfig, samples: int, slack: bool) -> Evaluation:
        gait = SinusoidalGait(config, self.model.robot, validate=False)
        t = gait.sample_cycle(samples)
        times = np.concatenate([t - _STENCIL, t, t + _STENCIL])
        try:
            paths = gait.foot_paths(times)
        except ValueError:  # the ZMP trunk plan poses the robot, and cannot if it is out of reach
            paths = gait.nominal_paths(times)
        legs = self.model.robot.legs
        reach = 1e3 * min(float(reach_margin(paths.left, legs["left"]).min()),
                          float(reach_margin(paths.right, legs["right"]).min()), 0.0) - 1e-3
        required = self.settings.required.reach if slack else 0.0
        fallback = (reach - required) / self.scales["reach"] - 1.0
        k = len(self.constraint_names)
        margins: dict[str, float | None] = dict.fromkeys(CONSTRAINTS)
        margins["reach"] = reach
        objective_margins = np.full(len(OBJECTIVE_CHECKS), fallback)
        return Evaluation(config, margins, np.full(k * samples, fallback),
                          np.full(len(OBJECTIVE_CHECKS) * samples, fallback), objective_margins,
                          float(fallback * (1.0 + self.settings.tie_break)))

    def verify(self, z: np.ndarray) -> tuple[FeasibilityReport | None, Evaluation]:
        """The gait at ``z`` judged as the feasibility CLI would (verify_samples, no slack)."""
        return self.evaluate_config(self.config_at(z), self.settings.verify_samples, slack=False)


