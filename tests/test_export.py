"""python -m drake_ferl.export: the ONNX file against SB3's own torch policy, closed loop in
Drake against the safe policy files, its metadata against the SDF, and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import onnx  # the onnx extra, which scripts/setup.sh installs
import pytest

from drake_ferl import export
from drake_ferl.onnx_policy import OnnxPolicy
from drake_ferl.policy_files import RunFolderError

WALKER = Path(__file__).resolve().parents[1] / "analysis" / "policies" / "ferl_walk_w0.2"


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    path = tmp_path_factory.mktemp("export") / "walker.onnx"
    policy, loaded = export.export_policy(WALKER, path)
    return path, policy, loaded


def _sb3_torch_policy(folder: Path):
    """SB3's MlpPolicy with the folder's weights, and VecNormalize's formula written out."""
    import gymnasium as gym
    import torch
    from stable_baselines3.common.policies import ActorCriticPolicy

    state = torch.load(folder / "policy.pt", weights_only=True)
    stats = json.loads((folder / "normalization.json").read_text())
    hidden = [int(state[f"mlp_extractor.policy_net.{2 * i}.weight"].shape[0]) for i in range(3)]
    n_obs = int(state["mlp_extractor.policy_net.0.weight"].shape[1])
    policy = ActorCriticPolicy(gym.spaces.Box(-np.inf, np.inf, (n_obs,), np.float32),
                               gym.spaces.Box(-1.0, 1.0, (10,), np.float32), lambda _: 3e-4,
                               net_arch={"pi": hidden, "vf": hidden})
    policy.load_state_dict(state)
    mean, var = np.array(stats["mean"]), np.array(stats["var"])

    def act(obs: np.ndarray) -> np.ndarray:
        x = np.clip((obs - mean) / np.sqrt(var + stats["epsilon"]), -stats["clip"], stats["clip"])
        action, _ = policy.predict(x.astype(np.float32), deterministic=True)
        return action

    return act


def test_the_file_passes_the_checker_and_holds_what_rebuilds_the_command(exported):
    from drake_ferl.robot import load_robot

    path, policy, loaded = exported
    onnx.checker.check_model(onnx.load(str(path)), full_check=True)
    meta = policy.metadata
    robot = load_robot(loaded.scenario.sim.sdf_path)
    assert json.loads(meta["joint_names"]) == list(robot.joint_names)
    assert np.allclose(json.loads(meta["span_rad"]),
                       loaded.scenario.control.span_fraction * (robot.upper - robot.lower))
    assert float(meta["weight"]) == loaded.scenario.control.weight == 0.2
    assert meta["reference_variant"] == "paper" and meta["command"].startswith(
        "q_cmd = clip(q_ref(t) + weight")
    assert float(meta["control_period_s"]) == 0.02 and float(meta["physics_step_s"]) == 0.005
    assert json.loads(meta["gait"])["period"] == loaded.scenario.gait.period
    assert policy.scenario() == loaded.scenario
    assert (policy.num_observations, policy.num_actions) == (20, 10)


def test_onnxruntime_gives_sb3s_torch_actions_on_a_rollouts_observations(exported):
    _, policy, loaded = exported
    observations = export.rollout_observations(loaded.act, loaded.scenario, False, 1000, 1000)
    assert observations.shape == (1000, 20) and np.ptp(observations[:, 0]) > 0
    torch_act = _sb3_torch_policy(WALKER)
    expected = np.array([torch_act(o) for o in observations])
    assert np.max(np.abs(policy(observations) - expected)) <= 1e-5
    assert np.max(np.abs(expected)) > 0.1  # the policy does act, not only the clip


def test_the_onnx_policy_closed_loop_reproduces_the_torch_one(exported):
    from drake_ferl.diagram import build_closed_loop
    from drake_ferl.rollout import Rollout

    _, policy, loaded = exported
    results = []
    for act in (loaded.act, policy):
        rollout = Rollout(build_closed_loop(loaded.scenario, act, include_pusher=False))
        rollout.reset(np.random.default_rng(1000))
        results.append(rollout.run(10.0, stop_on_fall=True))
    torch_run, onnx_run = results
    assert torch_run.fell == onnx_run.fell is False
    assert torch_run.distance_x > 1.0  # it walks (0.28 m/s)
    assert abs(torch_run.distance_x - onnx_run.distance_x) < 1e-3


def test_angles_are_the_commanded_joint_angles_at_50_hz(tmp_path, capsys):
    out, angles = tmp_path / "w.onnx", tmp_path / "q.csv"
    assert export.main([str(WALKER), "--onnx", str(out), "--angles", str(angles),
                        "--seconds", "1"]) == 0
    table = np.genfromtxt(angles, delimiter=",", names=True)
    assert len(table) == 51 and np.allclose(np.diff(table["time"]), 0.02)
    assert "left_knee_pitch_rad" in table.dtype.names
    assert 0.5 < table["left_knee_pitch_rad"][0] < 2.0  # the crouched reference pose
    assert "agrees with the policy files" in capsys.readouterr().out


def test_bad_input_exits_2_and_leaves_no_file(tmp_path, capsys):
    assert export.main([str(tmp_path / "none"), "--onnx", str(tmp_path / "x.onnx")]) == 2
    assert "does not exist" in capsys.readouterr().err and not (tmp_path / "x.onnx").exists()
    assert export.main([str(WALKER), "--onnx", str(tmp_path), "--seconds", "1"]) == 2
    assert "is a directory" in capsys.readouterr().err
    assert export.main([str(WALKER), "--onnx", str(tmp_path / "y.onnx"), "--seconds", "nan"]) == 2
    assert "--seconds must be a positive number, got nan" in capsys.readouterr().err
    assert not (tmp_path / "y.onnx").exists()


def test_a_file_of_the_wrong_shape_or_not_onnx_is_refused(tmp_path, exported):
    path, _, _ = exported
    with pytest.raises(RunFolderError, match="this robot has 22 observations"):
        OnnxPolicy.load(path, num_observations=22)
    junk = tmp_path / "junk.onnx"
    junk.write_bytes(b"not a model")
    with pytest.raises(RunFolderError, match="is unreadable"):
        OnnxPolicy.load(junk)


def test_sim2sim_takes_the_onnx_file_in_place_of_its_run_folder(exported):
    """The file alone is a policy under test: the same scenario as its folder, and in MuJoCo
    the same first second of walking (distance within 1 mm). Not longer: in MuJoCo this walker
    is so close to the edge that changing every action by 1e-6 changes where it is after 5 s
    by 2 cm, or makes it fall (analysis/sim2sim/README.md)."""
    import dataclasses

    from drake_ferl.evaluate import policies_under_test
    from drake_ferl.sim2sim import mujoco_episodes

    path, _, _ = exported
    folder, onnx = policies_under_test([WALKER, path], reference_only=False)
    assert onnx.label == "walker.onnx" and onnx.scenario == folder.scenario
    runs = [mujoco_episodes(p.scenario, dataclasses.replace(p.env, episode_seconds=1.0),
                            policy=p.act, include_phase=p.include_phase, episodes=1, seed=1000)
            ["episodes"][0] for p in (folder, onnx)]
    assert runs[0]["fell"] == runs[1]["fell"] is False
    assert runs[0]["distance_x"] > 0.1
    assert abs(runs[0]["distance_x"] - runs[1]["distance_x"]) < 1e-3


def test_the_metadata_names_a_reference_variant_that_a_deployment_must_rebuild():
    from drake_ferl.config import CaptureStepConfig, ControlConfig, GaitConfig, Scenario, StairsPlanConfig
    from drake_ferl.onnx_policy import policy_metadata

    def metadata(control, gait=None):
        zeros = np.zeros(10)
        scenario = Scenario(control=control, **({"gait": gait} if gait else {}))
        return policy_metadata(scenario, span=zeros, lower=zeros, upper=zeros,
                               joint_names=[], include_phase=False, source="test")

    capture = metadata(ControlConfig(capture_step=CaptureStepConfig(enabled=True)))
    assert capture["reference_variant"] == "capture_step"
    assert "trunk velocity" in capture["command"]
    stairs = metadata(ControlConfig(stairs_plan=StairsPlanConfig(enabled=True)))
    assert stairs["reference_variant"] == "stairs_plan" and "stairs plan" in stairs["command"]
    assert metadata(ControlConfig())["reference_variant"] == "paper"
    zmp = metadata(ControlConfig(), GaitConfig(trunk_plan="zmp"))
    assert zmp["reference_variant"] == "zmp_trunk_plan" and "ZMP plan" in zmp["command"]
    cruise = metadata(ControlConfig(), GaitConfig(swing_ramp=0.2))
    assert cruise["reference_variant"] == "cruise_swing" and "cruise" in cruise["command"]
    both = metadata(ControlConfig(), GaitConfig(trunk_plan="zmp", swing_ramp=0.2))
    assert both["reference_variant"] == "zmp_trunk_plan+cruise_swing"
    assert "ZMP plan" in both["command"] and "cruise" in both["command"]
