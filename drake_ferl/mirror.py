"""The robot's left-right mirror: how an observation and an action look in the mirror world.

The KHR-3HV is left-right symmetric and its gait is too: the left leg at phase p does what the
right leg does at p + 1/2, mirrored. Reflecting the world in its x-z plane (y -> -y) maps one
walking state onto another, and a policy that is symmetric maps their actions onto each other
too. A learned policy need not be: ``mirrored`` gives the policy of the mirror world,
``symmetrized`` the mean of the two, which is symmetric by construction.

Under the reflection M = diag(1, -1, 1), with everything in the world frame as Table II has it:

- a joint's angle goes to its partner on the other side, times sign(-M a . a_partner) for its
  axis a (``robot.JOINT_AXES``): roll joints (x axes) change sign, pitch joints (y) keep it;
- the trunk's rotation R goes to M R M, i.e. the quaternion [w, x, y, z] to [w, -x, y, -z];
- its angular velocity, a pseudo-vector, to -M w = [-wx, wy, -wz];
- its translational velocity to M v = [vx, -vy, vz];
- the gait phase [sin, cos] moves half a cycle: [-sin, -cos].

The flat world, gravity and the rewards (speed along world x, heading, tilt) are unchanged by
the reflection, so the map is a symmetry of the whole task at any heading; a walker turned by
yaw psi has a mirror turned by -psi. The policy sees no clock: the mirror of a state at phase p
is a state at p + 1/2, where the mirrored reference is the reference itself. The actions are
joint corrections in SDF order and mirror as the joint angles do.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from drake_ferl.robot import JOINT_AXES, SIDES, RobotModel
from drake_ferl.systems.observer import OBSERVATION_GROUPS, PHASE_FEATURES, observation_size

_REFLECTION = np.diag([1.0, -1.0, 1.0])
# Per-entry signs of the non-joint groups (the quaternion, angular and linear velocity).
_GROUP_SIGNS = {"trunk_quaternion": (1.0, -1.0, 1.0, -1.0),
                "trunk_angular_velocity": (-1.0, 1.0, -1.0),
                "trunk_velocity": (1.0, -1.0, 1.0)}
_PHASE_SIGNS = (-1.0, -1.0)


def _other_side(name: str) -> str:
    side, _, joint = name.partition("_")
    if side not in SIDES:
        raise ValueError(f"joint {name!r} has no side prefix {SIDES}")
    return f"{SIDES[1 - SIDES.index(side)]}_{joint}"


def _joint_sign(name: str) -> float:
    axis = np.array(JOINT_AXES[name.partition("_")[2]], dtype=float)
    mirrored_axis = -_REFLECTION @ axis  # a rotation axis is a pseudo-vector
    return float(np.sign(mirrored_axis @ axis))  # the partner has the same axis


@dataclasses.dataclass(frozen=True)
class SignedPermutation:
    """x -> sign * x[source]: one mirror map on a vector."""

    source: np.ndarray  # (n,) int
    sign: np.ndarray  # (n,) +-1

    def __call__(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x)
        return self.sign * x[..., self.source]

    def is_involution(self) -> bool:
        """Mirroring twice must give back the vector."""
        x = np.arange(1.0, len(self.source) + 1)
        return bool(np.array_equal(self(self(x)), x))


def joint_mirror(robot: RobotModel) -> SignedPermutation:
    """The mirror of a vector of joint values in SDF order (angles, rates, actions)."""
    names = list(robot.joint_names)
    try:
        source = np.array([names.index(_other_side(n)) for n in names])
    except ValueError as error:
        raise ValueError(f"robot joints {names} do not pair left with right: {error}") from None
    return SignedPermutation(source, np.array([_joint_sign(n) for n in names]))


def observation_mirror(robot: RobotModel, include_phase: bool = False) -> SignedPermutation:
    """The mirror of an observation (Table II's 20 entries, then the phase if observed)."""
    joints = joint_mirror(robot)
    sources, signs, start = [], [], 0
    for group, size in OBSERVATION_GROUPS:
        if group == "joint_angles":
            if size != robot.num_joints:
                raise ValueError(f"{size} observed joint angles for {robot.num_joints} joints")
            sources.append(start + joints.source)
            signs.append(joints.sign)
        else:
            sources.append(start + np.arange(size))
            signs.append(np.array(_GROUP_SIGNS[group]))
        start += size
    if include_phase:
        sources.append(start + np.arange(PHASE_FEATURES))
        signs.append(np.array(_PHASE_SIGNS))
    mirror = SignedPermutation(np.concatenate(sources), np.concatenate(signs))
    assert len(mirror.source) == observation_size(include_phase)
    return mirror


PolicyFn = Callable[[np.ndarray], np.ndarray]


def mirrored(act: PolicyFn, robot: RobotModel, include_phase: bool = False) -> PolicyFn:
    """The policy of the mirror world: a -> M_a act(M_o o)."""
    obs_mirror = observation_mirror(robot, include_phase)
    action_mirror = joint_mirror(robot)
    return lambda obs: action_mirror(act(obs_mirror(obs)))


def symmetrized(act: PolicyFn, robot: RobotModel, include_phase: bool = False) -> PolicyFn:
    """The mean of a policy and its mirror: symmetric by construction."""
    mirror = mirrored(act, robot, include_phase)
    return lambda obs: 0.5 * (np.asarray(act(obs)) + np.asarray(mirror(obs)))


MIRROR_MODES = ("none", "mirrored", "symmetrized")


def with_mirror(act: PolicyFn, mode: str, robot: RobotModel,
                include_phase: bool = False) -> PolicyFn:
    """``act`` as trained ("none"), its mirror ("mirrored") or their mean ("symmetrized")."""
    if mode not in MIRROR_MODES:
        raise ValueError(f"mirror mode must be one of {MIRROR_MODES}, got {mode!r}")
    if mode == "none":
        return act
    return (mirrored if mode == "mirrored" else symmetrized)(act, robot, include_phase)
