"""The seven checks of a sampled gait cycle, each one object (``checks.Check``).

They read a ``SampledCycle``, which ``feasibility.check_gait`` fills in two stages: the
kinematic part (joint references, reach) that every gait has, and the dynamic part (rates,
ZMP margins, wrenches, torques) that needs every ankle target of the cycle to be reachable.
``KINEMATIC_CHECKS`` run on the first, ``DYNAMIC_CHECKS`` on the second; ``CHECKS`` names all
seven in the report's order.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from drake_ferl.checks import Check, CheckResult, worst_at
from drake_ferl.gait_posing import loaded_feet, phase_name
from drake_ferl.robot import SIDES, RobotModel
from drake_ferl.whole_body import WholeBodyModel

ZMP_MODELS = ("multibody", "cart_table")
# mm: how far below the ground a swing sole's point may be and still pass the clearance check
# (a level swing sole starts and ends on the ground, so the exact margin is 0 there)
CLEARANCE_TOLERANCE = 1e-3


@dataclasses.dataclass(frozen=True)
class SampledCycle:
    """What the checks judge: one cycle of a gait, sampled, and the robot it is checked on.

    Arrays have one row per sample. The dynamic fields are None until every ankle target of
    the cycle is reachable and the motion has been posed.
    """

    period: float  # s
    time: np.ndarray  # (N,) s into the cycle
    stance: np.ndarray  # (N, 2) bool, [left, right] sole on the ground
    q: np.ndarray  # (N, 10) joint references, NaN where a target is unreachable
    reachable: np.ndarray  # (N, 2) bool, per leg
    reach_margin: np.ndarray  # (N, 2) m, per leg
    robot: RobotModel
    qdot: np.ndarray | None = None  # (N, 10) rad/s, the reference's rates
    balance_margin: np.ndarray | None = None  # (N,) m, of the ZMP model of the verdict
    other_balance_margin: np.ndarray | None = None  # (N,) m, of the other ZMP model
    zmp_model: str = "multibody"
    slip: float = 0.0  # m, the stance feet's largest disagreement about the trunk
    sole_height: float = 0.0  # m, the stance soles' largest height above the ground
    torque: np.ndarray | None = None  # (N, 10) N m
    wrench: np.ndarray | None = None  # (N, 2, 6) ground wrench [torque; force] at each sole
    model: WholeBodyModel | None = None
    # (N,) m, the lowest contact point of the swinging soles (NaN: no foot swings)
    swing_sole_low: np.ndarray | None = None

    @property
    def samples(self) -> int:
        return len(self.time)

    def where(self, i: int, extra: str = "") -> tuple[float, float, str]:
        """Sample ``i`` as (s into the cycle, phase, 'gait phase[, extra]')."""
        label = phase_name(self.stance[i]) + (f", {extra}" if extra else "")
        return float(self.time[i]), float(self.time[i] / self.period), label


class CycleCheck(Check):
    """A check of a ``SampledCycle``."""

    def run(self, cycle: SampledCycle) -> CheckResult:
        raise NotImplementedError

    def under_limit(self, values: np.ndarray, limit: np.ndarray, cycle: SampledCycle,
                    **extra) -> CheckResult:
        """The result of |values| (N, joints) staying under each joint's ``limit``: the margin
        is the smallest limit - |value|, at the sample and joint where it occurs."""
        slack = limit - np.abs(values)
        i, j = np.unravel_index(int(np.argmin(slack)), slack.shape)
        worst, joint = float(slack[i, j]), cycle.robot.joint_names[j]
        return self.result(worst >= 0, worst, *cycle.where(int(i), joint),
                           peak=float(abs(values[i, j])), limit=float(limit[j]),
                           worst_joint=joint, **extra)


class Reach(CycleCheck):
    """Every ankle target is reachable by the paper's IK. Margin: how far (mm) the worst target
    lies inside the leg's reach."""

    name, unit = "reach", "mm"

    def run(self, cycle: SampledCycle) -> CheckResult:
        margins = cycle.reach_margin
        flat = margins.min(axis=1)
        i = int(np.argmin(flat))
        leg = SIDES[int(np.argmin(margins[i]))]
        unreachable = int((~cycle.reachable.all(axis=1)).sum())
        return self.result(unreachable == 0, float(1e3 * flat[i]), *cycle.where(i, f"{leg} leg"),
                           unreachable_samples=unreachable, samples=cycle.samples, worst_leg=leg)

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        x = check.extra
        text = f"reach margin {check.worst_margin:.1f} mm {worst_at(check)}"
        if x["unreachable_samples"]:
            text += f"; {x['unreachable_samples']} of {x['samples']} ankle targets out of reach"
        return text


class JointLimits(CycleCheck):
    """Every joint reference is inside its SDF joint limit. Margin: the smallest distance to a
    limit (rad). Fails too when a target is out of reach (those samples have no reference)."""

    name, unit = "kinematics", "rad"

    def run(self, cycle: SampledCycle) -> CheckResult:
        q, robot = cycle.q, cycle.robot
        ok = cycle.reachable.all(axis=1)
        unreachable = int((~ok).sum())
        if not ok.any():
            return self.not_evaluated("no ankle target of the cycle is reachable (see reach)",
                                      unreachable_samples=unreachable)
        slack = np.where(ok[:, None], np.minimum(q - robot.lower, robot.upper - q), np.inf)
        i, j = np.unravel_index(int(np.argmin(slack)), slack.shape)
        worst = float(slack[i, j])
        label = robot.joint_names[j] + (f"; {unreachable} unreachable samples left out (see reach)"
                                        if unreachable else "")
        return self.result(unreachable == 0 and worst >= 0, worst, *cycle.where(i, label),
                           worst_margin_deg=float(np.degrees(worst)),
                           worst_joint=robot.joint_names[j], unreachable_samples=unreachable)

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        return (f"joint-limit margin {check.worst_margin:.3f} rad "
                f"({check.extra['worst_margin_deg']:.1f} deg) {worst_at(check)}")


class JointRates(CycleCheck):
    """|qdot_ref| stays under each joint's SDF velocity limit. Margin in rad/s."""

    name, unit = "joint_rates", "rad/s"

    def run(self, cycle: SampledCycle) -> CheckResult:
        return self.under_limit(cycle.qdot, cycle.robot.velocity_limit, cycle)

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        x = check.extra
        return (f"margin {check.worst_margin:.2f} rad/s (|qdot| {x['peak']:.2f} of "
                f"{x['limit']:.2f}) {worst_at(check)}")


def _nan_min(x: np.ndarray) -> float | None:
    finite = x[np.isfinite(x)]
    return float(finite.min()) if len(finite) else None


class Balance(CycleCheck):
    """The ZMP stays inside the support polygon of the feet on the ground. Margin: signed
    distance to the polygon's edge in mm, positive inside."""

    name, unit = "balance", "mm"

    def run(self, cycle: SampledCycle) -> CheckResult:
        used, zmp_model = cycle.balance_margin, cycle.zmp_model
        no_zmp = int(np.isnan(used).sum())
        extra = {
            "outside_samples": int((used < 0).sum()),
            "no_zmp_samples": no_zmp,  # the total normal force would be <= 0: no ZMP exists
            "zmp_model": zmp_model,
            "other_model": ZMP_MODELS[1 - ZMP_MODELS.index(zmp_model)],
            "other_model_worst_margin": _nan_min(1e3 * cycle.other_balance_margin),
            "stance_slip_mm": 1e3 * cycle.slip,
            "stance_sole_height_mm": 1e3 * cycle.sole_height,
        }
        if no_zmp == len(used):
            return self.not_evaluated("the ground would have to pull the robot at every sample",
                                      **extra)
        i = int(np.nanargmin(used))
        worst_mm = float(1e3 * used[i])
        return self.result(worst_mm >= 0 and no_zmp == 0, worst_mm, *cycle.where(i), **extra)

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        x = check.extra
        text = (f"ZMP margin {check.worst_margin:.1f} mm {worst_at(check)}; {x['outside_samples']} "
                f"samples outside; {x['other_model'].replace('_', '-')} ZMP "
                f"{x['other_model_worst_margin']:.1f} mm")
        if x["no_zmp_samples"]:
            text += f"; no ZMP at {x['no_zmp_samples']} samples (the ground would have to pull)"
        return text


class Effort(CycleCheck):
    """The joint torques of whole-body inverse dynamics stay under each joint's SDF effort
    limit. Margin in N m."""

    name, unit = "effort", "N m"

    def run(self, cycle: SampledCycle) -> CheckResult:
        torque, names = cycle.torque, cycle.robot.joint_names
        return self.under_limit(torque, cycle.robot.effort_limit, cycle,
                                peak_per_joint={n: float(np.abs(torque[:, k]).max())
                                                for k, n in enumerate(names)})

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        x = check.extra
        return (f"torque margin {check.worst_margin:.3f} N m (|tau| {x['peak']:.3f} of "
                f"{x['limit']:.3f}) {worst_at(check)}")


class Contact(CycleCheck):
    """The feet never need to pull on the ground: the normal force of every loaded foot stays
    positive. Margin: the smallest normal force (N). The friction it needs is reported, not
    judged."""

    name, unit = "contact", "N"

    def run(self, cycle: SampledCycle) -> CheckResult:
        wrench, stance, model = cycle.wrench, cycle.stance, cycle.model
        normal = wrench[:, :, 5]
        loaded = loaded_feet(wrench)
        # Every loaded foot must push; a sample where no split lets every loaded foot push
        # shows its (negative) normal force.
        per_sample = np.where(loaded, normal, np.inf).min(axis=1)
        i = int(np.argmin(per_sample))
        k = int(np.argmin(np.where(loaded[i], normal[i], np.inf)))
        worst = float(per_sample[i])
        tangential = np.hypot(wrench[:, :, 3], wrench[:, :, 4])
        ratio = np.where(loaded & (normal > 0), tangential / np.where(normal > 0, normal, 1.0), 0.0)
        i_r = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        total = np.where(loaded, normal, 0.0).sum(axis=1)
        return self.result(
            worst > 0, worst, *cycle.where(i, f"{SIDES[k]} foot"),
            max_friction_ratio=float(ratio[i_r]),
            max_friction_ratio_time=cycle.where(int(i_r[0]))[0],
            sole_friction=float(min(s.friction for s in model.soles.values())),
            total_normal_force_range=[float(total.min()), float(total.max())],
            weight=float(model.mass * -model.gravity[2]),
            double_support_one_foot_samples=int((stance.all(axis=1) & ~loaded.all(axis=1)).sum()))

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        x = check.extra
        text = (f"min normal force {check.worst_margin:.2f} N {worst_at(check)}; friction needed "
                f"{x['max_friction_ratio']:.2f} (sole mu {x['sole_friction']:.2f}")
        if x["max_friction_ratio"] > x["sole_friction"]:
            text += f", exceeded at {x['max_friction_ratio_time']:.3f} s: the sole would slip; "
            text += "not part of the verdict"
        return text + ")"


class Clearance(CycleCheck):
    """The swing soles stay above the ground: no contact point of a foot in the air goes
    below it by more than ``CLEARANCE_TOLERANCE``. Margin (mm): the lowest such point's
    height plus that tolerance, so at best about the tolerance (each swing starts and ends on
    the ground). The paper's swing path keeps the sole level above its lifted ankle;
    ``gait.swing_space: joint`` does not by construction, and this is its check."""

    name, unit = "clearance", "mm"

    def run(self, cycle: SampledCycle) -> CheckResult:
        margin = clearance_margins(cycle.swing_sole_low)
        if not np.isfinite(margin).any():
            return self.result(True, CLEARANCE_TOLERANCE, *cycle.where(0), swing_samples=0)
        i = int(np.nanargmin(margin))
        return self.result(bool(margin[i] >= 0), float(margin[i]), *cycle.where(i),
                           swing_samples=int(np.isfinite(margin).sum()))

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        return (f"lowest swing-sole point {check.worst_margin - CLEARANCE_TOLERANCE:+.2f} mm "
                f"{worst_at(check)}")


def swing_sole_low(sole_points: np.ndarray, stance: np.ndarray) -> np.ndarray:
    """(N,) m, the lowest contact point of the soles not on the ground at each sample (NaN
    where both are down); ``sole_points`` (N, 2, k, 3) in the world, ``stance`` (N, 2)."""
    heights = np.where(stance, np.inf, sole_points[:, :, :, 2].min(axis=2)).min(axis=1)
    return np.where(np.isfinite(heights), heights, np.nan)


def clearance_margins(swing_low: np.ndarray) -> np.ndarray:
    """The clearance check's margin (mm) at each sample, from ``swing_sole_low`` (m); NaN
    where no foot swings."""
    return 1e3 * swing_low + CLEARANCE_TOLERANCE


KINEMATIC_CHECKS: tuple[CycleCheck, ...] = (Reach(), JointLimits())
DYNAMIC_CHECKS: tuple[CycleCheck, ...] = (JointRates(), Balance(), Effort(), Contact(),
                                           Clearance())
CHECKS: tuple[str, ...] = tuple(c.name for c in KINEMATIC_CHECKS + DYNAMIC_CHECKS)
