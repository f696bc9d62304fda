"""Rollouts collected by the workers, checked against the env replayed by hand and against
SB3's own policy and statistics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from stable_baselines3.common.running_mean_std import RunningMeanStd

from drake_ferl.config import TrainConfig
from drake_ferl.config_io import from_dict
from drake_ferl.env import KHR3HVEnv
from drake_ferl.rollout_workers import WorkerError, _add_one, next_noise, noise_keep
from drake_ferl.train import build_model, build_vec_env

# 0.3 s episodes (15 steps): a 40-step rollout ends, truncates and restarts episodes.
SMALL = {"ppo": {"buffer_size": 80, "batch_size": 40, "hidden_units": 32, "n_epochs": 1,
                 "log_std_init": -1.0},
         "env": {"episode_seconds": 0.3}, "seed": 5}


def small_config(**changes) -> TrainConfig:
    return from_dict(TrainConfig, {**SMALL, "n_envs": 2, **changes})


def collect(config: TrainConfig, tmp_path: Path):
    """One RolloutPPO rollout of ``config``: the model, its vector env and its buffer."""
    from stable_baselines3.common.callbacks import BaseCallback

    class Nothing(BaseCallback):
        def _on_step(self) -> bool:
            return True

    venv = build_vec_env(config)
    model = build_model(config, venv, tmp_path)
    start = venv.obs_rms.copy()
    model._setup_learn(config.n_steps * config.n_envs, None, True, "t", False)
    after_reset = venv.obs_rms.copy()
    callback = Nothing()
    callback.init_callback(model)
    model.collect_rollouts(venv, callback, model.rollout_buffer, config.n_steps)
    return model, venv, callback.locals["rollout"], start, after_reset


def test_one_observation_update_is_running_mean_stds(rng):
    reference, fast = RunningMeanStd(shape=(4,)), RunningMeanStd(shape=(4,))
    for _ in range(50):
        x = rng.normal(3.0, 2.0, size=4)
        reference.update(x[None])
        _add_one(fast, x)
    assert fast.count == reference.count
    np.testing.assert_allclose(fast.mean, reference.mean, rtol=1e-12)
    np.testing.assert_allclose(fast.var, reference.var, rtol=1e-12)


def test_rollout_is_the_env_replayed_with_its_actions(tmp_path):
    """Each env, rebuilt and reset with seed + index as SB3 seeds it, then stepped with the
    rollout's clipped actions (and reset where an episode ended), gives the rollout's rewards
    and raw observations; the policy saw them normalised by the run's statistics at the
    start plus that env's own observations so far."""
    config = small_config()
    model, venv, rollout, _, after_reset = collect(config, tmp_path)
    try:
        n_steps = config.n_steps
        assert rollout.rewards.shape == (n_steps, 2)
        assert len(rollout.truncated_at) > 0 and not any(e["r"] is None for e in rollout.episodes)
        for k in range(2):
            env = KHR3HVEnv(scenario=config.scenario, env_config=config.env)
            raw, _ = env.reset(seed=config.seed + k)
            rms = after_reset.copy()
            normalise = venv.normalize_obs  # the same transform, given the statistics
            for t in range(n_steps):
                venv.obs_rms = rms
                np.testing.assert_allclose(rollout.observations[t, k], normalise(raw), atol=1e-5)
                action = np.clip(rollout.actions[t, k], -1.0, 1.0)
                raw, reward, terminated, truncated, _ = env.step(action)
                assert rollout.rewards[t, k] == pytest.approx(reward, rel=1e-6)
                if terminated or truncated:
                    raw, _ = env.reset()
                np.testing.assert_allclose(rollout.new_observations[t, k], raw, atol=1e-6)
                rms.update(raw[None])
                assert bool(rollout.episode_starts[t + 1, k] if t + 1 < n_steps
                            else rollout.dones[k]) == (terminated or truncated)
    finally:
        venv.close()


def _policy_on_the_buffer(model):
    """The buffer's observations and actions (flattened), and SB3's policy's values, log-probs
    and mean actions for them."""
    buffer = model.rollout_buffer
    obs = torch.as_tensor(buffer.observations.reshape(-1, buffer.observations.shape[-1]))
    actions = torch.as_tensor(buffer.actions.reshape(-1, buffer.actions.shape[-1]))
    with torch.no_grad():
        values, log_prob, _ = model.policy.evaluate_actions(obs, actions)
        mean = model.policy.get_distribution(obs).distribution.mean
    return actions.numpy(), values.numpy().ravel(), log_prob.numpy(), mean.numpy()


def test_buffer_holds_sb3s_log_probs_values_and_bootstraps(tmp_path):
    """The buffer's log-probabilities and values are what SB3's policy gives for the stored
    observations and actions; a truncated episode's reward gets gamma * V(terminal obs)."""
    config = small_config()
    model, venv, rollout, _, _ = collect(config, tmp_path)
    try:
        buffer = model.rollout_buffer
        _, values, log_prob, _ = _policy_on_the_buffer(model)
        np.testing.assert_allclose(buffer.log_probs.ravel(), log_prob, atol=1e-4)
        np.testing.assert_allclose(buffer.values.ravel(), values, atol=1e-5)
        expected = rollout.rewards.copy()
        with torch.no_grad():
            terminal = model.policy.predict_values(
                torch.as_tensor(rollout.terminal_observations)).numpy().ravel()
        for (t, k), value in zip(rollout.truncated_at, terminal, strict=True):
            expected[t, k] += config.ppo.gamma * value
        np.testing.assert_allclose(buffer.rewards, expected, rtol=1e-6)
        assert model.num_timesteps == config.n_steps * config.n_envs
    finally:
        venv.close()


def test_correlated_noise_is_unit_normal_with_the_asked_correlation():
    assert noise_keep(0.0, 0.02) == 0.0
    keep = noise_keep(0.1, 0.02)
    assert keep == pytest.approx(np.exp(-0.2))
    rng, again = np.random.default_rng(3), np.random.default_rng(3)
    white = next_noise(rng, np.ones(4, np.float32), 4, 0.0)  # white: the fresh draw alone
    np.testing.assert_array_equal(white, again.standard_normal(4, np.float32))
    x, series = None, []
    for _ in range(40000):
        x = next_noise(rng, x, 2, keep)
        series.append(x)
    series = np.array(series)
    assert series.mean() == pytest.approx(0.0, abs=0.05)
    assert series.std() == pytest.approx(1.0, abs=0.03)
    for lag in (1, 5):
        corr = np.corrcoef(series[:-lag, 0], series[lag:, 0])[0, 1]
        assert corr == pytest.approx(keep ** lag, abs=0.02)


def test_a_rollout_with_correlated_noise_keeps_sb3s_log_probs(tmp_path):
    """ppo.noise_correlation_time: the actions' deviations from the mean, over the std, follow
    the AR(1) process within each episode (fresh at each episode's start), and the buffer's
    log-probabilities are still the policy's own for the stored actions."""
    config = small_config(ppo={**SMALL["ppo"], "noise_correlation_time": 0.2})
    model, venv, rollout, _, _ = collect(config, tmp_path)
    try:
        buffer = model.rollout_buffer
        actions, _, log_prob, mean = _policy_on_the_buffer(model)
        np.testing.assert_allclose(buffer.log_probs.ravel(), log_prob, atol=1e-4)
        std = np.exp(model.policy.log_std.detach().numpy())
        z = ((actions - mean) / std).reshape(config.n_steps, 2, -1)
        keep = noise_keep(0.2, config.scenario.sim.control_period)
        starts = buffer.episode_starts.astype(bool)
        pairs = [(z[t - 1, k], z[t, k]) for t in range(1, config.n_steps) for k in range(2)
                 if not starts[t, k]]
        previous, current = (np.concatenate(p) for p in zip(*pairs, strict=True))
        corr = np.corrcoef(previous, current)[0, 1]
        assert corr == pytest.approx(keep, abs=0.08)  # white noise would give about 0
    finally:
        venv.close()


def test_statistics_take_in_the_rollout_at_the_update(tmp_path):
    """The run's statistics change only when the update runs, by every observation the envs
    returned: the same as SB3's per-step updates, batched."""
    config = small_config()
    model, venv, rollout, _, after_reset = collect(config, tmp_path)
    try:
        np.testing.assert_array_equal(venv.obs_rms.mean, after_reset.mean)
        expected = after_reset.copy()
        for step in rollout.new_observations:
            expected.update(step)
        model.train()
        assert venv.obs_rms.count == pytest.approx(expected.count)
        # SB3 averages each step's float32 batch in float32; the rollout is averaged in float64
        np.testing.assert_allclose(venv.obs_rms.mean, expected.mean, rtol=1e-6)
        np.testing.assert_allclose(venv.obs_rms.var, expected.var, rtol=1e-6)
    finally:
        venv.close()


def test_two_worker_processes_collect_what_one_process_does(tmp_path):
    """Envs dealt to two processes come back in env order with the same samples."""
    one = collect(small_config(n_envs=4, workers=1), tmp_path / "one")
    two = collect(small_config(n_envs=4, workers=2), tmp_path / "two")
    try:
        for name in ("observations", "actions", "rewards", "episode_starts", "log_probs",
                     "new_observations", "dones"):
            np.testing.assert_allclose(getattr(one[2], name), getattr(two[2], name), atol=1e-5,
                                       err_msg=name)
        ends = [sorted(map(tuple, r.truncated_at)) for r in (one[2], two[2])]
        assert ends[0] == ends[1] and len(ends[0]) > 0
    finally:
        one[1].close()
        two[1].close()


def test_worker_failures_are_reported_and_stepping_is_refused(tmp_path):
    venv = build_vec_env(small_config(workers=2))
    try:
        with pytest.raises(WorkerError, match="no_such_method"):
            venv.env_method("no_such_method")
        with pytest.raises(NotImplementedError, match="collect"):
            venv.step(np.zeros((2, 10), np.float32))
        assert venv.get_attr("control_period") == [0.02, 0.02]  # still serving
    finally:
        venv.close()
