"""The sampled gait cycle, posed: joint references, a floating base that keeps the stance feet
still, and what Drake says about each pose (CoM, inverse dynamics, sole Jacobians, ground wrenches).

How the motion is posed: the reference gives the joint angles q_ref(t) and says which feet are
on the ground (``FootPaths.left_swing/right_swing``). Each stance sole is fixed flat on the
ground where it touched down, and the trunk, which stays level because the IK keeps the feet
parallel to it, is placed so that the stance ankle sits at its fixed world point. As the
stance foot moves backward in the trunk frame, the trunk moves forward in the world. The
velocities and accelerations of this posed trajectory (floating base included) are central
differences over the periodic sample grid.

The feasibility checks (``feasibility_checks``) judge what this module computes.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

import numpy as np

from drake_ferl.kinematics import leg_ik
from drake_ferl.robot import SIDES, LegGeometry, RobotModel
from drake_ferl.whole_body import WholeBodyModel, solve_contact_wrenches
from drake_ferl.zmp import cart_table_zmp, center_of_pressure, convex_hull

if TYPE_CHECKING:  # annotations only: the gait's ZMP trunk plan poses the gait with this module
    from drake_ferl.gait import FootPaths, SinusoidalGait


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


def joint_references(paths: FootPaths, robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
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


def periodic_derivatives(x: np.ndarray, dt: float, drift: np.ndarray | float = 0.0
                          ) -> tuple[np.ndarray, np.ndarray]:
    """First and second central differences of samples x (N, ...) of a periodic signal whose
    value grows by ``drift`` every period (x(t + T) = x(t) + drift)."""
    after = np.roll(x, -1, axis=0)
    before = np.roll(x, 1, axis=0)
    after[-1] = x[0] + drift
    before[0] = x[-1] - drift
    return (after - before) / (2 * dt), (after - 2 * x + before) / dt**2


def stance_soles(paths: FootPaths) -> np.ndarray:
    """Which soles are on the ground (N, 2): the feet not swinging; when the flags say both
    swing (a one-sample hand-over with no double support), the lower foot."""
    stance = np.stack([~paths.left_swing, ~paths.right_swing], axis=1)
    none = ~stance.any(axis=1)
    if none.any():
        lower = np.where(paths.left[:, 2] <= paths.right[:, 2], 0, 1)
        stance[none, lower[none]] = True
    return stance


def phase_name(stance_row: np.ndarray) -> str:
    if stance_row.all():
        return "double support"
    return f"{'left' if stance_row[0] else 'right'} single support"


@dataclasses.dataclass(frozen=True)
class PosedSamples:
    """What Drake says about each posed sample."""

    com: np.ndarray  # (N, 3) p_WCcm
    tau_id: np.ndarray  # (N, nv) M vdot + C v - tau_g
    jacobian: np.ndarray  # (N, 2, 6, nv) sole-centre Jacobians, [left, right]
    sole_points: np.ndarray  # (N, 2, k, 3) contact points in the world
    sole_centers: np.ndarray  # (N, 2, 3)
    v: np.ndarray  # (N, nv)
    vdot: np.ndarray  # (N, nv)


def evaluate_poses(model: WholeBodyModel, p_WT, v_WT, a_WT, q, qdot, qddot) -> PosedSamples:
    """Pose the plant at every sample and collect CoM, inverse dynamics and sole Jacobians."""
    n, nv = len(q), model.num_velocities
    k_points = len(model.soles["left"].p_F_points)
    out = PosedSamples(com=np.zeros((n, 3)), tau_id=np.zeros((n, nv)), jacobian=np.zeros((n, 2, 6, nv)),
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


def support_polygon(points: np.ndarray, stance_row: np.ndarray, model: WholeBodyModel,
                     outline: bool) -> np.ndarray:
    """Convex hull (CCW) of the stance soles' contact points, or of their outlines."""
    pts = points[stance_row].reshape(-1, 3)[:, :2]
    if outline:  # the spheres' outer extent: each point pushed out by the radius along x and y
        radius = model.sole_radius
        offsets = np.array([[dx, dy] for dx in (-radius, radius) for dy in (-radius, radius)])
        pts = (pts[:, None, :] + offsets[None]).reshape(-1, 2)
    return convex_hull(pts)


def contact_wrenches(tau_id: np.ndarray, jac: np.ndarray, stance: np.ndarray,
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


def loaded_feet(wrench: np.ndarray) -> np.ndarray:
    """(N, 2) bool: the feet that carry a ground wrench."""
    return np.abs(wrench).sum(axis=-1) > 0


@dataclasses.dataclass(frozen=True)
class PosedCycle:
    """One sampled gait cycle posed on the floating base, with its ground wrenches and ZMPs."""

    p_WT: np.ndarray  # (N, 3) trunk origin in the world
    slip: float  # how far a stance sole would have to slide (m), from trunk_positions
    posed: PosedSamples
    wrench: np.ndarray  # (N, 2, 6) ground wrenches at the sole centres
    torque: np.ndarray  # (N, 10) joint torques
    loaded: np.ndarray  # (N, 2) bool
    zmp: np.ndarray  # (N, 2) multibody ZMP (NaN where the ground would have to pull)
    zmp_cart_table: np.ndarray  # (N, 2)


def pose_cycle(gait: SinusoidalGait, t: np.ndarray, q: np.ndarray, stance: np.ndarray,
               model: WholeBodyModel) -> PosedCycle:
    """Pose ``gait``'s joint references ``q`` at the cycle's sample times ``t`` (uniform over one
    period) and solve the ground wrenches of the motion: what the feasibility pass judges and
    what the ZMP plan's multibody correction measures."""
    period = gait.config.period
    dt = period / len(t)
    t_ext = np.append(t, t[0] + period)
    paths_ext = gait.foot_paths(t_ext)
    p_WT_ext, slip = trunk_positions(paths_ext, stance_soles(paths_ext),
                                     gait.robot.legs["left"].sole_drop)
    p_WT, drift = p_WT_ext[:-1], p_WT_ext[-1] - p_WT_ext[0]
    v_WT, a_WT = periodic_derivatives(p_WT, dt, drift)
    qdot, qddot = periodic_derivatives(q, dt)
    posed = evaluate_poses(model, p_WT, v_WT, a_WT, q, qdot, qddot)
    wrench, torque = contact_wrenches(posed.tau_id, posed.jacobian, stance, model)
    loaded = loaded_feet(wrench)
    # The multibody ZMP: the centre of pressure of the ground wrenches (the same for any split).
    zmp = np.array([center_of_pressure(posed.sole_centers[i, loaded[i]], wrench[i, loaded[i]])[0]
                    for i in range(len(t))])
    _, a_com = periodic_derivatives(posed.com, dt, drift)
    zmp_ct = cart_table_zmp(posed.com, a_com, float(-model.gravity[2]))
    return PosedCycle(p_WT, slip, posed, wrench, torque, loaded, zmp, zmp_ct)
