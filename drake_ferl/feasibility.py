"""``python -m drake_ferl.feasibility``: is a reference gait physically feasible for the KHR-3HV?

One gait cycle after the start-up ramp (the part that repeats, ``SinusoidalGait.periodic_from``)
is sampled densely and checked against the robot model in Drake:

- ``reach``: every ankle target is reachable by the paper's IK (``kinematics.leg_ik``).
  Margin: how far (mm) the worst target lies inside the leg's reach.
- ``kinematics``: every joint reference is inside its SDF joint limit. Margin: the smallest
  distance to a limit (rad; degrees too). It fails as well when a target is out of reach,
  since those samples have no joint reference.
- ``joint_rates``: |qdot_ref| stays under each joint's SDF velocity limit. Margin in rad/s.
- ``balance``: the zero-moment point stays inside the support polygon of the feet on the
  ground (the convex hull of both soles in double support). Margin: signed distance to the
  polygon's edge in mm, positive inside.
- ``effort``: the joint torques of whole-body inverse dynamics stay under each joint's SDF
  effort limit. Margin in N m.
- ``contact``: the feet never need to pull on the ground: the normal force of every loaded
  foot stays positive. Margin: the smallest normal force (N).
- ``walks_alone`` (the command line adds it; ``with_walk_check`` in code): the reference played
  alone in the simulator stays up for ``--walk-seconds`` from each of ``--walk-seeds`` seeds
  (``drake_ferl.walk_alone``). The six checks above judge the nominal motion; this one judges
  whether the simulated robot actually follows it without falling. Margin: trunk tilt to the
  fall threshold (rad).

How the motion is posed: the reference gives the joint angles q_ref(t) and says which feet are
on the ground (``FootPaths.left_swing/right_swing``). Each stance sole is fixed flat on the
ground where it touched down, and the trunk, which stays level because the IK keeps the feet
parallel to it, is placed so that the stance ankle sits at its fixed world point. As the
stance foot moves backward in the trunk frame, the trunk moves forward in the world. The
velocities and accelerations of this posed trajectory (floating base included) are central
differences over the periodic sample grid.

Dynamics: Drake's inverse dynamics (gravity included) gives the generalized forces the motion
needs. The trunk's six floating-base rows have no actuator, so the ground's wrenches at the
stance soles must supply them; in double support the split between the feet is the one that
needs the smallest joint torques (``whole_body.solve_contact_wrenches``), among the splits in
which every loaded foot pushes on the ground. The joint torques follow from the leg rows.
The ZMP is the centre of pressure of those ground wrenches (the exact multibody ZMP of the
motion, which does not depend on the split); ``zmp_model="cart_table"`` uses the cart-table
ZMP of Drake's CoM (``CalcCenterOfMassPositionInWorld``) instead. Both are always reported.

Times in the report are seconds into the sampled cycle, which starts at a left touchdown
(the start of the double support with the left foot in front).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time as _time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from drake_ferl.checks import CheckResult, describe, describes, worst_at
from drake_ferl.cli import UsageError, check_output_dir, check_writable, run_main, write_json
from drake_ferl.config import GaitConfig, load_config, to_dict
from drake_ferl.gait import FootPaths, SinusoidalGait
from drake_ferl.kinematics import leg_ik
from drake_ferl.robot import SIDES, LegGeometry, RobotModel, load_robot
from drake_ferl.walk_alone import DEFAULT_SECONDS as WALK_SECONDS
from drake_ferl.walk_alone import DEFAULT_SEEDS as WALK_SEEDS
from drake_ferl.whole_body import WholeBodyModel, solve_contact_wrenches, whole_body_model
from drake_ferl.zmp import cart_table_zmp, center_of_pressure, convex_hull, signed_distance

CHECKS = ("reach", "kinematics", "joint_rates", "balance", "effort", "contact")
ZMP_MODELS = ("multibody", "cart_table")
SUPPORTS = ("contacts", "outline")
DEFAULT_SAMPLES = 400
MIN_SAMPLES = 40


@dataclasses.dataclass(frozen=True)
class CycleTrace:
    """The sampled cycle: what the checks saw, for plots and for the optimiser's diagnostics.

    Arrays have one row per sample; quantities that need every sample to be reachable
    (rates, poses, dynamics) are None when some are not.
    """

    time: np.ndarray  # (N,) s into the cycle
    gait_time: np.ndarray  # (N,) s since the gait started
    stance: np.ndarray  # (N, 2) bool, [left, right] sole on the ground
    q: np.ndarray  # (N, 10) joint references, NaN where a target is unreachable
    reach_margin: np.ndarray  # (N, 2) m, per leg
    qdot: np.ndarray | None = None  # (N, 10) rad/s, the reference's rates
    p_WT: np.ndarray | None = None  # (N, 3) trunk origin in the world
    com: np.ndarray | None = None  # (N, 3) centre of mass in the world
    zmp: np.ndarray | None = None  # (N, 2) multibody ZMP
    zmp_cart_table: np.ndarray | None = None  # (N, 2)
    support: list[np.ndarray] | None = None  # per sample, the support polygon (m, 2) CCW
    balance_margin: np.ndarray | None = None  # (N,) m, of the ZMP model the verdict uses
    torque: np.ndarray | None = None  # (N, 10) N m
    normal_force: np.ndarray | None = None  # (N, 2) N, [left, right]; 0 for an unloaded foot
    wrench: np.ndarray | None = None  # (N, 2, 6) ground wrench [torque; force] at each sole
    # centre, in the world (zero for an unloaded foot)
    sole_centers: np.ndarray | None = None  # (N, 2, 3) the points the wrenches act at
    sole_points: np.ndarray | None = None  # (N, 2, k, 3) contact points of both soles, world
    v: np.ndarray | None = None  # (N, nv) the posed generalized velocities (Drake's order)
    vdot: np.ndarray | None = None  # (N, nv) and accelerations


@dataclasses.dataclass(frozen=True)
class FeasibilityReport:
    """All checks of one gait; ``feasible`` only if every check passes."""

    config: GaitConfig
    checks: dict[str, CheckResult]
    trace: CycleTrace
    samples: int
    cycle_start: float  # s, gait time of the sampled cycle's first sample
    zmp_model: str
    support: str
    seconds: float  # wall-clock time the check took
    robot: RobotModel | None = dataclasses.field(repr=False, default=None)  # the model checked

    @property
    def feasible(self) -> bool:
        return all(c.feasible for c in self.checks.values())

    @property
    def failed(self) -> list[str]:
        return [name for name, c in self.checks.items() if not c.feasible]

    def to_dict(self) -> dict[str, Any]:
        """The JSON form: one key per check, plus the overall verdict and the set-up."""
        data: dict[str, Any] = {"feasible": self.feasible, "failed": self.failed}
        data.update({name: check.to_dict() for name, check in self.checks.items()})
        data.update({
            "gait": to_dict(self.config), "nominal_speed": self.config.nominal_speed,
            "samples": self.samples, "cycle_start": self.cycle_start,
            "period": self.config.period, "zmp_model": self.zmp_model, "support": self.support,
            "seconds": self.seconds,
            "time_origin": "worst_time is seconds into the sampled cycle, which starts at a "
                           "left touchdown (cycle_start is that moment's gait time)",
        })
        return _json_safe(data)

    def summary(self) -> str:
        """The printed report: one line per check and the overall verdict."""
        c = self.config
        lines = [
            f"gait: period {c.period} s, step {c.step_length} m, lift {c.step_height} m, "
            f"sway {c.sway_amplitude} m, crouch {c.stance_height} m, double support "
            f"{c.double_support_ratio} (nominal {c.nominal_speed:.3f} m/s)",
            f"{self.samples} samples over one cycle from t = {self.cycle_start:.3f} s (a left "
            f"touchdown); ZMP model {self.zmp_model}, support polygon of the sole "
            f"{'contact points' if self.support == 'contacts' else 'outlines'}",
        ]
        for name, check in self.checks.items():
            verdict = "PASS" if check.feasible else "FAIL"
            lines.append(f"  {name:<12} {verdict}  {describe(check)}")
        lines.append("overall: " + ("FEASIBLE" if self.feasible
                                    else f"INFEASIBLE ({', '.join(self.failed)})"))
        lines.append(f"({self.seconds:.2f} s)")
        return "\n".join(lines)


def with_walk_check(report: FeasibilityReport, seconds: float = WALK_SECONDS,
                    seeds: Sequence[int] = WALK_SEEDS) -> FeasibilityReport:
    """The report plus the simulated ``walks_alone`` check (drake_ferl.walk_alone)."""
    from drake_ferl.walk_alone import walk_alone_check

    check = walk_alone_check(report.config, seconds, tuple(seeds))
    return dataclasses.replace(report, checks={**report.checks, check.name: check})


def _json_safe(value: Any) -> Any:
    """Plain JSON data: numpy scalars to Python numbers, NaN and infinities to None."""
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


@describes("reach")
def _describe_reach(check: CheckResult) -> str:
    x = check.extra
    text = f"reach margin {check.worst_margin:.1f} mm {worst_at(check)}"
    if x["unreachable_samples"]:
        text += f"; {x['unreachable_samples']} of {x['samples']} ankle targets out of reach"
    return text


@describes("kinematics")
def _describe_kinematics(check: CheckResult) -> str:
    return (f"joint-limit margin {check.worst_margin:.3f} rad "
            f"({check.extra['worst_margin_deg']:.1f} deg) {worst_at(check)}")


@describes("joint_rates")
def _describe_joint_rates(check: CheckResult) -> str:
    x = check.extra
    return (f"margin {check.worst_margin:.2f} rad/s (|qdot| {x['peak']:.2f} of "
            f"{x['limit']:.2f}) {worst_at(check)}")


@describes("balance")
def _describe_balance(check: CheckResult) -> str:
    x = check.extra
    text = (f"ZMP margin {check.worst_margin:.1f} mm {worst_at(check)}; {x['outside_samples']} "
            f"samples outside; {x['other_model'].replace('_', '-')} ZMP "
            f"{x['other_model_worst_margin']:.1f} mm")
    if x["no_zmp_samples"]:
        text += f"; no ZMP at {x['no_zmp_samples']} samples (the ground would have to pull)"
    return text


@describes("effort")
def _describe_effort(check: CheckResult) -> str:
    x = check.extra
    return (f"torque margin {check.worst_margin:.3f} N m (|tau| {x['peak']:.3f} of "
            f"{x['limit']:.3f}) {worst_at(check)}")


@describes("contact")
def _describe_contact(check: CheckResult) -> str:
    x = check.extra
    text = (f"min normal force {check.worst_margin:.2f} N {worst_at(check)}; friction needed "
            f"{x['max_friction_ratio']:.2f} (sole mu {x['sole_friction']:.2f}")
    if x["max_friction_ratio"] > x["sole_friction"]:
        text += f", exceeded at {x['max_friction_ratio_time']:.3f} s: the sole would slip; "
        text += "not part of the verdict"
    return text + ")"


# --- kinematics ------------------------------------------------------------------------------

def reach_margin(p_T_ankle: np.ndarray, leg: LegGeometry) -> np.ndarray:
    """How far (m) each ankle target lies inside the leg's reach; negative when out of reach.

    The same geometry as ``kinematics.leg_ik``: the hip-pitch to ankle-pitch distance d must be
    within [|thigh - shank|, thigh + shank] and the ankle below the hip by more than the two
    brackets' drop. The margin is the smallest of those slacks.
    """
    v = np.asarray(p_T_ankle, dtype=float) - leg.p_T_hip
    r = np.hypot(v[..., 1], v[..., 2])
    w_z = -r + leg.bracket_drop
    d = np.hypot(v[..., 0], w_z)
    slack = np.stack([leg.reach - d, d - abs(leg.thigh - leg.shank), -w_z, -v[..., 2]], axis=-1)
    return slack.min(axis=-1)


def _joint_references(paths: FootPaths, robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """q_ref (N, 10), NaN where the IK refuses a target, and the reachable mask (N, 2)."""
    n = len(paths.time)
    q = np.full((n, robot.num_joints), np.nan)
    ok = np.ones((n, 2), dtype=bool)
    for k, side in enumerate(SIDES):
        targets, leg, cols = getattr(paths, side), robot.legs[side], robot.leg_slice(side)
        try:
            q[:, cols] = leg_ik(targets, leg)
        except ValueError:  # the IK is the authority: ask it target by target
            for i in range(n):
                try:
                    q[i, cols] = leg_ik(targets[i], leg)
                except ValueError:
                    ok[i, k] = False
    return q, ok


# --- posing ----------------------------------------------------------------------------------

def trunk_positions(paths: FootPaths, stance: np.ndarray, sole_drop: float) -> tuple[np.ndarray, float]:
    """World positions p_WT (N, 3) of a level trunk that keep every stance ankle still.

    ``paths`` give the ankle points in the trunk frame, ``stance`` (N, 2) which feet are on
    the ground. A foot's world point is fixed when it touches down; the trunk follows the feet
    that stay on the ground from one sample to the next (their mean in double support).
    The first sample puts the trunk above the world origin with the stance soles on z = 0
    (``sole_drop`` is the ankle point's height above the sole). Returns the positions and the
    largest disagreement (m) between two stance feet about where the trunk is: the gait's
    slip, zero when both stance feet move together in the trunk frame.
    """
    feet = np.stack([paths.left, paths.right], axis=1)  # (N, 2, 3)
    n = len(feet)
    p_WT = np.zeros((n, 3))
    first = np.flatnonzero(stance[0])
    p_WT[0, 2] = sole_drop - feet[0, first, 2].mean()
    anchor = p_WT[0] + feet[0]  # world ankle points (valid for stance feet)
    anchor[:, 2] = sole_drop
    slip = 0.0
    for i in range(1, n):
        staying = np.flatnonzero(stance[i] & stance[i - 1])
        if len(staying):
            estimates = anchor[staying] - feet[i, staying]
            p_WT[i] = estimates.mean(axis=0)
            slip = max(slip, float(np.ptp(estimates, axis=0).max()))
        else:  # a hand-over in one sample: keep the trunk's last velocity
            p_WT[i] = p_WT[i - 1] + (p_WT[i - 1] - p_WT[i - 2] if i >= 2 else 0.0)
        for k in np.flatnonzero(stance[i] & ~stance[i - 1]):
            anchor[k] = p_WT[i] + feet[i, k]
            anchor[k, 2] = sole_drop
    return p_WT, slip


def _periodic_derivatives(x: np.ndarray, dt: float, drift: np.ndarray | float = 0.0
                          ) -> tuple[np.ndarray, np.ndarray]:
    """First and second central differences of samples x (N, ...) of a periodic signal whose
    value grows by ``drift`` every period (x(t + T) = x(t) + drift)."""
    after = np.roll(x, -1, axis=0)
    before = np.roll(x, 1, axis=0)
    after[-1] = x[0] + drift
    before[0] = x[-1] - drift
    return (after - before) / (2 * dt), (after - 2 * x + before) / dt**2


def _stance(paths: FootPaths) -> np.ndarray:
    """Which soles are on the ground (N, 2): the feet not swinging; when the flags say both
    swing (a one-sample hand-over with no double support), the lower foot."""
    stance = np.stack([~paths.left_swing, ~paths.right_swing], axis=1)
    none = ~stance.any(axis=1)
    if none.any():
        lower = np.where(paths.left[:, 2] <= paths.right[:, 2], 0, 1)
        stance[none, lower[none]] = True
    return stance


def _phase_name(stance_row: np.ndarray) -> str:
    if stance_row.all():
        return "double support"
    return f"{'left' if stance_row[0] else 'right'} single support"


# --- the checks ------------------------------------------------------------------------------

def check_gait(config: GaitConfig, robot: RobotModel | None = None, samples: int = DEFAULT_SAMPLES,
               *, model: WholeBodyModel | None = None, zmp_model: str = "multibody",
               support: str = "contacts") -> FeasibilityReport:
    """Check one gait against the robot; see the module docstring for what each check means.

    ``model`` (a WholeBodyModel) is built once per SDF and cached when not given; pass one to
    reuse it explicitly. ``support="contacts"`` makes the support polygon of the points where
    the contact spheres touch the ground, ``"outline"`` of the soles' outer outline (the
    spheres' extent, 3 mm larger on every side). Unreachable targets make ``reach`` and
    ``kinematics`` fail and leave the checks that need the whole cycle not evaluated (and
    failed). Bad arguments raise ValueError.
    """
    start = _time.perf_counter()
    if zmp_model not in ZMP_MODELS:
        raise ValueError(f"zmp_model must be one of {ZMP_MODELS}, got {zmp_model!r}")
    if support not in SUPPORTS:
        raise ValueError(f"support must be one of {SUPPORTS}, got {support!r}")
    if samples < MIN_SAMPLES:
        raise ValueError(f"samples must be >= {MIN_SAMPLES} per cycle, got {samples}")
    if model is None:
        model = whole_body_model(robot.sdf_path if robot is not None else load_robot().sdf_path)
    robot = robot if robot is not None else model.robot
    gait = SinusoidalGait(config, robot, validate=False)
    period = config.period
    t = gait.sample_cycle(samples)
    t0, dt = float(t[0]), period / samples
    paths = gait.foot_paths(t)
    stance = _stance(paths)
    cycle_time = t - t0

    def where(i: int, extra: str = "") -> tuple[float, float, str]:
        label = _phase_name(stance[i]) + (f", {extra}" if extra else "")
        return float(cycle_time[i]), float(cycle_time[i] / period), label

    q, reachable = _joint_references(paths, robot)
    margins = np.stack([reach_margin(paths.left, robot.legs["left"]),
                        reach_margin(paths.right, robot.legs["right"])], axis=1)
    trace_base = dict(time=cycle_time, gait_time=t, stance=stance, q=q, reach_margin=margins)
    checks: dict[str, CheckResult] = {"reach": _reach(margins, reachable, where, samples),
                                      "kinematics": _joint_limits(q, reachable, robot, where)}
    qdot_ref, reason = None, "some ankle targets are out of reach (see reach)"
    if reachable.all():
        try:  # the rates' central differences step 10 us either side of each sample
            _, qdot_ref = gait.reference_and_rates(t)
        except ValueError:
            reason = "the gait sits on the edge of reach: just beside a sample it is unreachable"
            checks["reach"] = dataclasses.replace(checks["reach"], feasible=False)
    if qdot_ref is None:
        for name in CHECKS[2:]:
            checks[name] = CheckResult(name, False, None, _UNITS[name], None, None, reason,
                                       evaluated=False)
        return FeasibilityReport(config, checks, CycleTrace(**trace_base), samples, t0, zmp_model,
                                 support, _time.perf_counter() - start, robot)

    checks["joint_rates"] = _joint_rates(qdot_ref, robot, where)

    # Pose the floating-base trajectory and differentiate it over the periodic grid.
    leg = robot.legs["left"]
    t_ext = np.append(t, t0 + period)
    paths_ext = gait.foot_paths(t_ext)
    p_WT_ext, slip = trunk_positions(paths_ext, _stance(paths_ext), leg.sole_drop)
    p_WT, drift = p_WT_ext[:-1], p_WT_ext[-1] - p_WT_ext[0]
    v_WT, a_WT = _periodic_derivatives(p_WT, dt, drift)
    qdot, qddot = _periodic_derivatives(q, dt)

    posed = _evaluate_poses(model, p_WT, v_WT, a_WT, q, qdot, qddot)
    wrench, torque = _contact_wrenches(posed.tau_id, posed.jacobian, stance, model)
    normal = wrench[:, :, 5]
    loaded = np.abs(wrench).sum(axis=-1) > 0
    points, centers = posed.sole_points, posed.sole_centers

    # The multibody ZMP: the centre of pressure of the ground wrenches (the same for any split).
    zmp = np.array([center_of_pressure(centers[i, loaded[i]], wrench[i, loaded[i]])[0]
                    for i in range(samples)])
    _, a_com = _periodic_derivatives(posed.com, dt, drift)
    zmp_ct = cart_table_zmp(posed.com, a_com, float(-model.gravity[2]))
    outline = support == "outline"
    polygons = [_support_polygon(points[i], stance[i], model, outline) for i in range(samples)]
    # NaN where there is no ZMP: the ground would have to pull the robot down.
    margin_mb = np.array([signed_distance(zmp[i], polygons[i]) if np.isfinite(zmp[i]).all()
                          else np.nan for i in range(samples)])
    margin_ct = np.array([signed_distance(zmp_ct[i], polygons[i]) for i in range(samples)])
    used, other = (margin_mb, margin_ct) if zmp_model == "multibody" else (margin_ct, margin_mb)
    sole_height = float(np.abs(points[:, :, :, 2][stance]).max())
    checks["balance"] = _balance(used, other, zmp_model, slip, sole_height, where)
    checks["effort"] = _effort(torque, robot, where)
    checks["contact"] = _contact(wrench, normal, loaded, stance, model, where)

    trace = CycleTrace(**trace_base, qdot=qdot_ref, p_WT=p_WT, com=posed.com, zmp=zmp,
                       zmp_cart_table=zmp_ct, support=polygons, balance_margin=used,
                       torque=torque, normal_force=np.where(loaded, normal, 0.0), wrench=wrench,
                       sole_centers=centers, sole_points=points, v=posed.v, vdot=posed.vdot)
    return FeasibilityReport(config, checks, trace, samples, t0, zmp_model, support,
                             _time.perf_counter() - start, robot)


@dataclasses.dataclass(frozen=True)
class _Poses:
    """What Drake says about each posed sample."""

    com: np.ndarray  # (N, 3) p_WCcm
    tau_id: np.ndarray  # (N, nv) M vdot + C v - tau_g
    jacobian: np.ndarray  # (N, 2, 6, nv) sole-centre Jacobians, [left, right]
    sole_points: np.ndarray  # (N, 2, k, 3) contact points in the world
    sole_centers: np.ndarray  # (N, 2, 3)
    v: np.ndarray  # (N, nv)
    vdot: np.ndarray  # (N, nv)


def _evaluate_poses(model: WholeBodyModel, p_WT, v_WT, a_WT, q, qdot, qddot) -> _Poses:
    """Pose the plant at every sample and collect CoM, inverse dynamics and sole Jacobians."""
    n, nv = len(q), model.num_velocities
    k_points = len(model.soles["left"].p_F_points)
    out = _Poses(com=np.zeros((n, 3)), tau_id=np.zeros((n, nv)), jacobian=np.zeros((n, 2, 6, nv)),
                 sole_points=np.zeros((n, 2, k_points, 3)), sole_centers=np.zeros((n, 2, 3)),
                 v=np.zeros((n, nv)), vdot=np.zeros((n, nv)))
    for i in range(n):
        model.set_state(p_WT[i], q[i], v_WT[i], qdot[i])
        out.com[i] = model.com()
        out.v[i] = model.plant.GetVelocities(model.context)
        out.vdot[i] = model.generalized_acceleration(a_WT[i], qddot[i])
        out.tau_id[i] = model.inverse_dynamics(out.vdot[i])
        for k, side in enumerate(SIDES):
            out.jacobian[i, k] = model.sole_jacobian(side)
            out.sole_points[i, k], out.sole_centers[i, k] = model.sole_points_world(side)
    return out


_UNITS = {"reach": "mm", "kinematics": "rad", "joint_rates": "rad/s", "balance": "mm", "effort": "N m",
          "contact": "N"}


def _support_polygon(points: np.ndarray, stance_row: np.ndarray, model: WholeBodyModel,
                     outline: bool) -> np.ndarray:
    """Convex hull (CCW) of the stance soles' contact points, or of their outlines."""
    pts = points[stance_row].reshape(-1, 3)[:, :2]
    if outline:  # the spheres' outer extent: each point pushed out by the radius along x and y
        radius = model.sole_radius
        offsets = np.array([[dx, dy] for dx in (-radius, radius) for dy in (-radius, radius)])
        pts = (pts[:, None, :] + offsets[None]).reshape(-1, 2)
    return convex_hull(pts)


def _contact_wrenches(tau_id: np.ndarray, jac: np.ndarray, stance: np.ndarray,
                      model: WholeBodyModel) -> tuple[np.ndarray, np.ndarray]:
    """Ground wrenches (N, 2, 6) at both sole centres (zero for an unloaded foot) and joint
    torques (N, 10). In double support the least-torque split is used when both feet push;
    otherwise the one-foot solution with the smaller torques whose foot pushes (or, if none
    does, the one whose normal force is the least negative)."""
    n = len(tau_id)
    wrench = np.zeros((n, 2, 6))
    torque = np.zeros((n, len(model.v_joints)))
    args = (model.v_base, model.v_joints)
    single = {}
    for k in range(2):
        F, u = solve_contact_wrenches(tau_id, jac[:, k:k + 1], *args)
        single[k] = (F[:, 0], u)
        rows = stance[:, k] & ~stance[:, 1 - k]
        wrench[rows, k], torque[rows] = F[rows, 0], u[rows]
    both = stance.all(axis=1)
    if both.any():
        F, u = solve_contact_wrenches(tau_id[both], jac[both], *args)
        idx = np.flatnonzero(both)
        for j, i in enumerate(idx):
            if (F[j, :, 5] > 0).all():
                wrench[i], torque[i] = F[j], u[j]
                continue
            options = [(k, single[k][0][i], single[k][1][i]) for k in range(2)]
            pushing = [o for o in options if o[1][5] > 0]
            if pushing:
                k, Fk, uk = min(pushing, key=lambda o: float(o[2] @ o[2]))
            else:
                k, Fk, uk = max(options, key=lambda o: float(o[1][5]))
            wrench[i, k], torque[i] = Fk, uk
    return wrench, torque


def _reach(margins, reachable, where, samples) -> CheckResult:
    flat = margins.min(axis=1)
    i = int(np.argmin(flat))
    leg = SIDES[int(np.argmin(margins[i]))]
    unreachable = int((~reachable.all(axis=1)).sum())
    return CheckResult("reach", unreachable == 0, float(1e3 * flat[i]), "mm", *where(i, f"{leg} leg"),
                       extra={"unreachable_samples": unreachable, "samples": samples,
                              "worst_leg": leg})


def _joint_limits(q, reachable, robot, where) -> CheckResult:
    ok = reachable.all(axis=1)
    unreachable = int((~ok).sum())
    if not ok.any():
        return CheckResult("kinematics", False, None, "rad", None, None,
                           "no ankle target of the cycle is reachable (see reach)", evaluated=False,
                           extra={"unreachable_samples": unreachable})
    slack = np.where(ok[:, None], np.minimum(q - robot.lower, robot.upper - q), np.inf)
    i, j = np.unravel_index(int(np.argmin(slack)), slack.shape)
    worst = float(slack[i, j])
    label = robot.joint_names[j] + (f"; {unreachable} unreachable samples left out (see reach)"
                                    if unreachable else "")
    return CheckResult("kinematics", bool(unreachable == 0 and worst >= 0), worst, "rad",
                       *where(i, label), extra={"worst_margin_deg": float(np.degrees(worst)),
                                                "worst_joint": robot.joint_names[j],
                                                "unreachable_samples": unreachable})


def _joint_rates(qdot, robot, where) -> CheckResult:
    slack = robot.velocity_limit - np.abs(qdot)
    i, j = np.unravel_index(int(np.argmin(slack)), slack.shape)
    worst = float(slack[i, j])
    return CheckResult("joint_rates", worst >= 0, worst, "rad/s", *where(i, robot.joint_names[j]),
                       extra={"peak": float(abs(qdot[i, j])),
                              "limit": float(robot.velocity_limit[j]),
                              "worst_joint": robot.joint_names[j]})


def _balance(used, other, zmp_model, slip, sole_height, where) -> CheckResult:
    no_zmp = int(np.isnan(used).sum())
    extra = {
        "outside_samples": int((used < 0).sum()),
        "no_zmp_samples": no_zmp,  # the total normal force would be <= 0: no ZMP exists
        "zmp_model": zmp_model,
        "other_model": ZMP_MODELS[1 - ZMP_MODELS.index(zmp_model)],
        "other_model_worst_margin": _nan_min(1e3 * other),
        "stance_slip_mm": 1e3 * slip,
        "stance_sole_height_mm": 1e3 * sole_height,
    }
    if no_zmp == len(used):
        return CheckResult("balance", False, None, "mm", None, None,
                           "the ground would have to pull the robot at every sample",
                           evaluated=False, extra=extra)
    i = int(np.nanargmin(used))
    worst_mm = float(1e3 * used[i])
    return CheckResult("balance", bool(worst_mm >= 0 and no_zmp == 0), worst_mm, "mm", *where(i),
                       extra=extra)


def _nan_min(x: np.ndarray) -> float | None:
    finite = x[np.isfinite(x)]
    return float(finite.min()) if len(finite) else None


def _effort(torque, robot, where) -> CheckResult:
    slack = robot.effort_limit - np.abs(torque)
    i, j = np.unravel_index(int(np.argmin(slack)), slack.shape)
    worst = float(slack[i, j])
    return CheckResult("effort", worst >= 0, worst, "N m", *where(i, robot.joint_names[j]),
                       extra={"peak": float(abs(torque[i, j])), "limit": float(robot.effort_limit[j]),
                              "worst_joint": robot.joint_names[j],
                              "peak_per_joint": {n: float(np.abs(torque[:, k]).max())
                                                 for k, n in enumerate(robot.joint_names)}})


def _contact(wrench, normal, loaded, stance, model, where) -> CheckResult:
    # Every loaded foot must push; a sample where no split lets every loaded foot push shows
    # its (negative) normal force.
    per_sample = np.where(loaded, normal, np.inf).min(axis=1)
    i = int(np.argmin(per_sample))
    k = int(np.argmin(np.where(loaded[i], normal[i], np.inf)))
    worst = float(per_sample[i])
    tangential = np.hypot(wrench[:, :, 3], wrench[:, :, 4])
    ratio = np.where(loaded & (normal > 0), tangential / np.where(normal > 0, normal, 1.0), 0.0)
    i_r = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    total = np.where(loaded, normal, 0.0).sum(axis=1)
    return CheckResult("contact", worst > 0, worst, "N", *where(i, f"{SIDES[k]} foot"), extra={
        "max_friction_ratio": float(ratio[i_r]),
        "max_friction_ratio_time": where(int(i_r[0]))[0],
        "sole_friction": float(min(s.friction for s in model.soles.values())),
        "total_normal_force_range": [float(total.min()), float(total.max())],
        "weight": float(model.mass * -model.gravity[2]),
        "double_support_one_foot_samples": int((stance.all(axis=1) & ~loaded.all(axis=1)).sum()),
    })




def _main(args: argparse.Namespace) -> int:
    # outputs first: a verdict printed and then a traceback would read as "not feasible"
    if args.json:
        check_writable(args.json)
    if args.plots:
        check_output_dir(args.plots)
    if args.samples < MIN_SAMPLES:
        raise UsageError(f"--samples must be >= {MIN_SAMPLES}, got {args.samples}")
    config = load_config(GaitConfig, args.gait) if args.gait else GaitConfig()
    robot = load_robot(args.sdf) if args.sdf else load_robot()
    if args.walk_seconds < 0 or args.walk_seeds < 1:
        raise UsageError(f"--walk-seconds must be >= 0 and --walk-seeds >= 1, got "
                         f"{args.walk_seconds} and {args.walk_seeds}")
    report = check_gait(config, robot, args.samples, model=whole_body_model(robot.sdf_path),
                        zmp_model=args.zmp.replace("-", "_"), support=args.support)
    if args.walk_seconds > 0:
        report = with_walk_check(report, args.walk_seconds, range(args.walk_seeds))
    print(report.summary())
    if args.json:
        data = report.to_dict()
        data["gait_file"] = str(args.gait) if args.gait else None
        write_json(args.json, data)
        print(f"wrote {args.json}")
    if args.plots:
        from drake_ferl.feasibility_plots import plot_report  # matplotlib: only when asked

        for path in plot_report(report, args.plots):
            print(f"wrote {path}")
    return 0 if report.feasible else 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m drake_ferl.feasibility",
        description="Check a reference gait's kinematics, joint rates, balance (ZMP), joint "
                    "torques and contact forces over one cycle. Exit status 0 when feasible, "
                    "1 when not, 2 on bad input.")
    parser.add_argument("--gait", type=Path, metavar="FILE.yaml",
                        help="gait parameters (any GaitConfig fields; default: the defaults)")
    parser.add_argument("--samples", type=int, default=DEFAULT_SAMPLES,
                        help=f"samples per cycle (default {DEFAULT_SAMPLES})")
    parser.add_argument("--zmp", choices=("multibody", "cart-table"), default="multibody",
                        help="ZMP model of the balance verdict (both are reported)")
    parser.add_argument("--support", choices=SUPPORTS, default="contacts",
                        help="support polygon of the soles' contact points or their outline")
    parser.add_argument("--json", type=Path, metavar="FILE", help="write the report as JSON")
    parser.add_argument("--plots", type=Path, metavar="DIR",
                        help="write zmp.png, torque.png and kinematics.png here")
    parser.add_argument("--sdf", type=Path, help="robot model (default: sdf/khr3hv.sdf)")
    parser.add_argument("--walk-seconds", type=float, default=WALK_SECONDS,
                        help="the walks_alone check: simulate the reference alone (w = 0) this "
                             f"long from each seed (default {WALK_SECONDS:g}; 0 skips it)")
    parser.add_argument("--walk-seeds", type=int, default=len(WALK_SEEDS),
                        help=f"rollouts of the walks_alone check, seeds 0..N-1 of the initial "
                             f"joint noise (default {len(WALK_SEEDS)})")
    return run_main(_main, parser, argv)


if __name__ == "__main__":
    sys.exit(main())
