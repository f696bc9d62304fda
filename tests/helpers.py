"""Test helpers: a tiny run folder with a real (untrained) SB3 PPO model and VecNormalize, and
Drake's own leg kinematics of the SDF."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import yaml

from drake_ferl.config import Scenario
from drake_ferl.config_io import to_dict
from drake_ferl.policy_files import policy_paths, save_policy_files

# The exact-cycle ZMP-plan gaits of issue 18 (0.27 m/s nominal, no double support; it falls
# alone within 3 s and walks with the capture-step feedback beside it).
EXACT_CYCLE = Path(__file__).resolve().parents[1] / "analysis" / "gait_walk_0.3" / "exact_cycle"
EXACT_CYCLE_GAIT = EXACT_CYCLE / "base.yaml"


class BoxEnv(gym.Env):
    """A stand-in env with the FERL spaces, only to give SB3 something to build a model on."""

    def __init__(self, num_obs: int = 20) -> None:
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (num_obs,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (10,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return np.zeros(self.observation_space.shape, np.float32), {}

    def step(self, action):
        return np.zeros(self.observation_space.shape, np.float32), 0.0, False, False, {}


def make_run_folder(path: Path, scenario: Scenario | None = None, num_obs: int = 20,
                    seed: int = 0) -> Path:
    """A run folder as ``train`` writes it, with random weights and made-up statistics."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    path.mkdir(parents=True, exist_ok=True)
    venv = VecNormalize(DummyVecEnv([lambda: BoxEnv(num_obs)]), norm_reward=False)
    rng = np.random.default_rng(seed)
    venv.obs_rms.mean = rng.normal(size=num_obs)
    venv.obs_rms.var = rng.uniform(0.5, 2.0, size=num_obs)
    model = PPO("MlpPolicy", venv, seed=seed, n_steps=64, batch_size=64,
                policy_kwargs={"net_arch": [16]}, device="cpu")
    model.save(path / "model.zip")
    venv.save(str(path / "vecnormalize.pkl"))
    save_policy_files(model.policy, venv, *policy_paths(path))
    config = {"scenario": to_dict(scenario or Scenario()), "env": {"include_phase": num_obs == 22}}
    (path / "config.yaml").write_text(yaml.safe_dump(config))
    return path


def drake_ankle_pose(sdf_plant, side: str, q_leg):
    """Pose of the foot-roll joint frame (on the foot) in the trunk frame, by Drake's own
    kinematics of the SDF: the independent truth for the leg IK and FK."""
    from drake_ferl.robot import LEG_JOINTS, TRUNK_BODY, joint_name

    plant, model = sdf_plant
    context = plant.CreateDefaultContext()
    for name, value in zip(LEG_JOINTS, q_leg, strict=True):
        plant.GetJointByName(joint_name(side, name), model).set_angle(context, value)
    trunk = plant.GetBodyByName(TRUNK_BODY, model).body_frame()
    foot = plant.GetJointByName(joint_name(side, "foot_roll"), model).frame_on_child()
    return plant.CalcRelativeTransform(context, trunk, foot)
