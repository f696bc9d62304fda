"""Evaluation scores the task's own episodes, whatever the run trained on."""

from __future__ import annotations

import dataclasses

from drake_ferl.config import EnvConfig, TrainConfig
from drake_ferl.config_io import save_yaml
from drake_ferl.evaluate import run_env_config
from drake_ferl.policy_io import CONFIG_FILE


def test_a_run_trained_on_short_episodes_is_evaluated_over_25_s(tmp_path):
    """The push-recovery walker trains on 5 s episodes; evaluate, promote and push_ceiling
    must still score 25 s ones (run_env_config is where they all read the run's env)."""
    config = TrainConfig(env=dataclasses.replace(EnvConfig(), episode_seconds=5.0))
    save_yaml(tmp_path / CONFIG_FILE, config)
    env = run_env_config(tmp_path, perturb=None)
    assert env.episode_seconds == 25.0
    pushed = run_env_config(tmp_path, perturb=True, force_range=(10.0, 100.0))
    assert pushed.episode_seconds == 25.0 and pushed.perturbation.force_max == 100.0
