"""PPO rollouts collected where the envs live: each worker process steps its envs with its own
copy of the policy and sends back a whole rollout at once.

Why: SB3's ``SubprocVecEnv`` exchanges every env step through pipes, in lockstep with the
policy's forward pass in the main process. On this 2-core machine that exchange cost about
half the cores before PPO did anything (issue 14: 811 env steps/s for two workers against
2070 for two independent processes). Here a worker runs ``n_steps`` steps of its envs without
talking to anyone, and one message per rollout carries the weights out and the samples back.

What a worker does at each step is what SB3's ``PPO.collect_rollouts`` over ``VecNormalize``
and ``Monitor`` does, with one difference: the observation statistics that normalise an env's
observations during a rollout are the run's statistics at the start of the rollout plus that
env's own observations so far (SB3 adds every env's). After the rollout the run's statistics
take in every observation, in env order, so they end where SB3's would. Each env keeps its own
action-noise generator, seeded from the run's seed and the env's index, so a run is
reproducible for a given seed, ``n_envs`` and worker count. With
``ppo.noise_correlation_time`` the noise is correlated in time (``next_noise``).

``WorkerVecEnv`` is the vector env the PPO model sees (reset, ``env_method``, ``get_attr``; its
``step`` is refused) and ``collect`` is what ``drake_ferl.ppo.RolloutPPO`` calls instead of
stepping it. With one worker the envs live in the calling process.
"""

from __future__ import annotations

import dataclasses
import faulthandler
import math
import multiprocessing
import os
import signal
import traceback
from typing import Any

import numpy as np
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from drake_ferl.config import TrainConfig
from drake_ferl.policy_files import normalize_observation
from drake_ferl.rewards import add_terms

LOG_SQRT_2PI = math.log(math.sqrt(2.0 * math.pi))


@dataclasses.dataclass
class Normalization:
    """What a worker needs of the run's VecNormalize for one rollout."""

    mean: np.ndarray
    var: np.ndarray
    count: float
    clip: float
    epsilon: float
    enabled: bool  # VecNormalize.norm_obs
    update: bool  # training: the statistics take in the rollout's observations

    def statistics(self) -> RunningMeanStd:
        rms = RunningMeanStd(shape=self.mean.shape)
        rms.mean, rms.var, rms.count = self.mean.copy(), self.var.copy(), float(self.count)
        return rms

    def apply(self, obs: np.ndarray, rms: RunningMeanStd) -> np.ndarray:
        """VecNormalize's transform with the statistics ``rms``."""
        return normalize_observation(obs, rms.mean, rms.var, self.clip, self.epsilon,
                                     self.enabled)


@dataclasses.dataclass
class PolicyRecipe:
    """How to build a copy of the model's policy in a worker; the weights come per rollout."""

    policy_class: type
    kwargs: dict[str, Any]


@dataclasses.dataclass
class Rollout:
    """One worker's samples, ``[n_steps, n_envs_of_worker, ...]`` as SB3's RolloutBuffer has
    them. The workers run the actor only: the values of the observations, of the last ones
    and of the truncated episodes' terminal ones (SB3 adds gamma * V(terminal) to the reward)
    are computed afterwards in one batch (``RolloutPPO``), with the same weights."""

    observations: np.ndarray  # normalised, as the policy saw them
    actions: np.ndarray  # sampled, before the clip to the action space
    rewards: np.ndarray  # the env's own
    episode_starts: np.ndarray
    log_probs: np.ndarray
    dones: np.ndarray  # [n_envs]: whether the last step ended an episode
    last_observations: np.ndarray  # [n_envs, obs], normalised
    truncated_at: np.ndarray  # [m, 2]: (step, env) of each truncated episode's end
    terminal_observations: np.ndarray  # [m, obs], normalised
    new_observations: np.ndarray  # raw, for the run's statistics: [n_steps, n_envs, obs]
    # per finished episode: r, l (as Monitor), x, reached_goal, env, and terms (each named
    # reward term summed over the episode)
    episodes: list[dict]
    wall_seconds: float


def _add_one(rms: RunningMeanStd, x: np.ndarray) -> None:
    """``rms.update(x[None])`` for one observation, without np.mean/np.var's overhead (80 us a
    call here, a tenth of an env step): the same parallel-variance formula with a batch of 1."""
    total = rms.count + 1.0
    delta = x - rms.mean
    rms.mean = rms.mean + delta / total
    rms.var = (rms.var * rms.count + np.square(delta) * (rms.count / total)) / total
    rms.count = total


def noise_keep(correlation_time: float, control_period: float) -> float:
    """How much of its last value an Ornstein-Uhlenbeck noise keeps per control step:
    exp(-control_period / correlation_time), 0 (white noise) for a correlation time of 0."""
    return math.exp(-control_period / correlation_time) if correlation_time > 0 else 0.0


def next_noise(rng: np.random.Generator, previous: np.ndarray | None, size: int,
               keep: float) -> np.ndarray:
    """The next unit-variance exploration noise of one env: white (``keep`` 0, or at an
    episode's first step, ``previous`` None), else keep * previous + sqrt(1 - keep^2) * fresh,
    an AR(1) process whose every value is still N(0, 1) and whose lag-k correlation is keep^k."""
    fresh = rng.standard_normal(size, np.float32)
    if keep == 0.0 or previous is None:
        return fresh
    return (keep * previous + math.sqrt(1.0 - keep * keep) * fresh).astype(np.float32)


def make_env(config: TrainConfig):
    """One env of a training run (picklable as a factory: `functools.partial(make_env, c)`)."""
    from drake_ferl.env import KHR3HVEnv

    return KHR3HVEnv(scenario=config.scenario, env_config=config.env)


class _EnvSlot:
    """One env and what SB3's VecEnv, VecNormalize and Monitor keep for it between steps."""

    def __init__(self, config: TrainConfig, index: int) -> None:
        self.env = make_env(config)
        self.index = index
        self.noise = np.random.default_rng([config.seed, index, 7541])
        self.noise_keep = noise_keep(config.ppo.noise_correlation_time,
                                     config.scenario.sim.control_period)
        self.last_noise: np.ndarray | None = None  # None: the episode's first step
        self.reset_seed: int | None = config.seed + index  # SB3 seeds env i with seed + i
        self.raw_obs: np.ndarray | None = None
        self.obs: np.ndarray | None = None  # normalised, the policy's next input
        self.episode_start = True
        self.episode_return = 0.0
        self.episode_length = 0
        self.episode_terms: dict[str, float] = {}  # each named reward term, summed

    def draw_noise(self, size: int) -> np.ndarray:
        """This step's unit-variance action noise (``next_noise``), fresh at an episode's start."""
        previous = None if self.episode_start else self.last_noise
        self.last_noise = next_noise(self.noise, previous, size, self.noise_keep)
        return self.last_noise

    def reset(self) -> np.ndarray:
        obs, _ = self.env.reset(seed=self.reset_seed)
        self.reset_seed = None
        self.raw_obs, self.obs = obs, None
        self.episode_start, self.episode_return, self.episode_length = True, 0.0, 0
        self.episode_terms = {}
        return obs


class RolloutWorker:
    """Envs ``indices`` of a run and a copy of its policy; collects rollouts of them."""

    def __init__(self, config: TrainConfig, indices: list[int]) -> None:
        import torch

        self.slots = [_EnvSlot(config, i) for i in indices]
        self.policy = None
        self._symmetric = False
        self._torch = torch

    @property
    def spaces(self):
        env = self.slots[0].env
        return env.observation_space, env.action_space

    def reset(self) -> np.ndarray:
        return np.stack([slot.reset() for slot in self.slots])

    def env_method(self, name: str, args: tuple, kwargs: dict) -> list:
        return [getattr(slot.env, name)(*args, **kwargs) for slot in self.slots]

    def get_attr(self, name: str) -> list:
        return [getattr(slot.env, name) for slot in self.slots]

    def _mean_action(self, obs: np.ndarray) -> np.ndarray:
        """The actor's mean action for a batch of normalised observations (inside
        ``torch.inference_mode``, which ``collect`` holds for the whole rollout)."""
        obs = self._torch.from_numpy(obs)
        if self._symmetric:
            return self.policy.mean_actions(obs).numpy()
        features = self.policy.extract_features(obs)
        return self.policy.action_net(self.policy.mlp_extractor.forward_actor(features)).numpy()

    def _log_std(self) -> np.ndarray:
        """The per-joint log std the actions are drawn with."""
        log_std = self.policy.symmetric_log_std() if self._symmetric else self.policy.log_std
        return log_std.detach().numpy()

    def collect(self, n_steps: int, recipe: PolicyRecipe | None, state_dict: dict,
                normalization: Normalization) -> Rollout:
        """``n_steps`` steps of every env, with the given weights and statistics."""
        if self.policy is None:
            from drake_ferl.symmetric_policy import SymmetricActorCriticPolicy

            self.policy = recipe.policy_class(**recipe.kwargs)
            self.policy.set_training_mode(False)
            self._symmetric = isinstance(self.policy, SymmetricActorCriticPolicy)
        self.policy.load_state_dict(state_dict)
        with self._torch.inference_mode():
            return self._collect(n_steps, normalization)

    def _collect(self, n_steps: int, normalization: Normalization) -> Rollout:
        import time

        torch = self._torch
        start = time.perf_counter()
        log_std = self._log_std()
        std, log_std_sum = np.exp(log_std).astype(np.float32), float(log_std.sum())
        space = self.slots[0].env.action_space
        stats = [normalization.statistics() for _ in self.slots]
        for slot, rms in zip(self.slots, stats, strict=True):
            if slot.obs is None:  # the first observation after WorkerVecEnv.reset
                slot.obs = normalization.apply(slot.raw_obs, rms)
        n, size = len(self.slots), self.slots[0].obs.shape[0]
        out = {name: np.zeros((n_steps, n), np.float32)
               for name in ("rewards", "episode_starts", "log_probs")}
        observations = np.zeros((n_steps, n, size), np.float32)
        actions = np.zeros((n_steps, n, space.shape[0]), np.float32)
        new_obs = np.zeros((n_steps, n, size), np.float32)
        truncated_at, terminal_obs, episodes = [], [], []
        torch.set_num_threads(1)
        for t in range(n_steps):
            obs = np.stack([slot.obs for slot in self.slots])
            mean = self._mean_action(obs)
            noise = np.stack([slot.draw_noise(mean.shape[1]) for slot in self.slots])
            action = mean + std * noise
            # Normal(mean, std).log_prob, summed over the joints, as SB3's DiagGaussian does
            log_prob = (-0.5 * np.square(noise)).sum(axis=1) - log_std_sum - LOG_SQRT_2PI * len(std)
            observations[t], actions[t], out["log_probs"][t] = obs, action, log_prob
            clipped = np.clip(action, space.low, space.high)
            for k, (slot, rms) in enumerate(zip(self.slots, stats, strict=True)):
                out["episode_starts"][t, k] = slot.episode_start
                raw, reward, terminated, truncated, info = slot.env.step(clipped[k])
                slot.episode_return += float(reward)
                slot.episode_length += 1
                add_terms(slot.episode_terms, info["reward_terms"])
                out["rewards"][t, k] = reward
                done = terminated or truncated
                terminal_raw = raw
                if done:
                    episodes.append({"r": round(slot.episode_return, 6), "l": slot.episode_length,
                                     "x": info["x"], "reached_goal": info["reached_goal"],
                                     "env": slot.index, "terms": slot.episode_terms})
                    raw, _ = slot.env.reset()
                    slot.episode_return, slot.episode_length = 0.0, 0
                    slot.episode_terms = {}
                if normalization.update:
                    _add_one(rms, raw)
                new_obs[t, k] = raw
                slot.raw_obs, slot.obs = raw, normalization.apply(raw, rms)
                if done and truncated and not terminated:  # SB3's TimeLimit.truncated
                    truncated_at.append((t, k))
                    terminal_obs.append(normalization.apply(terminal_raw, rms))
                slot.episode_start = done
        return Rollout(observations=observations, actions=actions,
                       dones=np.array([s.episode_start for s in self.slots]),
                       last_observations=np.stack([slot.obs for slot in self.slots]),
                       truncated_at=np.array(truncated_at, dtype=np.int64).reshape(-1, 2),
                       terminal_observations=np.array(terminal_obs, np.float32).reshape(-1, size),
                       new_observations=new_obs, episodes=episodes,
                       wall_seconds=time.perf_counter() - start, **out)

    def close(self) -> None:
        for slot in self.slots:
            slot.env.close()


def _serve(connection, config: TrainConfig, indices: list[int]) -> None:
    """A worker process: build the envs, then answer the main process's requests."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is for the main process to handle
    # A segfault inside Drake kills the worker with no Python traceback; this prints the
    # Python stack of every thread to stderr first (the stairs runs' rare crashes).
    faulthandler.enable()
    try:
        worker = RolloutWorker(config, indices)
        connection.send(("ok", worker.spaces))
    except Exception:
        connection.send(("error", traceback.format_exc()))
        return
    while True:
        try:
            command, args = connection.recv()
        except EOFError:  # the main process is gone
            break
        if command == "close":
            worker.close()
            connection.send(("ok", None))
            break
        try:
            connection.send(("ok", getattr(worker, command)(*args)))
        except Exception:
            connection.send(("error", traceback.format_exc()))
    connection.close()


class WorkerError(RuntimeError):
    """A rollout worker failed; the message carries its traceback."""


class WorkerDied(WorkerError):
    """A rollout worker process is gone (a segfault in Drake, the OOM killer, ...)."""


WORKER_DIED_EXIT = 75  # train's exit status then: the run can be resumed (EX_TEMPFAIL)


class WorkerVecEnv(VecEnv):
    """The run's ``n_envs`` envs, dealt in turn to ``workers`` processes (one worker: this
    process). PPO sees a VecEnv; ``drake_ferl.ppo.RolloutPPO`` collects through ``collect``."""

    def __init__(self, config: TrainConfig, workers: int) -> None:
        n_envs = config.n_envs
        workers = max(1, min(workers, n_envs))
        self.indices = [list(range(w, n_envs, workers)) for w in range(workers)]
        self.order = np.argsort(np.concatenate(self.indices), kind="stable")
        self._local: RolloutWorker | None = None
        self._connections, self._processes = [], []
        self._busy = False
        if workers == 1:
            self._local = RolloutWorker(config, self.indices[0])
            spaces = self._local.spaces
        else:
            # Workers inherit this: OpenMP threads in them would compete for the few cores.
            os.environ["OMP_NUM_THREADS"] = "1"
            context = multiprocessing.get_context("forkserver")
            for indices in self.indices:
                parent, child = context.Pipe()
                process = context.Process(target=_serve, args=(child, config, indices),
                                          daemon=True)
                process.start()
                child.close()
                self._connections.append(parent)
                self._processes.append(process)
            spaces = self._call_started()
        super().__init__(n_envs, *spaces)

    # --- talking to the workers ------------------------------------------------------------
    def _call_started(self):
        """The spaces of the envs, once every worker has built its envs."""
        answers = [self._receive(connection) for connection in self._connections]
        for ok, payload in answers:
            if not ok:
                self.close()
                raise WorkerError(f"a rollout worker could not build its envs:\n{payload}")
        return answers[0][1]

    def _receive(self, connection):
        """A worker's answer: ``(True, result)``, or ``(False, its traceback)``."""
        try:
            status, payload = connection.recv()
        except EOFError:
            raise WorkerDied("a rollout worker died (see its output above)") from None
        return status == "ok", payload

    def _call(self, command: str, *args) -> list:
        """``command`` on every worker, results in worker order. Every answer is read before
        a failure is raised, so the pipes stay in step for the next call."""
        if self._local is not None:
            return [getattr(self._local, command)(*args)]
        self._busy = True  # until every answer is in (an interrupt may cut the wait short)
        for connection in self._connections:
            connection.send((command, args))
        answers = [self._receive(connection) for connection in self._connections]
        self._busy = False
        for ok, payload in answers:
            if not ok:
                raise WorkerError(f"a rollout worker failed:\n{payload}")
        return [payload for _, payload in answers]

    def _in_env_order(self, per_worker: list[list]) -> list:
        flat = [item for items in per_worker for item in items]
        return [flat[i] for i in self.order]

    # --- VecEnv ----------------------------------------------------------------------------
    def reset(self) -> np.ndarray:
        return np.concatenate(self._call("reset"))[self.order]

    def collect(self, n_steps: int, recipe: PolicyRecipe, state_dict: dict,
                normalization: Normalization, first: bool) -> Rollout:
        """One rollout of every env, merged in env order."""
        parts = self._call("collect", n_steps, recipe if first else None, state_dict,
                           normalization)
        merged = {"episodes": [e for part in parts for e in part.episodes],
                  "wall_seconds": max(part.wall_seconds for part in parts)}
        for name in ("observations", "actions", "rewards", "episode_starts", "log_probs",
                     "new_observations"):
            merged[name] = np.concatenate([getattr(p, name) for p in parts], axis=1)[:, self.order]
        for name in ("dones", "last_observations"):
            merged[name] = np.concatenate([getattr(p, name) for p in parts])[self.order]
        # (step, env-in-worker) -> (step, env in env order)
        rank = np.argsort(self.order)  # rank[i]: where the worker-order env i goes
        offsets = np.cumsum([0] + [len(i) for i in self.indices])
        merged["truncated_at"] = np.concatenate(
            [np.column_stack([p.truncated_at[:, 0], rank[offsets[w] + p.truncated_at[:, 1]]])
             for w, p in enumerate(parts)]).astype(np.int64).reshape(-1, 2)
        merged["terminal_observations"] = np.concatenate([p.terminal_observations for p in parts])
        return Rollout(**merged)

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        if indices is not None:
            raise NotImplementedError("WorkerVecEnv.env_method calls every env")
        return self._in_env_order(self._call("env_method", method_name, method_args,
                                             method_kwargs))

    def get_attr(self, attr_name, indices=None):
        if indices is not None:
            raise NotImplementedError("WorkerVecEnv.get_attr reads every env")
        return self._in_env_order(self._call("get_attr", attr_name))

    def set_attr(self, attr_name, value, indices=None):
        raise NotImplementedError("WorkerVecEnv: change envs through env_method")

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * self.num_envs

    def step_async(self, actions):
        raise NotImplementedError("WorkerVecEnv is stepped by its workers: use collect()")

    def step_wait(self):
        raise NotImplementedError("WorkerVecEnv is stepped by its workers: use collect()")

    def seed(self, seed=None):
        return [None] * self.num_envs  # each env is seeded from TrainConfig.seed + its index

    def close(self) -> None:
        if self._local is not None:
            self._local.close()
            self._local = None
            return
        for connection, process in zip(self._connections, self._processes, strict=True):
            if not self._busy:  # a worker in mid-rollout (after an interrupt) is just stopped
                try:
                    connection.send(("close", ()))
                    connection.recv()
                except (OSError, EOFError):
                    pass
                process.join(timeout=10)
            if process.is_alive():
                process.terminate()
                process.join(timeout=10)
            connection.close()
        self._connections, self._processes = [], []
