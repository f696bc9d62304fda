"""The left-right mirror (mirror.py) against Drake's kinematics, and the symmetric policy
(symmetric_policy.py): symmetric by construction, trained, saved, reloaded and exported alike."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from drake_ferl import train
from drake_ferl.mirror import (
    joint_mirror,
    mirrored,
    observation_mirror,
    symmetrized,
    with_mirror,
)
from drake_ferl.robot import JOINT_AXES, LEG_JOINTS, SIDES, TRUNK_BODY, joint_name

M = np.diag([1.0, -1.0, 1.0])
SMALL = {"ppo": {"buffer_size": 64, "batch_size": 32, "hidden_units": 32, "n_epochs": 2},
         "checkpoint_every": 64}


def _random_state(plant, model, rng):
    """A full plant state [q; v] with random joints, trunk pose and velocities."""
    from pydrake.common.eigen_geometry import Quaternion
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.multibody.math import SpatialVelocity

    context = plant.CreateDefaultContext()
    trunk = plant.GetBodyByName(TRUNK_BODY, model)
    for name in (joint_name(s, j) for s in SIDES for j in LEG_JOINTS):
        joint = plant.GetJointByName(name, model)
        joint.set_angle(context, rng.uniform(-0.5, 0.5) + (0.8 if "knee" in name else 0.0))
        joint.set_angular_rate(context, rng.normal())
    q = rng.normal(size=4)
    pose = RigidTransform(RotationMatrix(Quaternion(q / np.linalg.norm(q))), rng.normal(size=3))
    plant.SetFreeBodyPose(context, trunk, pose)
    plant.SetFreeBodySpatialVelocity(context, trunk, SpatialVelocity(rng.normal(size=3),
                                                                     rng.normal(size=3)))
    return context


def _physical_mirror(plant, model, context, robot):
    """The reflected robot, built from physics: R -> M R M, p -> M p, w -> -M w, v -> M v,
    and each joint's angle and rate from its partner with the sign of its axis."""
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.multibody.math import SpatialVelocity

    trunk = plant.GetBodyByName(TRUNK_BODY, model)
    pose = plant.EvalBodyPoseInWorld(context, trunk)
    velocity = plant.EvalBodySpatialVelocityInWorld(context, trunk)
    out = plant.CreateDefaultContext()
    for side in SIDES:
        other = SIDES[1 - SIDES.index(side)]
        for j in LEG_JOINTS:
            axis = np.array(JOINT_AXES[j], float)
            sign = (-M @ axis) @ axis
            source = plant.GetJointByName(joint_name(other, j), model)
            target = plant.GetJointByName(joint_name(side, j), model)
            target.set_angle(out, sign * source.get_angle(context))
            target.set_angular_rate(out, sign * source.get_angular_rate(context))
    plant.SetFreeBodyPose(out, trunk, RigidTransform(
        RotationMatrix(M @ pose.rotation().matrix() @ M), M @ pose.translation()))
    plant.SetFreeBodySpatialVelocity(out, trunk, SpatialVelocity(
        -M @ velocity.rotational(), M @ velocity.translational()))
    return out


def test_mirrored_joints_and_trunk_reflect_the_feet_in_drakes_kinematics(sdf_plant, robot):
    """The mirror of a state, built by the axis rule, puts the right foot where the left one
    was reflected, moving as it moved reflected: Drake's kinematics of the SDF is the truth.
    And the observation of that state is the observation map applied to the first's."""
    from drake_ferl.systems.observer import ObservationSystem

    plant, model = sdf_plant
    observer = ObservationSystem(plant, model, robot.joint_names)
    obs_mirror = observation_mirror(robot)
    rng = np.random.default_rng(3)
    for _ in range(5):
        context = _random_state(plant, model, rng)
        reflected = _physical_mirror(plant, model, context, robot)
        for side in SIDES:
            other = SIDES[1 - SIDES.index(side)]
            foot = plant.GetBodyByName(
                plant.GetJointByName(joint_name(side, "foot_roll"), model).child_body().name(),
                model)
            partner = plant.GetBodyByName(
                plant.GetJointByName(joint_name(other, "foot_roll"), model).child_body().name(),
                model)
            p, p_m = (plant.EvalBodyPoseInWorld(c, b).translation()
                      for c, b in ((context, foot), (reflected, partner)))
            v, v_m = (plant.EvalBodySpatialVelocityInWorld(c, b)
                      for c, b in ((context, foot), (reflected, partner)))
            np.testing.assert_allclose(p_m, M @ p, atol=1e-9)
            np.testing.assert_allclose(v_m.translational(), M @ v.translational(), atol=1e-9)
            np.testing.assert_allclose(v_m.rotational(), -M @ v.rotational(), atol=1e-9)
        obs = observer.observe(plant.GetPositionsAndVelocities(context))
        obs_m = observer.observe(plant.GetPositionsAndVelocities(reflected))
        np.testing.assert_allclose(obs_m, obs_mirror(obs), atol=1e-12)


def test_the_maps_undo_themselves_and_swap_the_legs(robot):
    joints = joint_mirror(robot)
    assert joints.is_involution() and observation_mirror(robot, True).is_involution()
    names = robot.joint_names
    assert [names[i] for i in joints.source[:5]] == [joint_name("right", j) for j in LEG_JOINTS]
    assert list(joints.sign[:5]) == [-1, 1, 1, 1, -1]  # the rolls change sign, the pitches not
    phase = observation_mirror(robot, True)(np.r_[np.zeros(20), 0.6, 0.8])[20:]
    np.testing.assert_allclose(phase, [-0.6, -0.8])  # half a cycle on


def test_mirror_modes(robot):
    rng = np.random.default_rng(0)
    weights = rng.normal(size=(10, 20))

    def act(obs):
        return np.tanh(weights @ obs)

    obs = rng.normal(size=20)
    back = mirrored(mirrored(act, robot), robot)
    np.testing.assert_allclose(back(obs), act(obs))
    both = symmetrized(act, robot)
    np.testing.assert_allclose(both(obs), 0.5 * (act(obs) + mirrored(act, robot)(obs)))
    np.testing.assert_allclose(joint_mirror(robot)(both(obs)),
                               both(observation_mirror(robot)(obs)), atol=1e-12)
    assert with_mirror(act, "none", robot) is act
    with pytest.raises(ValueError, match="'sideways'"):
        with_mirror(act, "sideways", robot)


def test_symmetric_policy_is_symmetric_in_its_actions_values_and_spread(robot):
    import torch
    from helpers import BoxEnv

    from drake_ferl.symmetric_policy import SymmetricActorCriticPolicy, mirror_spec

    env = BoxEnv()
    obs_m, act_m = observation_mirror(robot), joint_mirror(robot)
    torch.manual_seed(0)
    policy = SymmetricActorCriticPolicy(
        env.observation_space, env.action_space, lambda _: 1e-3, net_arch=[16],
        observation_mirror=mirror_spec(obs_m), action_mirror=mirror_spec(act_m))
    with torch.no_grad():
        policy.log_std.copy_(torch.linspace(-2, -1, 10))
        obs = torch.randn(8, 20)
        mirror_obs = torch.as_tensor(obs_m(obs.numpy()))
        mean, mean_m = policy.mean_actions(obs), policy.mean_actions(mirror_obs)
        np.testing.assert_allclose(act_m(mean.numpy()), mean_m.numpy(), atol=1e-6)
        np.testing.assert_allclose(policy.predict_values(obs), policy.predict_values(mirror_obs),
                                   atol=1e-6)
        std = policy.symmetric_log_std().numpy()
        np.testing.assert_allclose(std[act_m.source], std)
        actions = torch.randn(8, 10)
        _, log_p, _ = policy.evaluate_actions(obs, actions)
        _, log_p_m, _ = policy.evaluate_actions(mirror_obs,
                                                torch.as_tensor(act_m(actions.numpy())))
        np.testing.assert_allclose(log_p, log_p_m, atol=1e-5)
        # forward, evaluate_actions and get_distribution agree on the mean
        np.testing.assert_allclose(policy.get_distribution(obs).distribution.mean, mean)
        deterministic, _, _ = policy(obs, deterministic=True)
        np.testing.assert_allclose(deterministic, mean)


@pytest.fixture(scope="module")
def symmetric_run(tmp_path_factory) -> tuple[Path, Path]:
    """A tiny plain run, and a symmetric run warm-started from it and then resumed."""
    root = tmp_path_factory.mktemp("symmetric")
    small = root / "small.yaml"
    small.write_text(yaml.safe_dump(SMALL))
    source = root / "source"
    assert train.main(["--timesteps", "64", "--n-envs", "1", "--config", str(small),
                       "--run-dir", str(source)]) == 0
    config = root / "symmetric.yaml"
    config.write_text(yaml.safe_dump({**SMALL, "init_from": str(source),
                                      "ppo": {**SMALL["ppo"], "symmetric_policy": True}}))
    run = root / "run"
    assert train.main(["--timesteps", "128", "--n-envs", "1", "--config", str(config),
                       "--run-dir", str(run)]) == 0
    assert train.main(["--resume", str(run), "--timesteps", "192"]) == 0
    return source, run


def test_a_symmetric_run_keeps_the_sources_statistics_symmetrized(symmetric_run, robot):
    from drake_ferl.policy_files import Normalizer
    from drake_ferl.symmetric_policy import symmetrized_statistics

    source, run = symmetric_run
    before = Normalizer.load(source / "normalization.json")
    after = Normalizer.load(run / "normalization.json")
    mean, var = symmetrized_statistics(before.mean, before.var, observation_mirror(robot))
    np.testing.assert_array_equal(after.mean, mean)  # through a warm start and a resume
    np.testing.assert_array_equal(after.var, var)
    assert after.count == before.count
    assert not np.array_equal(before.mean, mean)  # there was something to symmetrize


def test_a_symmetric_run_acts_as_it_trained_when_reloaded_and_exported(symmetric_run, robot,
                                                                       tmp_path):
    import torch
    from stable_baselines3 import PPO

    from drake_ferl.export import export_policy
    from drake_ferl.policy_io import load_policy

    _, run = symmetric_run
    model = PPO.load(run / "model.zip", device="cpu")
    assert type(model.policy).__name__ == "SymmetricActorCriticPolicy"
    loaded = load_policy(run)
    assert loaded.mirror is not None
    rng = np.random.default_rng(1)
    stats = loaded.normalizer
    obs = (stats.mean + 3 * np.sqrt(stats.var) * rng.standard_normal((40, 20))).astype(np.float32)
    acts = np.array([loaded.act(o) for o in obs])
    with torch.no_grad():
        trained = model.policy.get_distribution(torch.as_tensor(stats(obs))).distribution.mean
    np.testing.assert_allclose(acts, np.clip(trained.numpy(), -1, 1), atol=1e-5)
    mirror_acts = np.array([loaded.act(o) for o in observation_mirror(robot)(obs)])
    np.testing.assert_allclose(mirror_acts, joint_mirror(robot)(acts), atol=1e-6)
    exported, _ = export_policy(run, tmp_path / "policy.onnx")
    np.testing.assert_allclose(exported(obs), acts, atol=1e-5)
    assert json.loads(exported.metadata["symmetric_policy"]) is True


def test_symmetric_policy_without_a_warm_start_is_refused(tmp_path, capsys):
    config = tmp_path / "bad.yaml"
    config.write_text(yaml.safe_dump({"ppo": {"symmetric_policy": True}}))
    assert train.main(["--timesteps", "64", "--config", str(config),
                       "--run-dir", str(tmp_path / "run")]) == 2
    assert "ppo.symmetric_policy needs init_from" in capsys.readouterr().err
