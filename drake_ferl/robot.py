"""The KHR-3HV's facts as read from its SDF: joint names, limits, spans and leg geometry.

Nothing here is typed twice: the SDF (``sdf/khr3hv.sdf``) is the one source, and this module
reads it through Drake, so the analytic IK, the systems and the tests all see the same robot.
"""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

import numpy as np

from drake_ferl.config import DEFAULT_SDF

SIDES = ("left", "right")
LEG_JOINTS = ("hip_roll", "thigh_pitch", "knee_pitch", "ankle_pitch", "foot_roll")
# Each leg joint's revolute axis in its parent frame, as the paper's IK needs it;
# ``load_robot`` refuses an SDF whose axes differ.
JOINT_AXES = {"hip_roll": (1, 0, 0), "thigh_pitch": (0, 1, 0), "knee_pitch": (0, 1, 0),
              "ankle_pitch": (0, 1, 0), "foot_roll": (1, 0, 0)}
TRUNK_BODY = "trunk"
MODEL_NAME = "khr3hv"


class ModelError(ValueError):
    """The robot model file is missing, malformed or not the robot the code expects."""


@dataclasses.dataclass(frozen=True)
class LegGeometry:
    """One leg's kinematic constants, in the trunk frame T at the zero pose (legs straight).

    The leg is hip roll (x) -> thigh pitch (y) -> knee pitch (y) -> ankle pitch (y) -> foot
    roll (x). The paper's IK needs the three pitch axes in one plane and the two roll axes on
    one line at the zero pose; ``robot.load_robot`` checks both against the SDF.
    """

    side: str
    p_T_hip: np.ndarray  # hip-roll joint origin in T
    hip_to_pitch: np.ndarray  # hip roll -> thigh pitch origin (bracket), in the hip link
    thigh: float  # thigh pitch -> knee distance
    shank: float  # knee -> ankle pitch distance
    pitch_to_roll: np.ndarray  # ankle pitch -> foot roll origin (bracket), in the ankle link
    sole_drop: float  # foot-roll axis height above the sole plane
    p_F_sole_center: np.ndarray  # sole centre in the foot frame
    sole_size: tuple[float, float]  # length (x), width (y) of the sole contact rectangle

    @property
    def reach(self) -> float:
        """Largest hip-pitch to ankle-pitch distance: the two links straight."""
        return self.thigh + self.shank

    @property
    def bracket_drop(self) -> float:
        """Vertical drop of the two roll-to-pitch brackets together (hip and ankle)."""
        return float(-(self.hip_to_pitch[2] + self.pitch_to_roll[2]))

    @property
    def straight_drop(self) -> float:
        """Hip-roll axis to ankle (foot-roll) point distance with the leg straight."""
        return self.reach + self.bracket_drop


@dataclasses.dataclass(frozen=True)
class RobotModel:
    """The robot as the controller sees it; joints are in SDF order (left leg, then right)."""

    sdf_path: Path
    joint_names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    effort_limit: np.ndarray
    velocity_limit: np.ndarray
    legs: dict[str, LegGeometry]
    total_mass: float
    gravity: float  # m/s^2, the magnitude of the plant's gravity field (Drake's default 9.81)
    com_in_trunk: np.ndarray  # (3,) m, the whole robot's centre of mass in T at the zero pose

    @property
    def num_joints(self) -> int:
        return len(self.joint_names)

    def span(self, fraction: float) -> np.ndarray:
        """Per-joint action span S = fraction * (upper - lower)."""
        return fraction * (self.upper - self.lower)

    def leg_slice(self, side: str) -> slice:
        start = SIDES.index(side) * len(LEG_JOINTS)
        return slice(start, start + len(LEG_JOINTS))


def joint_name(side: str, joint: str) -> str:
    return f"{side}_{joint}"


def add_robot(plant, sdf_path: str | Path = DEFAULT_SDF):
    """Parse the KHR-3HV SDF into ``plant``; returns its model instance. Raises ModelError."""
    from pydrake.multibody.parsing import Parser

    path = Path(sdf_path)
    if not path.is_file():
        raise ModelError(f"robot SDF {path} does not exist")
    try:
        (model,) = Parser(plant).AddModels(str(path))
    except Exception as error:  # Drake raises RuntimeError or ValueError subclasses
        raise ModelError(f"robot SDF {path} could not be parsed: {error}") from None
    return model


@functools.lru_cache(maxsize=8)
def load_robot(sdf_path: str | Path = DEFAULT_SDF) -> RobotModel:
    """Read the robot facts from the SDF (cached per path)."""
    from pydrake.geometry import SceneGraph, Sphere
    from pydrake.multibody.plant import MultibodyPlant

    path = Path(sdf_path).resolve()
    plant = MultibodyPlant(time_step=0.0)
    scene_graph = SceneGraph()
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    model = add_robot(plant, path)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    names = tuple(joint_name(s, j) for s in SIDES for j in LEG_JOINTS)
    try:
        joints = [plant.GetJointByName(n, model) for n in names]
        trunk = plant.GetBodyByName(TRUNK_BODY, model)
    except RuntimeError as error:
        raise ModelError(f"robot SDF {path} lacks an expected joint or body: {error}") from None
    actuated = {plant.get_joint_actuator(a).joint().name() for a in plant.GetJointActuatorIndices()}
    missing = [n for n in names if n not in actuated]
    if missing:
        raise ModelError(f"robot SDF {path}: joints without an actuator: {missing}")
    effort = np.array([_actuator_of(plant, j).effort_limit() for j in joints])
    inspector = scene_graph.model_inspector()

    def p_T(frame) -> np.ndarray:
        return plant.CalcRelativeTransform(context, trunk.body_frame(), frame).translation()

    legs = {}
    for side in SIDES:
        j = {name: plant.GetJointByName(joint_name(side, name), model) for name in LEG_JOINTS}
        origin = {name: p_T(jj.frame_on_child()) for name, jj in j.items()}
        foot = j["foot_roll"].child_body()
        spheres = []
        for gid in plant.GetCollisionGeometriesForBody(foot):
            shape = inspector.GetShape(gid)
            if isinstance(shape, Sphere):
                p_F = inspector.GetPoseInFrame(gid).translation()
                spheres.append((p_F, shape.radius()))
        if not spheres:
            raise ModelError(f"robot SDF {path}: {foot.name()} has no sphere contact points")
        pts = np.array([p for p, _ in spheres])
        bottoms = np.array([p[2] - r for p, r in spheres])
        radius = max(r for _, r in spheres)
        hip_to_pitch = origin["thigh_pitch"] - origin["hip_roll"]
        pitch_to_roll = origin["foot_roll"] - origin["ankle_pitch"]
        legs[side] = LegGeometry(
            side=side,
            p_T_hip=origin["hip_roll"],
            hip_to_pitch=hip_to_pitch,
            thigh=float(np.linalg.norm(origin["knee_pitch"] - origin["thigh_pitch"])),
            shank=float(np.linalg.norm(origin["ankle_pitch"] - origin["knee_pitch"])),
            pitch_to_roll=pitch_to_roll,
            sole_drop=float(-bottoms.min()),
            p_F_sole_center=np.array([pts[:, 0].mean(), pts[:, 1].mean(), bottoms.min()]),
            sole_size=(float(np.ptp(pts[:, 0]) + 2 * radius), float(np.ptp(pts[:, 1]) + 2 * radius)),
        )
        _check_leg_structure(path, side, j, origin, hip_to_pitch, pitch_to_roll)
    return RobotModel(
        sdf_path=path,
        joint_names=names,
        lower=np.array([jj.position_lower_limits()[0] for jj in joints]),
        upper=np.array([jj.position_upper_limits()[0] for jj in joints]),
        effort_limit=effort,
        velocity_limit=np.array([jj.velocity_upper_limits()[0] for jj in joints]),
        legs=legs,
        total_mass=float(plant.CalcTotalMass(context, [model])),
        gravity=float(np.linalg.norm(plant.gravity_field().gravity_vector())),
        com_in_trunk=trunk.EvalPoseInWorld(context).inverse().multiply(
            plant.CalcCenterOfMassPositionInWorld(context, [model])),
    )


def _actuator_of(plant, joint):
    for index in plant.GetJointActuatorIndices():
        actuator = plant.get_joint_actuator(index)
        if actuator.joint().index() == joint.index():
            return actuator
    raise ModelError(f"joint {joint.name()} has no actuator")


def _check_leg_structure(path, side, joints, origin, hip_to_pitch, pitch_to_roll) -> None:
    """Fail loudly if the SDF breaks the assumptions of the paper's two-link IK."""
    for name, axis in JOINT_AXES.items():
        if not np.allclose(joints[name].revolute_axis(), axis, atol=1e-9):
            raise ModelError(f"{path}: {side}_{name} axis must be {list(axis)}")
    tol = 1e-9
    checks = {
        "thigh and shank must hang straight down at the zero pose": np.allclose(
            [*(origin["knee_pitch"] - origin["thigh_pitch"])[:2],
             *(origin["ankle_pitch"] - origin["knee_pitch"])[:2]], 0, atol=tol),
        "hip-roll and foot-roll axes must be collinear at the zero pose": np.allclose(
            (hip_to_pitch + pitch_to_roll)[:2], 0, atol=tol),
        "both roll-to-pitch brackets must drop downward": hip_to_pitch[2] < 0
        and pitch_to_roll[2] < 0,
    }
    for message, ok in checks.items():
        if not ok:
            raise ModelError(f"{path} ({side} leg): {message}")
