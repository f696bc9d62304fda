"""The KHR-3HV as a floating-base MultibodyPlant for posing, centre of mass and inverse dynamics.

The feasibility pass (``drake_ferl.feasibility``) poses this plant at every sample of a gait
cycle and asks Drake for the centre of mass, the feet's contact Jacobians and the generalized
forces that the motion needs. The plant is continuous (no time step) and holds the robot
alone: contact is not simulated here, the ground's wrenches are solved for
(``solve_contact_wrenches``). Building it takes a few tens of milliseconds, so callers that
check many gaits build one ``WholeBodyModel`` and reuse it.

Contact geometry is read from the SDF, never typed again: each sole is the set of its
collision spheres, and a sphere touches flat ground at the point straight below its centre
(the centre moved down by the radius, in the foot frame).

Generalized velocities are Drake's: the trunk's floating joint first, as the trunk's angular
velocity w_WT and the velocity v_WTo of its origin, both expressed in the world W; then the
10 leg joints. Spatial forces are [torque; force] expressed in W (Drake's SpatialForce order).
"""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

import numpy as np

from drake_ferl.config import DEFAULT_SDF
from drake_ferl.robot import SIDES, TRUNK_BODY, ModelError, RobotModel, joint_name, load_robot


@dataclasses.dataclass(frozen=True)
class SoleContacts:
    """Where one foot touches flat ground, in its body frame F (from the SDF's spheres)."""

    side: str
    body_name: str
    p_F_points: np.ndarray  # (k, 3) lowest points of the contact spheres
    p_F_center: np.ndarray  # (3,) their centroid: the point the foot's wrench is expressed at
    radius: float  # largest contact-sphere radius (m): how far the sole's outline reaches past the points
    friction: float  # static friction coefficient of the sole's proximity properties


class WholeBodyModel:
    """A posable floating-base plant of the robot with the queries the feasibility pass needs.

    One instance holds one plant and one context; ``set_state`` poses it and the other methods
    read the pose last set. Not thread-safe (the context is shared).
    """

    def __init__(self, robot: RobotModel | None = None) -> None:
        from pydrake.geometry import SceneGraph, Sphere
        from pydrake.multibody.plant import MultibodyPlant
        from pydrake.multibody.tree import MultibodyForces

        from drake_ferl.robot import add_robot

        self.robot = robot if robot is not None else load_robot()
        plant = MultibodyPlant(time_step=0.0)
        scene_graph = SceneGraph()
        plant.RegisterAsSourceForSceneGraph(scene_graph)
        self.model = add_robot(plant, self.robot.sdf_path)
        plant.Finalize()
        self.plant = plant
        self.context = plant.CreateDefaultContext()
        self.trunk = plant.GetBodyByName(TRUNK_BODY, self.model)
        if not self.trunk.is_floating_base_body():
            raise ModelError(f"{self.robot.sdf_path}: the trunk must be a free (floating) body")
        joints = [plant.GetJointByName(n, self.model) for n in self.robot.joint_names]
        self.q_joints = np.array([j.position_start() for j in joints])
        self.v_joints = np.array([j.velocity_start() for j in joints])
        v0 = self.trunk.floating_velocities_start_in_v()
        self.v_base = np.arange(v0, v0 + 6)  # [w_WT; v_WTo]
        self._no_forces = MultibodyForces(plant)  # zero: gravity is subtracted explicitly
        self.mass = float(plant.CalcTotalMass(self.context, [self.model]))
        self.gravity = np.asarray(plant.gravity_field().gravity_vector())
        inspector = scene_graph.model_inspector()
        self.soles: dict[str, SoleContacts] = {}
        self._foot_frames = {}
        for side in SIDES:
            foot = plant.GetJointByName(joint_name(side, "foot_roll"), self.model).child_body()
            points, radii, friction = [], [], []
            for gid in plant.GetCollisionGeometriesForBody(foot):
                shape = inspector.GetShape(gid)
                if isinstance(shape, Sphere):
                    center = inspector.GetPoseInFrame(gid).translation()
                    points.append(center - np.array([0.0, 0.0, shape.radius()]))
                    radii.append(shape.radius())
                    props = inspector.GetProximityProperties(gid)
                    if props is not None and props.HasProperty("material", "coulomb_friction"):
                        friction.append(props.GetProperty("material", "coulomb_friction")
                                        .static_friction())
            if len(points) < 3:
                raise ModelError(f"{self.robot.sdf_path}: {foot.name()} needs at least 3 sphere "
                                 f"contact points for a support polygon, has {len(points)}")
            points = np.array(points)
            if np.ptp(points[:, 2]) > 1e-9:
                raise ModelError(f"{self.robot.sdf_path}: the contact spheres of {foot.name()} "
                                 "do not touch one plane")
            self.soles[side] = SoleContacts(
                side=side, body_name=foot.name(), p_F_points=points,
                p_F_center=points.mean(axis=0), radius=max(radii),
                friction=min(friction) if friction else np.nan)
            self._foot_frames[side] = foot.body_frame()

    @property
    def sole_radius(self) -> float:
        return max(s.radius for s in self.soles.values())

    @property
    def num_velocities(self) -> int:
        return self.plant.num_velocities()

    def set_state(self, p_WT: np.ndarray, q: np.ndarray, v_WT: np.ndarray | None = None,
                  qdot: np.ndarray | None = None) -> None:
        """Pose the plant: a level trunk with its origin at ``p_WT``, leg joints at ``q``
        (SDF order), trunk origin velocity ``v_WT`` and joint rates ``qdot`` (zero if None).

        The trunk stays level because the reference gait keeps each foot parallel to the
        trunk (eqs. 4-5): a flat stance sole then means a level trunk.
        """
        positions = np.zeros(self.plant.num_positions())
        q0 = self.trunk.floating_positions_start()
        positions[q0:q0 + 4] = [1.0, 0.0, 0.0, 0.0]  # quaternion [w, x, y, z] = identity
        positions[q0 + 4:q0 + 7] = p_WT
        positions[self.q_joints] = q
        velocities = np.zeros(self.num_velocities)
        if v_WT is not None:
            velocities[self.v_base[3:]] = v_WT
        if qdot is not None:
            velocities[self.v_joints] = qdot
        self.plant.SetPositions(self.context, self.model, positions)
        self.plant.SetVelocities(self.context, self.model, velocities)

    def generalized_acceleration(self, a_WT: np.ndarray, qddot: np.ndarray) -> np.ndarray:
        """vdot for a level trunk (no angular acceleration) with origin acceleration ``a_WT``."""
        vdot = np.zeros(self.num_velocities)
        vdot[self.v_base[3:]] = a_WT
        vdot[self.v_joints] = qddot
        return vdot

    def com(self) -> np.ndarray:
        """p_WCcm: the whole robot's centre of mass in the world, from Drake."""
        return np.asarray(self.plant.CalcCenterOfMassPositionInWorld(self.context, [self.model]))

    def inverse_dynamics(self, vdot: np.ndarray) -> np.ndarray:
        """Generalized forces M(q) vdot + C(q, v) v - tau_g(q) for the current state.

        Drake's CalcInverseDynamics leaves gravity out unless it is among the applied forces,
        so gravity is subtracted explicitly. The result is what joint torques and contact
        wrenches together must supply: tau = B u + sum_i J_i^T F_i.
        """
        tau = self.plant.CalcInverseDynamics(self.context, vdot, self._no_forces)
        return np.asarray(tau) - np.asarray(self.plant.CalcGravityGeneralizedForces(self.context))

    def sole_jacobian(self, side: str) -> np.ndarray:
        """J (6 x nv) of the foot's spatial velocity at its sole centre, in W: [w; v]."""
        from pydrake.multibody.tree import JacobianWrtVariable

        world = self.plant.world_frame()
        return np.asarray(self.plant.CalcJacobianSpatialVelocity(
            self.context, JacobianWrtVariable.kV, self._foot_frames[side],
            self.soles[side].p_F_center, world, world))

    def sole_points_world(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """(p_W_points (k, 3), p_W_center (3,)) of one sole's contact points in the world."""
        X_WF = self.plant.CalcRelativeTransform(self.context, self.plant.world_frame(),
                                                self._foot_frames[side])
        sole = self.soles[side]
        return X_WF.multiply(sole.p_F_points.T).T, X_WF.multiply(sole.p_F_center)


def solve_contact_wrenches(tau_id: np.ndarray, jacobians: np.ndarray, v_base: np.ndarray,
                           v_joints: np.ndarray, regularization: float = 1e-2
                           ) -> tuple[np.ndarray, np.ndarray]:
    """Contact wrenches and joint torques that realise a motion, for one set of feet in contact.

    ``tau_id`` (N, nv) are the generalized forces the motion needs, ``jacobians`` (N, k, 6, nv)
    the sole Jacobians of the k feet in contact. The floating-base rows of
    ``tau_id = B u + sum_i J_i^T F_i`` have no actuator, so the wrenches F_i must supply them
    exactly; with one foot that fixes F, with two the 12 unknowns are chosen to minimise the
    joint torques |u|^2 (plus ``regularization`` * |F|^2, which picks one solution when an
    internal force makes no torque). Returns (F (N, k, 6) as [torque; force] at each sole
    centre in W, u (N, 10) in SDF joint order).
    """
    n, k = jacobians.shape[:2]
    JT = np.swapaxes(jacobians, -1, -2)  # (N, k, nv, 6)
    G = np.concatenate(list(JT[:, :, v_base, :].transpose(1, 0, 2, 3)), axis=-1)  # (N, 6, 6k)
    A = np.concatenate(list(JT[:, :, v_joints, :].transpose(1, 0, 2, 3)), axis=-1)  # (N, 10, 6k)
    w = tau_id[:, v_base]
    b = tau_id[:, v_joints]
    if k == 1:
        F = np.linalg.solve(G, w[..., None])[..., 0]
    else:
        m = 6 * k
        kkt = np.zeros((n, m + 6, m + 6))
        kkt[:, :m, :m] = np.swapaxes(A, -1, -2) @ A + regularization * np.eye(m)
        kkt[:, :m, m:] = np.swapaxes(G, -1, -2)
        kkt[:, m:, :m] = G
        rhs = np.concatenate([np.einsum("nji,nj->ni", A, b), w], axis=-1)
        F = np.linalg.solve(kkt, rhs[..., None])[..., 0][:, :m]
    u = b - np.einsum("nij,nj->ni", A, F)
    return F.reshape(n, k, 6), u


@functools.lru_cache(maxsize=4)
def whole_body_model(sdf_path: str | Path = DEFAULT_SDF) -> WholeBodyModel:
    """A WholeBodyModel of the SDF at ``sdf_path``, built once per path and reused."""
    return WholeBodyModel(load_robot(Path(sdf_path).resolve()))
