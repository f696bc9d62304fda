"""``python -m drake_ferl.train``: PPO (stable-baselines3) on the KHR-3HV FERL task.

The defaults are the paper's Table I (``PPOConfig``) on the walking task with w = 0.2.
Each update's samples come from ``--n-envs`` envs dealt to ``--workers`` processes, each
building its own Drake diagrams and stepping them with its own copy of the actor
(``drake_ferl.rollout_workers``). Ctrl-C or SIGTERM saves the model of the last complete
update before exiting; ``--resume RUN_DIR`` continues from it, counting only the steps that
were trained on, and ends where an uninterrupted run would: after the update that reaches the
budget. See ``drake_ferl.runs`` for what the run folder holds.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import shutil
import signal
import sys
import time
from pathlib import Path

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from drake_ferl.cli import UsageError, describe, raise_keyboard_interrupt, run_main, write_csv
from drake_ferl.config import GaitConfig, TrainConfig, load_config, with_overrides
from drake_ferl.policy_io import CONFIG_FILE, MODEL_FILE, NORMALIZATION_FILE
from drake_ferl.runs import (
    PAPER_TIME_STEP,
    PROGRESS_FILE,
    TENSORBOARD_DIR,
    append_command,
    read_state,
    save_model_and_statistics,
    write_run_metadata,
    write_state,
)

PROGRESS_COLUMNS = ("env_steps", "simulated_seconds", "paper_steps", "wall_seconds", "episodes",
                    "mean_episode_reward", "mean_episode_seconds", "mean_forward_speed",
                    "full_length_fraction", "push_force_max", "reached_goal_fraction",
                    "stairs_rise")


def build_vec_env(config: TrainConfig, stats_path: Path | None = None):
    """The (normalised) vector env of a run: ``config.n_envs`` envs in ``config.workers``
    rollout processes (``rollout_workers``); ``stats_path`` resumes its statistics."""
    from stable_baselines3.common.vec_env import VecNormalize

    from drake_ferl.rollout_workers import WorkerVecEnv

    venv = WorkerVecEnv(config, config.workers)
    if stats_path is not None:
        return VecNormalize.load(str(stats_path), venv)
    ppo = config.ppo
    return VecNormalize(venv, norm_obs=ppo.normalize_observations,
                        norm_reward=ppo.normalize_rewards, gamma=ppo.gamma)


def build_model(config: TrainConfig, venv, run_dir: Path):
    from drake_ferl.ppo import RolloutPPO

    ppo = config.ppo
    layers = [ppo.hidden_units] * ppo.hidden_layers
    return RolloutPPO("MlpPolicy", venv, n_steps=config.n_steps, batch_size=ppo.batch_size,
                      learning_rate=ppo.learning_rate, ent_coef=ppo.ent_coef,
                      clip_range=ppo.clip_range, gae_lambda=ppo.gae_lambda, n_epochs=ppo.n_epochs,
                      gamma=ppo.gamma, target_kl=ppo.target_kl, seed=config.seed, device="cpu",
                      verbose=0,
                      tensorboard_log=str(run_dir / TENSORBOARD_DIR),
                      policy_kwargs={"net_arch": {"pi": layers, "vf": layers},
                                     "log_std_init": ppo.log_std_init})


def warm_start_files(config: TrainConfig) -> tuple[Path, Path]:
    """The weights and the observation statistics that ``config.init_from`` names, checked to
    fit this run's observations and networks before anything is written: a run folder's
    ``model.zip`` and ``vecnormalize.pkl`` (SB3's pickles, opened only from folders one
    trusts), or one model ``.zip`` with its statistics beside it, or a slim folder's
    ``policy.pt`` and ``normalization.json`` (safe files; the optimiser's state starts fresh)."""
    from drake_ferl.policy_files import policy_paths
    from drake_ferl.policy_io import normalization_path_for
    from drake_ferl.systems.observer import observation_size

    path = Path(config.init_from)
    model_path = path / MODEL_FILE if path.is_dir() else path
    if path.is_dir() and not model_path.is_file() and policy_paths(path)[0].is_file():
        model_path, stats_path = policy_paths(path)
    else:
        stats_path = normalization_path_for(model_path)
    for required in (model_path, stats_path):
        if not required.is_file():
            raise UsageError(f"init_from {config.init_from}: {required} does not exist")
    state = _warm_start_weights(config, model_path)
    first = state.get("mlp_extractor.policy_net.0.weight")
    if first is None:
        raise UsageError(f"init_from {config.init_from}: {model_path} holds no MlpPolicy")
    num_obs = int(first.shape[1])
    arch = {net: _hidden_widths(state, f"mlp_extractor.{net}_net.") for net in ("policy", "value")}
    expected = observation_size(config.env.include_phase)
    layers = [config.ppo.hidden_units] * config.ppo.hidden_layers
    if num_obs != expected or arch != {"policy": layers, "value": layers}:
        raise UsageError(
            f"init_from {config.init_from} does not fit this run: its model takes {num_obs} "
            f"observations with networks pi {arch['policy']}, vf {arch['value']}; this run "
            f"has {expected} and {layers} for both")
    return model_path, stats_path


def _hidden_widths(state: dict, prefix: str) -> list[int]:
    """The widths of the hidden layers whose weights are ``prefix<index>.weight``."""
    weights = sorted((int(k[len(prefix):].split(".")[0]), v) for k, v in state.items()
                     if k.startswith(prefix) and k.endswith(".weight"))
    return [int(v.shape[0]) for _, v in weights]


def _warm_start_weights(config: TrainConfig, model_path: Path) -> dict:
    """The policy state dict of a warm start's source (SB3 zip or safe policy file)."""
    from drake_ferl.policy_files import RunFolderError, load_state_dict

    if model_path.suffix == ".zip":
        from stable_baselines3 import PPO

        try:
            return PPO.load(model_path, device="cpu").policy.state_dict()
        except Exception as error:  # zip, pickle and torch errors alike
            raise UsageError(f"init_from {config.init_from}: {model_path} is unreadable: "
                             f"{error}") from None
    try:
        state = load_state_dict(model_path)
    except RunFolderError as error:
        raise UsageError(f"init_from {config.init_from}: {error}") from None
    if not any(k.startswith("mlp_extractor.value_net.") for k in state):
        raise UsageError(f"init_from {config.init_from}: {model_path} holds the actor only "
                         "(written before 2026-12-17), and a warm start needs the critic too; "
                         "rewrite it from the folder's model.zip with python -m "
                         "drake_ferl.convert_run --overwrite")
    return state


def warm_start(config: TrainConfig, run_dir: Path):
    """A new model and vector env whose weights and observation statistics come from
    ``config.init_from``; everything else (rewards, pushes, PPO settings) is this run's."""
    from stable_baselines3.common.vec_env import VecNormalize

    from drake_ferl.policy_files import Normalizer, RunFolderError, load_state_dict

    model_path, stats_path = warm_start_files(config)
    venv = build_vec_env(config)
    try:
        if model_path.suffix == ".zip":
            loaded = VecNormalize.load(str(stats_path), venv.venv)
            model = build_model(config, loaded, run_dir)
            model.set_parameters(str(model_path), exact_match=True, device="cpu")
        else:
            loaded = venv
            Normalizer.load(stats_path).apply_to(loaded)
            model = build_model(config, loaded, run_dir)
            model.policy.load_state_dict(load_state_dict(model_path), strict=True)
    except (RuntimeError, ValueError, KeyError, AssertionError, RunFolderError) as error:
        venv.close()
        raise UsageError(f"init_from {config.init_from}: it does not fit this run's "
                         f"observations or networks ({error})") from None
    loaded.training = True
    loaded.norm_obs, loaded.norm_reward = (config.ppo.normalize_observations,
                                           config.ppo.normalize_rewards)
    return loaded, model


class TrainingMonitor(BaseCallback):
    """Progress bar, learning-curve CSV per PPO update, and periodic checkpoints."""

    def __init__(self, run_dir: Path, config: TrainConfig, venv, rows: list[dict],
                 state: dict) -> None:
        super().__init__()
        self.run_dir, self.config, self.venv = run_dir, config, venv
        self.rows = rows
        self.wall_offset = float(state.get("wall_seconds", 0.0))
        pushes, curriculum = config.env.perturbation, config.push_curriculum
        self.push_force_max = math.nan  # the strongest push now sampled (nan: no pushes)
        if curriculum.enabled:
            self.push_force_max = float(state.get("push_force_max", curriculum.start_force_max))
        elif pushes.enabled:
            self.push_force_max = pushes.force_max
        stairs = config.stairs_curriculum
        self.stairs_rise = math.nan  # the step height now trained on (nan: flat ground)
        if stairs.enabled:
            self.stairs_rise = float(state.get("stairs_rise", stairs.start_rise))
        elif config.env.task == "stairs":
            self.stairs_rise = config.scenario.sim.stairs.rise
        self.period = config.scenario.sim.control_period
        self.has_goal = config.env.goal_x(config.scenario.sim) is not None
        self.episodes: list[tuple[float, float, float, bool]] = []
        self.recent: list[float] = []
        self.next_checkpoint = 0
        self.trained_steps = 0  # env steps of the updates done (set after each update)
        self.bar = None
        self.start_steps = 0
        self.start_wall = 0.0

    def _on_training_start(self) -> None:
        from tqdm import tqdm

        self.start_steps = self.trained_steps = self.num_timesteps = self.model.num_timesteps
        self.start_wall = time.perf_counter()
        every = self.config.checkpoint_every
        self.next_checkpoint = (self.num_timesteps // every + 1) * every
        self.bar = tqdm(total=self.config.timesteps, initial=self.num_timesteps,
                        unit="step", dynamic_ncols=True,
                        mininterval=0.5 if sys.stderr.isatty() else 30.0)

    def apply_curricula(self) -> None:
        """Give the envs the curricula's current push ceiling and step height. Called before
        ``learn``, whose first reset then starts the first episode with them."""
        if self.config.push_curriculum.enabled:
            self.venv.env_method("set_push_force_max", self.push_force_max)
        if self.config.stairs_curriculum.enabled:
            self.venv.env_method("set_stairs_rise", self.stairs_rise)

    def _on_rollout_start(self) -> None:
        # One torch thread while the envs step (policy inference is tiny), all of them for
        # the PPO update: two threads halve Table I's update time here.
        import torch

        torch.set_num_threads(1)

    def wall(self) -> float:
        return self.wall_offset + time.perf_counter() - self.start_wall

    def _on_step(self) -> bool:
        return True  # RolloutPPO reports once per rollout, in _on_rollout_end

    def _on_rollout_end(self) -> None:
        """Take in the rollout's finished episodes and move the bar; then the update."""
        import torch

        rollout = self.locals["rollout"]
        for episode in rollout.episodes:
            seconds = episode["l"] * self.period
            self.episodes.append((episode["r"], seconds, episode["x"] / seconds,
                                  episode["reached_goal"]))
            self.recent = (self.recent + [episode["r"]])[-20:]
        steps = self.model.num_timesteps
        self.bar.update(steps - self.bar.n)
        rate = (steps - self.start_steps) / max(
            time.perf_counter() - self.start_wall, 1e-9)
        reward = np.mean(self.recent) if self.recent else float("nan")
        curriculum = (f", pushes <= {self.push_force_max:.0f} N"
                      if self.config.push_curriculum.enabled else "")
        if self.config.stairs_curriculum.enabled:
            curriculum += f", rise {1000 * self.stairs_rise:.1f} mm"
        self.bar.set_postfix_str(
            f"sim {steps * self.period:,.0f} s, ep reward {reward:.0f}, "
            f"{rate:,.0f} steps/s{curriculum}")
        torch.set_num_threads(self.config.ppo.torch_threads)

    def on_update_end(self) -> None:
        """After each PPO update (``RolloutPPO.update_listeners``): the learning-curve row of
        the rollout it trained on, the curricula, and the checkpoints, all counting the steps
        trained on so far."""
        steps = self.num_timesteps = self.trained_steps = self.model.num_timesteps
        sim_s = steps * self.period
        full = self.config.env.episode_seconds - 1e-6
        goal = math.nan
        if self.episodes:
            rewards, seconds, speeds, reached = (np.array(c) for c in zip(*self.episodes,
                                                                            strict=True))
            row_stats = (len(rewards), rewards.mean(), seconds.mean(), speeds.mean(),
                         float(np.mean(seconds >= full)))
            if self.has_goal:
                goal = float(np.mean(reached))
        else:
            row_stats = (0, math.nan, math.nan, math.nan, math.nan)
        self.rows.append(dict(zip(PROGRESS_COLUMNS, (
            steps, sim_s, sim_s / PAPER_TIME_STEP, self.wall(), *row_stats,
            self.push_force_max, goal, self.stairs_rise), strict=True)))
        self.episodes = []
        self._advance_curriculum(row_stats[4])
        self._advance_stairs(goal)
        write_progress(self.run_dir, self.rows)
        # Numbered, but not at the budget's end: train() saves that checkpoint after learn.
        numbered = self.next_checkpoint <= steps < self.config.timesteps
        if numbered:
            while self.next_checkpoint <= steps:
                self.next_checkpoint += self.config.checkpoint_every
        self.checkpoint(numbered=numbered)

    def _advance_curriculum(self, full_length_fraction: float) -> None:
        """Raise the push ceiling by one step after an update the policy coped with."""
        curriculum = self.config.push_curriculum
        ceiling = self.config.env.perturbation.force_max
        if (curriculum.enabled and full_length_fraction >= curriculum.promote_at
                and self.push_force_max < ceiling):
            self.push_force_max = min(self.push_force_max + curriculum.step, ceiling)
            self.venv.env_method("set_push_force_max", self.push_force_max)

    def _advance_stairs(self, reached_goal_fraction: float) -> None:
        """Raise the steps by one increment after an update in which enough episodes climbed."""
        curriculum = self.config.stairs_curriculum
        ceiling = self.config.scenario.sim.stairs.rise
        if (curriculum.enabled and reached_goal_fraction >= curriculum.promote_at
                and self.stairs_rise < ceiling):
            self.stairs_rise = min(self.stairs_rise + curriculum.step, ceiling)
            self.venv.env_method("set_stairs_rise", self.stairs_rise)

    def state(self, finished: bool) -> dict:
        state = {"env_steps": self.num_timesteps, "wall_seconds": self.wall(),
                 "finished": finished}
        if self.config.push_curriculum.enabled:
            state["push_force_max"] = self.push_force_max
        if self.config.stairs_curriculum.enabled:
            state["stairs_rise"] = self.stairs_rise
        return state

    def checkpoint(self, numbered: bool) -> Path:
        path = save_model_and_statistics(
            self.model, self.venv, self.run_dir,
            self.num_timesteps if numbered else None)
        write_state(self.run_dir, self.state(finished=False))
        return path

    def _on_training_end(self) -> None:
        self.bar.close()


def write_progress(run_dir: Path, rows: list[dict]) -> None:
    write_csv(run_dir / PROGRESS_FILE, {c: [r[c] for r in rows] for c in PROGRESS_COLUMNS})


def read_progress(run_dir: Path) -> list[dict]:
    path = run_dir / PROGRESS_FILE
    if not path.exists() or path.stat().st_size == 0:
        return []
    table = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True))
    names = table.dtype.names  # a run from before a column existed gets nan in it
    return [{c: float(row[c]) if c in names else math.nan for c in PROGRESS_COLUMNS}
            for row in table]


def _parser() -> argparse.ArgumentParser:
    d = TrainConfig()
    p = argparse.ArgumentParser(prog="python -m drake_ferl.train", description=describe(__doc__))
    p.add_argument("--task", choices=("walk", "stairs"), help=f"default {d.env.task}")
    p.add_argument("--weight", type=float,
                   help=f"RL weight w in [0, 1] (default {d.scenario.control.weight})")
    p.add_argument("--no-reference", action="store_true", help="plain RL: no reference gait")
    p.add_argument("--perturb", action="store_true", help="the paper's random pushes, on")
    p.add_argument("--timesteps", type=int, help=f"env steps in all (default {d.timesteps:,})")
    p.add_argument("--n-envs", type=int, help=f"envs that collect each update (default {d.n_envs})")
    p.add_argument("--workers", type=int,
                   help=f"rollout processes the envs are dealt to; 1: this process "
                        f"(default {d.workers})")
    p.add_argument("--seed", type=int, help=f"default {d.seed}")
    p.add_argument("--gait", type=Path, metavar="FILE.yaml", help="reference gait parameters")
    p.add_argument("--config", type=Path, metavar="FILE.yaml",
                   help="a TrainConfig YAML (any subset of its fields); flags override it")
    p.add_argument("--run-dir", type=Path, help="default runs/<task>-<variant>-seed<seed>")
    p.add_argument("--resume", type=Path, metavar="RUN_DIR", help="continue an interrupted run")
    p.add_argument("--init-from", metavar="RUN_DIR",
                   help="warm start a new run from a trained run folder (or model .zip)")
    p.add_argument("--force", action="store_true", help="overwrite an existing run folder")
    return p


def resolve_config(args: argparse.Namespace) -> TrainConfig:
    """TrainConfig from the defaults, then --config, then the flags."""
    config = load_config(TrainConfig, args.config) if args.config else TrainConfig()
    if args.weight is not None and not 0.0 <= args.weight <= 1.0:
        raise UsageError(f"--weight must be in [0, 1], got {args.weight}")
    if args.timesteps is not None and args.timesteps <= 0:
        raise UsageError(f"--timesteps must be > 0, got {args.timesteps}")
    return with_training_settings(
        config, weight=args.weight, reference=False if args.no_reference else None,
        gait=args.gait, perturb=args.perturb, task=args.task, timesteps=args.timesteps,
        n_envs=args.n_envs, workers=args.workers, seed=args.seed, init_from=args.init_from)


def with_training_settings(config: TrainConfig, *, weight: float | None = None,
                           reference: bool | None = None, gait: str | Path | None = None,
                           perturb: bool = False, task: str | None = None,
                           timesteps: int | None = None, n_envs: int | None = None,
                           workers: int | None = None, seed: int | None = None,
                           init_from: str | None = None) -> TrainConfig:
    """``config`` with train's flag-level settings applied (None: keep the config's): the one
    place both ``train``'s flags and the sweep's grid entries go through."""
    scenario = config.scenario
    control = with_overrides(scenario.control, weight=weight, reference=reference)
    gait_config = load_config(GaitConfig, gait) if gait else scenario.gait
    perturbation = (with_overrides(config.env.perturbation, enabled=True) if perturb
                    else config.env.perturbation)
    env = with_overrides(config.env, task=task, perturbation=perturbation)
    return with_overrides(
        config, scenario=dataclasses.replace(scenario, control=control, gait=gait_config),
        env=env, timesteps=timesteps, n_envs=n_envs, workers=workers, seed=seed,
        init_from=init_from)


def config_from_command(argv: list[str]) -> TrainConfig:
    """The TrainConfig that ``python -m drake_ferl.train ARGV`` (not --resume) trains with."""
    return resolve_config(_parser().parse_args(argv))


def default_run_dir(config: TrainConfig) -> Path:
    control = config.scenario.control
    variant = f"ferl-w{control.weight:g}" if control.reference else "plain"
    push = "-perturb" if config.env.perturbation.enabled else ""
    return Path("runs") / f"{config.env.task}-{variant}{push}-seed{config.seed}"


def _train(args: argparse.Namespace) -> int:
    if args.resume is not None:
        run_dir = args.resume
        if not (run_dir / CONFIG_FILE).is_file():
            raise UsageError(f"cannot resume {run_dir}: it has no {CONFIG_FILE}")
        for name in (MODEL_FILE, NORMALIZATION_FILE):
            if not (run_dir / name).is_file():
                raise UsageError(f"cannot resume {run_dir}: it has no {name}")
        config = load_config(TrainConfig, run_dir / CONFIG_FILE)
        if args.timesteps is not None:
            if args.timesteps <= 0:
                raise UsageError(f"--timesteps must be > 0, got {args.timesteps}")
            config = with_overrides(config, timesteps=args.timesteps)
        if args.workers is not None:  # the layout only: the samples stay the same
            config = with_overrides(config, workers=args.workers)
        append_command(run_dir, args.argv)
    else:
        config = resolve_config(args)
        if config.init_from:
            warm_start_files(config)  # a bad source fails before the run folder is made
        run_dir = args.run_dir or default_run_dir(config)
        if run_dir.exists() and any(run_dir.iterdir()):
            if not args.force:
                raise UsageError(f"run folder {run_dir} already exists; pass --force to "
                                 f"overwrite it or --resume {run_dir} to continue it")
            shutil.rmtree(run_dir)
        write_run_metadata(run_dir, config, args.argv)
    return train(config, run_dir, resume=args.resume is not None)


def train(config: TrainConfig, run_dir: Path, resume: bool = False) -> int:
    """Train (or continue training) into ``run_dir``. Returns 0, or 130 when interrupted."""
    import torch

    from drake_ferl.ppo import RolloutPPO
    from drake_ferl.rollout_workers import WORKER_DIED_EXIT, WorkerDied

    torch.set_num_threads(config.ppo.torch_threads)
    state = read_state(run_dir) if resume else {}
    rows = read_progress(run_dir) if resume else []
    if resume:
        venv = build_vec_env(config, run_dir / NORMALIZATION_FILE)
        model = RolloutPPO.load(run_dir / MODEL_FILE, env=venv, device="cpu",
                         tensorboard_log=str(run_dir / TENSORBOARD_DIR))
    elif config.init_from:
        venv, model = warm_start(config, run_dir)
    else:
        venv = build_vec_env(config)
        model = build_model(config, venv, run_dir)
    done = model.num_timesteps
    remaining = config.timesteps - done
    if remaining <= 0:
        print(f"{run_dir} has already trained {done:,} of {config.timesteps:,} steps")
        venv.close()
        return 0
    monitor = TrainingMonitor(run_dir, config, venv, rows, state)
    model.update_listeners.append(monitor.on_update_end)
    trained_before = model.num_timesteps
    monitor.apply_curricula()
    previous = signal.signal(signal.SIGTERM, raise_keyboard_interrupt)
    interrupted = died = False
    try:
        model.learn(remaining, callback=monitor, reset_num_timesteps=not resume,
                    tb_log_name="ppo")
    except KeyboardInterrupt:
        interrupted = True
    except WorkerDied as error:  # the last update's checkpoint stands; the run resumes from it
        print(f"{error}", file=sys.stderr)
        interrupted = died = True
    finally:
        signal.signal(signal.SIGTERM, previous)
        if monitor.bar is not None:
            monitor.bar.close()
    # A rollout cut off by the interrupt was never trained on: count only the updates' steps.
    model.num_timesteps = monitor.num_timesteps = max(monitor.trained_steps, trained_before)
    path = monitor.checkpoint(numbered=True)
    write_state(run_dir, monitor.state(finished=not interrupted))
    venv.close()
    if interrupted:
        print(f"{'stopped' if died else 'interrupted'} at {model.num_timesteps:,} steps; "
              f"checkpoint {path}. Continue with: python -m drake_ferl.train --resume {run_dir}",
              file=sys.stderr)
        return WORKER_DIED_EXIT if died else 130
    sim_s = model.num_timesteps * config.scenario.sim.control_period
    print(f"trained {model.num_timesteps:,} env steps ({sim_s:,.0f} s simulated, "
          f"{sim_s / PAPER_TIME_STEP / 1e6:.2f} M paper steps) in {monitor.wall() / 60:.1f} min; "
          f"run folder {run_dir}")
    return 0



def main(argv: list[str] | None = None) -> int:
    return run_main(_train, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
