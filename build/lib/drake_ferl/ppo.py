"""SB3's PPO, with its rollouts collected by ``rollout_workers.WorkerVecEnv``.

Only ``collect_rollouts`` changes: instead of stepping the vector env once per env step, it
hands the policy's weights and the observation statistics to the workers, and fills the
RolloutBuffer with what they send back. The update (``train``) is SB3's own, run with the
run's ``torch_threads``; around it Ctrl-C and SIGTERM are held back until the update and the
``update_listeners`` (the learning curve and the checkpoints) are done. So an interrupted run
saves the model of its last complete update, and the steps it counts are the steps it trained
on: the rollout that was cut off is dropped, and a resumed run ends at its budget.
"""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Callable, Iterator

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecNormalize

from drake_ferl.rollout_workers import Normalization, PolicyRecipe, WorkerVecEnv


@contextlib.contextmanager
def deferred_interrupts() -> Iterator[None]:
    """Hold SIGINT and SIGTERM until the block is done, then raise KeyboardInterrupt."""
    received: list[int] = []
    handled = (signal.SIGINT, signal.SIGTERM)
    previous = {s: signal.signal(s, lambda signum, frame: received.append(signum))
                for s in handled}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    if received:
        raise KeyboardInterrupt


def _no_schedule(progress_remaining: float) -> float:
    """The workers' policy copies never train: their optimiser needs a rate, not this one."""
    return 0.0


def _worker_vec_env(env) -> tuple[VecNormalize, WorkerVecEnv]:
    if not (isinstance(env, VecNormalize) and isinstance(env.venv, WorkerVecEnv)):
        raise TypeError(f"RolloutPPO needs VecNormalize(WorkerVecEnv), got {env!r}")
    return env, env.venv


class RolloutPPO(PPO):
    """PPO whose rollouts are collected where the envs live (see ``rollout_workers``)."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.update_listeners: list[Callable[[], None]] = []
        self._workers_have_policy = False
        self._pending_observations: np.ndarray | None = None

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "update_listeners", "_workers_have_policy",
                "_pending_observations"]

    def set_env(self, env, force_reset: bool = True) -> None:
        super().set_env(env, force_reset)
        self._workers_have_policy = False

    def collect_rollouts(self, env, callback, rollout_buffer, n_rollout_steps: int) -> bool:
        normalize, workers = _worker_vec_env(env)
        self.policy.set_training_mode(False)
        rollout_buffer.reset()
        callback.on_rollout_start()
        rms = normalize.obs_rms
        normalization = Normalization(rms.mean, rms.var, rms.count, normalize.clip_obs,
                                      normalize.epsilon, normalize.norm_obs,
                                      normalize.training and normalize.norm_obs)
        state = {k: v.detach().clone() for k, v in self.policy.state_dict().items()}
        kwargs = {**self.policy._get_constructor_parameters(), "lr_schedule": _no_schedule}
        recipe = PolicyRecipe(type(self.policy), kwargs)
        rollout = workers.collect(n_rollout_steps, recipe, state, normalization,
                                  first=not getattr(self, "_workers_have_policy", False))
        self._workers_have_policy = True
        # The run's statistics take in the rollout at the update, with it or not at all.
        # float64: np.mean over a float32 batch would also sum in float32
        self._pending_observations = (rollout.new_observations.reshape(
            -1, rollout.new_observations.shape[-1]).astype(np.float64)
            if normalization.update else None)
        n_steps, n_envs = rollout.rewards.shape
        values, last_values, terminal_values = np.split(self._values(np.concatenate([
            rollout.observations.reshape(n_steps * n_envs, -1), rollout.last_observations,
            rollout.terminal_observations])), [n_steps * n_envs, (n_steps + 1) * n_envs])
        rewards = self._normalized_rewards(normalize, rollout)
        # SB3's bootstrap of a truncated episode (its issue 633): + gamma * V(terminal obs)
        steps, envs = rollout.truncated_at.T
        rewards[steps, envs] += self.gamma * terminal_values
        buffer = rollout_buffer
        buffer.observations[...] = rollout.observations
        buffer.actions[...] = rollout.actions
        buffer.rewards[...] = rewards
        buffer.episode_starts[...] = rollout.episode_starts
        buffer.values[...] = values.reshape(n_steps, n_envs)
        buffer.log_probs[...] = rollout.log_probs
        buffer.pos, buffer.full = buffer.buffer_size, True
        self.num_timesteps += n_rollout_steps * env.num_envs
        self.ep_info_buffer.extend({"r": e["r"], "l": e["l"]} for e in rollout.episodes)
        buffer.compute_returns_and_advantage(last_values=torch.as_tensor(last_values),
                                             dones=rollout.dones)
        callback.update_locals({"rollout": rollout})
        callback.on_rollout_end()
        return True

    def _values(self, observations: np.ndarray) -> np.ndarray:
        """V(obs) for a batch of normalised observations, with the update's threads."""
        with torch.inference_mode():
            return self.policy.predict_values(torch.as_tensor(observations)).numpy()[:, 0]

    @staticmethod
    def _normalized_rewards(normalize: VecNormalize, rollout) -> np.ndarray:
        """VecNormalize's reward scaling replayed step by step, as its ``step_wait`` does it
        (the identity when rewards are not normalised)."""
        if not normalize.norm_reward:
            return rollout.rewards.copy()
        done_at = np.concatenate([rollout.episode_starts[1:], rollout.dones[None]]).astype(bool)
        scaled = np.empty_like(rollout.rewards)
        for t, reward in enumerate(rollout.rewards):
            if normalize.training:
                normalize._update_reward(reward)
            scaled[t] = normalize.normalize_reward(reward)
            normalize.returns[done_at[t]] = 0
        return scaled

    def train(self) -> None:
        with deferred_interrupts():
            if self._pending_observations is not None:
                self.env.obs_rms.update(self._pending_observations)
                self._pending_observations = None
            super().train()
            for listener in self.update_listeners:
                listener()
