"""The feasibility pass on a flight of stairs (issue 19): does the reference's nominal motion
put its feet on the treads, lift the swing sole over each riser edge, and carry the body up
within the servos' torque?

The motion judged is the reference's over the whole flight (not one periodic cycle), in the
world that the stairs plan assumes (``stairs_plan.StairsPlan``): the trunk level, its x the
plan's ``trunk_x(t)`` (the nominal speed, or the calibrated ``speed_ratio``) plus the shift
the footholds give it (``StairsPlan.trunk_shift``), its height ``stance_height`` above the
plan's trunk height (the lower foot's tread plus ``trunk_share`` of the difference). Each
foot is where the joint references put it under that trunk: ``kinematics.leg_fk`` of
q_ref(t), and the sole outline of the SDF (``LegGeometry.p_F_sole_center`` and
``sole_size``). Without the stairs plan the feet stay level, so the checks say what the
paper's reference does at the risers.

Checks (each a ``checks.Check``, in the report beside the cycle's six):

- ``stairs_reach``: every ankle target of the flight is reachable (the IK's own verdict).
- ``footholds``: at every sample a foot stands, its sole lies on one tread: margin (mm) the
  smallest distance of a standing sole's ends from the riser edges (negative: it straddles an
  edge, or its toe is inside a riser).
- ``edge_clearance``: over every riser edge that a swinging sole crosses, its lowest point
  clears the edge's top by ``clearance`` (default 5 mm). Margin (mm): the lowest clearance
  less that.
- ``stairs_joint_rates``: the joint references' rates over the whole flight (central
  differences) under each joint's SDF velocity limit, the servo's speed, as the cycle's
  ``joint_rates`` holds the flat cycle. Margin (rad/s).
- ``stairs_effort``: Drake's whole-body inverse dynamics of the flight's motion (velocities
  and accelerations by central differences; the least-torque split of the ground wrenches in
  double support, as the cycle's ``effort``), joint torques under the SDF's effort limit
  while one foot is a riser higher than the other or the trunk rises. A reference without the
  stairs plan never lifts the body, so this check judges it on the plan's motion (default
  settings) and says so.

Times are seconds since the gait started.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from drake_ferl.checks import Check, CheckResult
from drake_ferl.config import GaitConfig, SimConfig, StairsPlanConfig
from drake_ferl.config_io import with_overrides
from drake_ferl.gait import SinusoidalGait
from drake_ferl.gait_posing import contact_wrenches, evaluate_poses, joint_references, stance_soles
from drake_ferl.kinematics import leg_fk
from drake_ferl.robot import SIDES, RobotModel
from drake_ferl.stairs_plan import StairsPlan
from drake_ferl.stairs_probe import edge_clearance
from drake_ferl.terrain import ground_height, riser_edges
from drake_ferl.whole_body import WholeBodyModel

DEFAULT_CLEARANCE = 0.005  # m, the swing sole's lowest point over an edge, at least
SAMPLE_STEP = 0.005  # s, the plant's step
AFTER_TOP = 1.0  # s sampled after the plan's trunk passes the top's success line


@dataclasses.dataclass(frozen=True)
class FlightMotion:
    """The reference's nominal motion over a flight, sampled."""

    time: np.ndarray  # (N,) s since the gait started
    stance: np.ndarray  # (N, 2) bool, [left, right] foot standing
    q: np.ndarray  # (N, 10) joint references, NaN where unreachable
    reachable: np.ndarray  # (N, 2) bool
    p_WT: np.ndarray  # (N, 3) trunk origin in the world
    sole_lo: np.ndarray  # (N, 2) world x of each sole's rear outline
    sole_hi: np.ndarray  # (N, 2) and of its front
    sole_z: np.ndarray  # (N, 2) world z of each sole's lowest corner
    sim: SimConfig
    planned: bool  # the stairs plan moves the feet (False: the paper's level feet)


def flight_motion(gait: GaitConfig, plan: StairsPlanConfig, sim: SimConfig, robot: RobotModel,
                  step: float = SAMPLE_STEP) -> FlightMotion:
    """Sample the reference (with ``plan`` when enabled) over ``sim``'s flight, from t = 0 until
    ``AFTER_TOP`` after the plan's trunk passes the top's success line."""
    if sim.terrain != "stairs":
        raise ValueError("the stairs checks need sim.terrain: stairs")
    world = StairsPlan.from_config(gait, sim, plan) if plan.enabled else StairsPlan(gait, sim)
    reference = SinusoidalGait(gait, robot, validate=False, heights=world if plan.enabled else None)
    speed = world.config.speed_ratio * gait.nominal_speed
    end = gait.ramp_time + (sim.stairs.success_x - float(world.trunk_x(gait.ramp_time))) / speed
    t = np.arange(0.0, end + AFTER_TOP, step)
    paths = reference.foot_paths(t)
    stance = stance_soles(paths)
    q, reachable = joint_references(paths, robot)
    x = world.trunk_x(t)
    z = np.full_like(t, gait.stance_height)
    if plan.enabled:
        z = z + world.trunk_height(t)
        if world.footholds:
            x = x + world.trunk_shift(t)
    p_WT = np.stack([x, np.zeros_like(t), z], axis=1)
    lo, hi, low_z = (np.full((len(t), 2), np.nan) for _ in range(3))
    ok = reachable.all(axis=1)
    for k, side in enumerate(SIDES):
        leg = robot.legs[side]
        p_ankle, R_foot = leg_fk(np.nan_to_num(q[:, robot.leg_slice(side)]), leg)
        half = 0.5 * np.array(leg.sole_size)
        corners = np.array([leg.p_F_sole_center + [dx, dy, 0.0]
                            for dx in (-half[0], half[0]) for dy in (-half[1], half[1])])
        p_W = p_WT[:, None, :] + p_ankle[:, None, :] + np.einsum("nij,kj->nki", R_foot, corners)
        lo[ok, k] = p_W[ok, :, 0].min(axis=1)
        hi[ok, k] = p_W[ok, :, 0].max(axis=1)
        low_z[ok, k] = p_W[ok, :, 2].min(axis=1)
    return FlightMotion(t, stance, q, reachable, p_WT, lo, hi, low_z, sim, plan.enabled)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, end) index ranges where ``mask`` is True."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    return list(zip(edges[::2], edges[1::2], strict=True))


class StairsReach(Check):
    """Every ankle target of the flight is reachable. Margin: unreachable samples (none)."""

    name, unit = "stairs_reach", "samples"

    def run(self, motion: FlightMotion) -> CheckResult:
        bad = ~motion.reachable.all(axis=1)
        first = float(motion.time[np.argmax(bad)]) if bad.any() else None
        return self.result(not bad.any(), float(bad.sum()), first, None,
                           "first unreachable target" if bad.any() else "every sample",
                           samples=len(bad))

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        if check.feasible:
            return f"all {check.extra['samples']} ankle targets of the flight reachable"
        return (f"{check.worst_margin:.0f} of {check.extra['samples']} ankle targets out of "
                f"reach, the first at {check.worst_time:.3f} s")


class Footholds(Check):
    """A standing sole lies on one tread. Margin (mm): its ends' smallest distance from an
    edge, negative when it straddles one."""

    name, unit = "footholds", "mm"

    def run(self, motion: FlightMotion) -> CheckResult:
        edges = riser_edges(motion.sim.stairs)
        worst, at, where = np.inf, None, ""
        straddling = 0
        for k, side in enumerate(SIDES):
            for start, end in _runs(motion.stance[:, k]):
                i = start + 1 if end - start > 1 else start  # the sole as it lands
                lo, hi = motion.sole_lo[i, k], motion.sole_hi[i, k]
                if not np.isfinite(lo):
                    continue
                inside = (edges > lo) & (edges < hi)
                if inside.any():
                    straddling += 1
                    e = edges[inside][0]
                    margin = -min(e - lo, hi - e)
                else:
                    margin = float(np.min(np.minimum(np.abs(edges - lo), np.abs(edges - hi))))
                if margin < worst:
                    worst, at = margin, float(motion.time[i])
                    where = f"{side} sole [{lo:.3f}, {hi:.3f}] m"
        return self.result(worst >= 0, 1e3 * worst, at, None, where, straddling=straddling)

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        return (f"margin {check.worst_margin:.1f} mm to a riser edge at {check.worst_time:.3f} s "
                f"({check.where}); {check.extra['straddling']} footholds straddle an edge")


class EdgeClearance(Check):
    """Over each riser edge a swinging sole crosses, its lowest point clears the edge's top by
    the required clearance. Margin (mm): the lowest clearance less the requirement."""

    name, unit = "edge_clearance", "mm"

    def __init__(self, clearance: float = DEFAULT_CLEARANCE) -> None:
        self.clearance = clearance

    def run(self, motion: FlightMotion) -> CheckResult:
        stairs = motion.sim.stairs
        worst, at, where, crossings = np.inf, None, "no swing crosses an edge", 0
        first_riser = np.inf
        for k, side in enumerate(SIDES):
            for start, end in _runs(~motion.stance[:, k]):
                sl = slice(max(start - 1, 0), min(end + 1, len(motion.time)))
                lo, hi, z = motion.sole_lo[sl, k], motion.sole_hi[sl, k], motion.sole_z[sl, k]
                if not np.isfinite(lo).all():
                    continue
                for edge, value in edge_clearance(lo, hi, z, stairs).items():
                    crossings += 1
                    if edge == 0:
                        first_riser = min(first_riser, value)
                    if value < worst:
                        worst, at = value, float(motion.time[start])
                        where = f"{side} swing from {at:.3f} s over riser {edge + 1}"
        margin = 1e3 * (worst - self.clearance) if np.isfinite(worst) else None
        return self.result(margin is None or margin >= 0, margin, at, None, where,
                           lowest_clearance_mm=1e3 * worst if np.isfinite(worst) else None,
                           required_mm=1e3 * self.clearance, crossings=crossings,
                           first_riser_clearance_mm=1e3 * first_riser
                           if np.isfinite(first_riser) else None)

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        x = check.extra
        if check.worst_margin is None:
            return "no swing crosses a riser edge"
        first = x["first_riser_clearance_mm"]
        return (f"lowest sole clearance over an edge {x['lowest_clearance_mm']:.1f} mm (needs "
                f"{x['required_mm']:.0f}), {check.where}; over riser 1 "
                + (f"{first:.1f} mm" if first is not None else "never crossed")
                + f"; {x['crossings']} crossings")


class StairsEffort(Check):
    """Joint torques of whole-body inverse dynamics under each joint's SDF effort limit while
    one foot is a riser higher or the trunk rises. Margin in N m."""

    name, unit = "stairs_effort", "N m"

    def run(self, motion: FlightMotion, model: WholeBodyModel, note: str = "") -> CheckResult:
        torque, window = flight_torques(motion, model)
        if not window.any():
            return self.not_evaluated("the motion never has one foot a riser higher")
        limit = model.robot.effort_limit
        slack = limit - np.abs(torque[window])
        i, j = np.unravel_index(int(np.argmin(slack)), slack.shape)
        times = motion.time[window]
        joint = model.robot.joint_names[j]
        peak = np.abs(torque[window]).max(axis=0)
        return self.result(slack[i, j] >= 0, float(slack[i, j]), float(times[i]), None,
                           joint + note, peak=float(abs(torque[window][i, j])),
                           limit=float(limit[j]), worst_joint=joint,
                           peak_per_joint=dict(zip(model.robot.joint_names, peak.tolist(),
                                                   strict=True)))

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        x = check.extra
        return (f"torque margin {check.worst_margin:.3f} N m (|tau| {x['peak']:.3f} of "
                f"{x['limit']:.3f}) at {check.worst_time:.3f} s ({check.where})")


class StairsJointRates(Check):
    """|qdot_ref| over the whole flight stays under each joint's SDF velocity limit (the
    servo's speed), as ``joint_rates`` holds the flat cycle to it. Margin in rad/s."""

    name, unit = "stairs_joint_rates", "rad/s"

    def run(self, motion: FlightMotion, robot: RobotModel) -> CheckResult:
        rates = flight_joint_rates(motion)
        window = motion.reachable.all(axis=1)
        window[:2] = window[-2:] = False  # one-sided differences at the ends
        limit = robot.velocity_limit
        slack = limit - np.abs(rates[window])
        i, j = np.unravel_index(int(np.argmin(slack)), slack.shape)
        joint = robot.joint_names[j]
        peak = np.abs(rates[window]).max(axis=0)
        return self.result(slack[i, j] >= 0, float(slack[i, j]), float(motion.time[window][i]),
                           None, joint, peak=float(abs(rates[window][i, j])),
                           limit=float(limit[j]), worst_joint=joint,
                           samples_over=int((np.abs(rates[window]) > limit).any(axis=1).sum()),
                           peak_per_joint=dict(zip(robot.joint_names, peak.tolist(),
                                                   strict=True)))

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        x = check.extra
        return (f"margin {check.worst_margin:.2f} rad/s (|qdot| {x['peak']:.2f} of "
                f"{x['limit']:.2f}) at {check.worst_time:.3f} s ({check.where}); "
                f"{x['samples_over']} samples over")


def flight_joint_rates(motion: FlightMotion) -> np.ndarray:
    """Joint reference rates (N, 10) of the motion, by central differences (rad/s)."""
    return np.gradient(motion.q, float(motion.time[1] - motion.time[0]), axis=0)


def flight_torques(motion: FlightMotion, model: WholeBodyModel) -> tuple[np.ndarray, np.ndarray]:
    """Joint torques (N, 10) of the motion by Drake's inverse dynamics and the least-torque
    ground wrenches, and the samples (N,) where one standing foot is a riser higher than the
    other or the trunk's height changes."""
    dt = float(motion.time[1] - motion.time[0])
    q, p = motion.q, motion.p_WT
    qdot = flight_joint_rates(motion)
    qddot = np.gradient(qdot, dt, axis=0)
    v = np.gradient(p, dt, axis=0)
    a = np.gradient(v, dt, axis=0)
    posed = evaluate_poses(model, p, v, a, q, qdot, qddot)
    _, torque = contact_wrenches(posed.tau_id, posed.jacobian, motion.stance, model)
    heights = np.stack([ground_height((motion.sole_lo[:, k] + motion.sole_hi[:, k]) / 2,
                                      motion.sim) for k in range(2)], axis=1)
    uneven = np.abs(heights[:, 0] - heights[:, 1]) > 0.5 * motion.sim.stairs.rise
    rising = np.abs(v[:, 2]) > 1e-4
    window = (uneven | rising) & motion.reachable.all(axis=1)
    window[:2] = window[-2:] = False  # one-sided differences at the ends
    return torque, window


def check_stairs(gait: GaitConfig, plan: StairsPlanConfig, sim: SimConfig,
                 model: WholeBodyModel, clearance: float = DEFAULT_CLEARANCE
                 ) -> dict[str, CheckResult]:
    """The five stairs checks of ``gait`` (with ``plan``) on ``sim``'s flight."""
    robot = model.robot
    motion = flight_motion(gait, plan, sim, robot)
    checks = {StairsReach.name: StairsReach().run(motion)}
    if not checks[StairsReach.name].feasible:
        reason = "some ankle targets of the flight are out of reach (see stairs_reach)"
        for cls in (Footholds, EdgeClearance, StairsJointRates, StairsEffort):
            checks[cls.name] = cls.not_evaluated(reason)
        return checks
    checks[Footholds.name] = Footholds().run(motion)
    checks[EdgeClearance.name] = EdgeClearance(clearance).run(motion)
    checks[StairsJointRates.name] = StairsJointRates().run(motion, robot)
    if plan.enabled:
        effort_motion, note = motion, ""
    else:
        effort_motion = flight_motion(gait, with_overrides(plan, enabled=True), sim, robot)
        note = "; on the stairs plan's motion (default settings): the level reference never rises"
        if not effort_motion.reachable.all():
            checks[StairsEffort.name] = StairsEffort.not_evaluated(
                "the stairs plan's motion is out of reach" + note)
            return checks
    checks[StairsEffort.name] = StairsEffort().run(effort_motion, model, note)
    return checks
