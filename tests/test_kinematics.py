"""The analytic IK against Drake's own forward kinematics of sdf/khr3hv.sdf."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import drake_ankle_pose
from pydrake.math import RotationMatrix

from drake_ferl.kinematics import leg_fk, leg_ik
from drake_ferl.robot import SIDES


def random_reachable_targets(leg, rng, count):
    """Targets sampled in the leg's walking workspace: random foot-parallel poses through the
    FK, keeping those with the ankle below the hip (the domain of the paper's IK)."""
    targets = []
    while len(targets) < count:
        hip = rng.uniform(-0.4, 0.4)
        thigh = rng.uniform(-1.2, 0.5)
        knee = rng.uniform(0.05, 2.4)
        q = np.array([hip, thigh, knee, -thigh - knee, -hip])
        p, _ = leg_fk(q, leg)
        if (p - leg.p_T_hip)[2] < -(leg.bracket_drop + 0.005):
            targets.append(p)
    return np.array(targets)


@pytest.mark.parametrize("side", SIDES)
def test_ik_puts_the_ankle_at_the_target_in_drake(robot, sdf_plant, rng, side):
    leg = robot.legs[side]
    targets = random_reachable_targets(leg, rng, 200)
    q = leg_ik(targets, leg)
    for target, q_leg in zip(targets, q, strict=True):
        X_TF = drake_ankle_pose(sdf_plant, side, q_leg)
        assert np.linalg.norm(X_TF.translation() - target) < 1e-6
        # Foot parallel to the trunk: the rotation angle of R_TF is zero.
        angle = RotationMatrix(X_TF.rotation()).ToAngleAxis().angle()
        assert abs(angle) < 1e-6


@pytest.mark.parametrize("side", SIDES)
def test_ik_targets_on_a_grid_across_the_workspace(robot, sdf_plant, side):
    leg = robot.legs[side]
    hip = leg.p_T_hip
    for dx in np.linspace(-0.04, 0.04, 5):
        for dy in np.linspace(-0.03, 0.03, 5):
            for drop in np.linspace(0.15, 0.185, 4):
                target = hip + np.array([dx, dy, -drop])
                q = leg_ik(target, leg)
                X_TF = drake_ankle_pose(sdf_plant, side, q)
                assert np.linalg.norm(X_TF.translation() - target) < 1e-6


@pytest.mark.parametrize("side", SIDES)
def test_fk_matches_drake_for_arbitrary_joint_angles(robot, sdf_plant, rng, side):
    """The FK also holds when the foot is not parallel to the trunk."""
    leg = robot.legs[side]
    for _ in range(100):
        q = rng.uniform(robot.lower[:5], robot.upper[:5])
        p, R = leg_fk(q, leg)
        X_TF = drake_ankle_pose(sdf_plant, side, q)
        assert np.allclose(p, X_TF.translation(), atol=1e-9)
        assert np.allclose(R, X_TF.rotation().matrix(), atol=1e-9)


def test_zero_pose_is_the_straight_leg(robot):
    leg = robot.legs["left"]
    straight = leg.p_T_hip + np.array([0.0, 0.0, -leg.straight_drop])
    assert np.allclose(leg_ik(straight, leg), 0.0, atol=1e-6)


def test_reach_limits(robot):
    leg = robot.legs["left"]
    # Just inside full extension is solved, with the knee almost straight...
    inside = leg.p_T_hip + np.array([0.0, 0.0, -(leg.straight_drop - 1e-7)])
    assert leg_ik(inside, leg)[2] < 0.01
    # ...just beyond it is refused, naming the target and the reach.
    outside = leg.p_T_hip + np.array([0.0, 0.0, -(leg.straight_drop + 1e-4)])
    with pytest.raises(ValueError, match=r"out of reach.*reach 0\.0000\.\.0\.1300 m"):
        leg_ik(outside, leg)
    # A target far forward at a normal height is also out of reach.
    with pytest.raises(ValueError, match=r"ankle target \[0\.2"):
        leg_ik(leg.p_T_hip + np.array([0.2, 0.0, -0.19]), leg)
    # So is one above the hip.
    with pytest.raises(ValueError, match="out of reach"):
        leg_ik(leg.p_T_hip + np.array([0.0, 0.0, 0.05]), leg)


def test_knee_angle_follows_the_cosine_theorem(robot):
    """Independent check of eq. (3): with the target straight below, the drop fixes the knee."""
    leg = robot.legs["left"]
    chain = 0.10  # hip-pitch to ankle-pitch distance
    target = leg.p_T_hip + np.array([0.0, 0.0, -(chain + leg.bracket_drop)])
    q = leg_ik(target, leg)
    half_knee = np.arccos(chain / 2 / leg.thigh)  # isosceles triangle, thigh == shank
    assert q[2] == pytest.approx(2 * half_knee, abs=1e-9)
    assert q[1] == pytest.approx(-half_knee, abs=1e-9)
    assert q[3] == pytest.approx(-half_knee, abs=1e-9)
