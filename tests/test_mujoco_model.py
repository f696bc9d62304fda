"""The generated MJCF against Drake's plant of the same SDF: mass, centre of mass, each foot's
pose at the zero pose and at random poses, joint limits, and the servo torque."""

from __future__ import annotations

import mujoco  # the mujoco extra, which scripts/setup.sh installs
import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.tree import RevoluteJoint

from drake_ferl.config import SimConfig
from drake_ferl.mujoco_model import build_plant, mjcf, servo_control, servo_gains
from drake_ferl.robot import SIDES, TRUNK_BODY

TOLERANCE = 1e-9


@pytest.fixture(scope="module")
def engines():
    plant, _, model = build_plant(SimConfig().sdf_path, 0.005)
    mj = mujoco.MjModel.from_xml_string(mjcf())
    return plant, model, mj


def _revolute_joints(plant, model):
    return [j for j in (plant.get_joint(i) for i in plant.GetJointIndices(model))
            if isinstance(j, RevoluteJoint)]


def _set_both(plant, model, mj, data, context, X_WT: RigidTransform, angles: dict[str, float]):
    trunk = plant.GetBodyByName(TRUNK_BODY, model)
    plant.SetFreeBodyPose(context, trunk, X_WT)
    q = X_WT.rotation().ToQuaternion()
    address = mj.jnt_qposadr[mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_JOINT, TRUNK_BODY)]
    data.qpos[address:address + 7] = [*X_WT.translation(), q.w(), q.x(), q.y(), q.z()]
    for name, angle in angles.items():
        plant.GetJointByName(name, model).set_angle(context, angle)
        data.qpos[mj.jnt_qposadr[mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_JOINT, name)]] = angle
    mujoco.mj_kinematics(mj, data)
    mujoco.mj_comPos(mj, data)


def test_the_same_mass_and_joint_limits(engines):
    plant, model, mj = engines
    context = plant.CreateDefaultContext()
    assert abs(mj.body_mass.sum() - plant.CalcTotalMass(context)) < TOLERANCE
    joints = _revolute_joints(plant, model)
    assert len(joints) == mj.nu == 10
    for joint in joints:
        index = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_JOINT, joint.name())
        assert np.allclose(mj.jnt_range[index], [joint.position_lower_limit(),
                                                 joint.position_upper_limit()],
                           atol=TOLERANCE, rtol=0)


def test_centre_of_mass_and_feet_agree_at_the_zero_pose_and_at_random_poses(engines):
    plant, model, mj = engines
    context = plant.CreateDefaultContext()
    data = mujoco.MjData(mj)
    rng = np.random.default_rng(7)
    joints = _revolute_joints(plant, model)
    poses = [(RigidTransform([0.0, 0.0, 0.25]), {j.name(): 0.0 for j in joints})]
    for _ in range(20):
        X = RigidTransform(RollPitchYaw(rng.uniform(-0.5, 0.5, 3)), rng.uniform(-1, 1, 3))
        poses.append((X, {j.name(): rng.uniform(j.position_lower_limit(),
                                                 j.position_upper_limit()) for j in joints}))
    for X_WT, angles in poses:
        _set_both(plant, model, mj, data, context, X_WT, angles)
        com = plant.CalcCenterOfMassPositionInWorld(context, [model])
        assert np.allclose(data.subtree_com[0], com, atol=TOLERANCE, rtol=0)
        for side in SIDES:
            body = plant.GetBodyByName(f"{side}_foot", model)
            X_WF = plant.EvalBodyPoseInWorld(context, body)
            index = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_BODY, body.name())
            assert np.allclose(data.xpos[index], X_WF.translation(), atol=TOLERANCE, rtol=0)
            assert np.allclose(data.xmat[index].reshape(3, 3), X_WF.rotation().matrix(),
                               atol=TOLERANCE, rtol=0)


def test_the_servo_actuator_gives_drakes_pd_torque_with_its_clamp(engines):
    plant, model, mj = engines
    gains = list(servo_gains(plant, model).values())
    data = mujoco.MjData(mj)
    rng = np.random.default_rng(3)
    q, v = rng.uniform(-0.3, 0.3, 10), rng.uniform(-2, 2, 10)
    q_d, v_d = q + rng.uniform(-0.1, 0.1, 10), rng.uniform(-2, 2, 10)
    addresses = [mj.jnt_qposadr[mj.actuator_trnid[i, 0]] for i in range(mj.nu)]
    velocities = [mj.jnt_dofadr[mj.actuator_trnid[i, 0]] for i in range(mj.nu)]
    data.qpos[addresses], data.qvel[velocities] = q, v
    data.ctrl[:] = servo_control(q_d, v_d, gains)
    mujoco.mj_forward(mj, data)
    kp, kd = np.array([g.kp for g in gains]), np.array([g.kd for g in gains])
    effort = np.array([g.effort for g in gains])
    expected = np.clip(kp * (q_d - q) + kd * (v_d - v), -effort, effort)
    assert np.allclose(data.actuator_force, expected, atol=1e-9, rtol=0)
    assert np.all(np.abs(expected) <= effort) and np.any(np.abs(expected) == effort)


def test_cli_writes_the_model_at_sim2sims_step_and_refuses_a_bad_one(tmp_path, capsys):
    """The MJCF written for viewing steps as sim2sim does (5 ms / 100 = 0.05 ms: at 1 ms the
    fast gaits fall in MuJoCo, analysis/sim2sim/step_convergence/), or at --time-step."""
    from drake_ferl import mujoco_model
    from drake_ferl.sim2sim import DEFAULT_SUBSTEPS

    out = tmp_path / "khr3hv.xml"
    assert mujoco_model.main(["--out", str(out)]) == 0
    model = mujoco.MjModel.from_xml_path(str(out))
    assert model.opt.timestep == pytest.approx(SimConfig().time_step / DEFAULT_SUBSTEPS)
    assert model.opt.timestep == pytest.approx(5e-5)
    assert mujoco_model.main(["--out", str(out), "--time-step", "0.001"]) == 0
    assert mujoco.MjModel.from_xml_path(str(out)).opt.timestep == pytest.approx(0.001)
    assert mujoco_model.main(["--out", str(out), "--time-step", "0"]) == 2
    assert "--time-step must be > 0 s, got 0.0" in capsys.readouterr().err
