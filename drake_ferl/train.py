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
import shutil
import signal
import sys
from pathlib import Path

from drake_ferl.cli import UsageError, describe, raise_keyboard_interrupt, run_main
from drake_ferl.config import GaitConfig, TrainConfig
from drake_ferl.config_io import load_config, with_overrides
from drake_ferl.policy_io import CONFIG_FILE, MODEL_FILE, NORMALIZATION_FILE
from drake_ferl.runs import (
    PAPER_TIME_STEP,
    TENSORBOARD_DIR,
    append_command,
    read_progress,
    read_state,
    write_run_metadata,
    write_state,
)
from drake_ferl.training_callbacks import training_callbacks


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
    policy, mirror_kwargs = _policy_class(config)
    model = RolloutPPO(policy, venv, n_steps=config.n_steps, batch_size=ppo.batch_size,
                      learning_rate=ppo.learning_rate, ent_coef=ppo.ent_coef,
                      clip_range=ppo.clip_range, gae_lambda=ppo.gae_lambda, n_epochs=ppo.n_epochs,
                      gamma=ppo.gamma, target_kl=ppo.target_kl, seed=config.seed, device="cpu",
                      verbose=0,
                      tensorboard_log=str(run_dir / TENSORBOARD_DIR),
                      policy_kwargs={"net_arch": {"pi": layers, "vf": layers},
                                     "log_std_init": ppo.log_std_init, **mirror_kwargs})
    return model


def _policy_class(config: TrainConfig) -> tuple:
    """SB3's MlpPolicy, or the symmetric one with its mirror maps (``ppo.symmetric_policy``)."""
    if not config.ppo.symmetric_policy:
        return "MlpPolicy", {}
    from drake_ferl.mirror import joint_mirror
    from drake_ferl.robot import load_robot
    from drake_ferl.symmetric_policy import SymmetricActorCriticPolicy, mirror_spec

    return SymmetricActorCriticPolicy, {
        "observation_mirror": mirror_spec(_observation_mirror(config)),
        "action_mirror": mirror_spec(joint_mirror(load_robot(config.scenario.sim.sdf_path)))}


def _observation_mirror(config: TrainConfig):
    from drake_ferl.mirror import observation_mirror
    from drake_ferl.robot import load_robot

    return observation_mirror(load_robot(config.scenario.sim.sdf_path), config.env.include_phase)


def warm_start_files(config: TrainConfig) -> tuple[Path, Path]:
    """The weights and the observation statistics that ``config.init_from`` names, checked to
    fit this run's observations and networks before anything is written: a run folder's
    ``model.zip`` and ``vecnormalize.pkl`` (SB3's pickles, opened only from folders one
    trusts), or one model ``.zip`` with its statistics beside it, or a slim folder's
    ``policy.pt`` and ``normalization.json`` (safe files; the optimiser's state starts fresh).
    A source without the phase observation may start a run with it (``grow_observations``)."""
    from drake_ferl.policy_files import policy_paths
    from drake_ferl.policy_io import normalization_path_for, safe_files_for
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
    if num_obs == observation_size(False) < expected and model_path.suffix == ".zip":
        # Growing by the phase observation: the weights are padded (warm_start), which goes
        # through the safe files that stand beside every SB3 model train writes.
        model_path, stats_path = safe_files_for(model_path)
        for required in (model_path, stats_path):
            if not required.is_file():
                raise UsageError(f"init_from {config.init_from}: adding the phase observation "
                                 f"needs {required}, which does not exist")
        num_obs = int(_warm_start_weights(config, model_path)[
            "mlp_extractor.policy_net.0.weight"].shape[1])
    if num_obs not in (expected, observation_size(False)) \
            or arch != {"policy": layers, "value": layers}:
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
    ``config.init_from``; everything else (rewards, pushes, PPO settings) is this run's. When
    the source trained with another weight w, its action head is rescaled so that the
    corrections w * a start out as the source's (``keep_commands``)."""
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
            statistics, state = Normalizer.load(stats_path), load_state_dict(model_path)
            extra = loaded.obs_rms.mean.size - statistics.mean.size
            if extra > 0:
                statistics, state = grow_observations(statistics, state, extra)
            statistics.apply_to(loaded)
            model = build_model(config, loaded, run_dir)
            model.policy.load_state_dict(state, strict=True)
    except (RuntimeError, ValueError, KeyError, AssertionError, RunFolderError) as error:
        venv.close()
        raise UsageError(f"init_from {config.init_from}: it does not fit this run's "
                         f"observations or networks ({error})") from None
    source, target = _source_action_weight(config, model_path), config.scenario.control.action_weight
    if source > 0 and target > 0 and source != target:
        keep_commands(model.policy, source / target)
    if config.init_reset_std:
        import torch

        with torch.no_grad():
            model.policy.log_std.fill_(config.ppo.log_std_init)
    if config.ppo.symmetric_policy:
        from drake_ferl.symmetric_policy import symmetrized_statistics

        rms = loaded.obs_rms
        rms.mean, rms.var = symmetrized_statistics(rms.mean, rms.var, _observation_mirror(config))
    # A symmetric policy's statistics stay as symmetrized (symmetric_policy); VecNormalize
    # would otherwise move them at every reset and update (and the reward scale with them).
    loaded.training = not config.ppo.symmetric_policy
    loaded.norm_obs, loaded.norm_reward = (config.ppo.normalize_observations,
                                           config.ppo.normalize_rewards)
    return loaded, model


def grow_observations(statistics, state: dict, extra: int):
    """The statistics and policy state of a source with ``extra`` more observations appended
    (the phase features): the new inputs get zero weights in both networks' first layers, so
    the actions and values start out as the source's whatever they read, and statistics of
    mean 0 and variance 1 (the phase's sin and cos have mean 0 and variance 1/2)."""
    import dataclasses

    import numpy as np
    import torch

    grown = dict(state)
    for net in ("policy", "value"):
        key = f"mlp_extractor.{net}_net.0.weight"
        weight = state[key]
        grown[key] = torch.cat([weight, torch.zeros(weight.shape[0], extra, dtype=weight.dtype)],
                               dim=1)
    statistics = dataclasses.replace(statistics,
                                     mean=np.concatenate([statistics.mean, np.zeros(extra)]),
                                     var=np.concatenate([statistics.var, np.ones(extra)]))
    return statistics, grown


def _source_action_weight(config: TrainConfig, model_path: Path) -> float:
    """The weight on the actions that the warm start's source trained with (its folder's
    config.yaml; 1 for plain RL), or this run's own when the source has no config beside it."""
    for folder in (model_path.parent, model_path.parent.parent):  # a run, or its checkpoints/
        if (folder / CONFIG_FILE).is_file():
            return load_config(TrainConfig, folder / CONFIG_FILE).scenario.control.action_weight
    return config.scenario.control.action_weight


def keep_commands(policy, ratio: float) -> None:
    """Scale a Gaussian MlpPolicy's action head so that ``ratio`` times its actions has the
    distribution the old head's actions had: the mean layer by ``ratio``, the log std by
    log(ratio). A warm start from a run of weight w_source into one of weight w uses
    ratio = w_source / w, so that w * a, the correction on the reference, starts out the same
    (the clip to the action bounds aside) instead of jumping by w / w_source."""
    import math

    import torch

    if not ratio > 0:
        raise ValueError(f"keep_commands needs ratio > 0, got {ratio}")
    with torch.no_grad():
        policy.action_net.weight.mul_(ratio)
        policy.action_net.bias.mul_(ratio)
        policy.log_std.add_(math.log(ratio))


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
        venv.training = not config.ppo.symmetric_policy  # see warm_start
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
    callbacks, curve, checkpoints = training_callbacks(run_dir, config, venv, rows, state)
    model.update_listeners.append(callbacks.on_update_end)
    trained_before = model.num_timesteps
    callbacks.before_learning()
    previous = signal.signal(signal.SIGTERM, raise_keyboard_interrupt)
    interrupted = died = False
    try:
        model.learn(remaining, callback=callbacks, reset_num_timesteps=not resume,
                    tb_log_name="ppo")
    except KeyboardInterrupt:
        interrupted = True
    except WorkerDied as error:  # the last update's checkpoint stands; the run resumes from it
        print(f"{error}", file=sys.stderr)
        interrupted = died = True
    finally:
        signal.signal(signal.SIGTERM, previous)
        curve.close()
    # A rollout cut off by the interrupt was never trained on: count only the updates' steps.
    model.num_timesteps = checkpoints.num_timesteps = max(checkpoints.trained_steps, trained_before)
    path = checkpoints.save(numbered=True)
    write_state(run_dir, checkpoints.state(finished=not interrupted))
    venv.close()
    if interrupted:
        print(f"{'stopped' if died else 'interrupted'} at {model.num_timesteps:,} steps; "
              f"checkpoint {path}. Continue with: python -m drake_ferl.train --resume {run_dir}",
              file=sys.stderr)
        return WORKER_DIED_EXIT if died else 130
    sim_s = model.num_timesteps * config.scenario.sim.control_period
    print(f"trained {model.num_timesteps:,} env steps ({sim_s:,.0f} s simulated, "
          f"{sim_s / PAPER_TIME_STEP / 1e6:.2f} M paper steps) in {curve.clock.seconds() / 60:.1f} min; "
          f"run folder {run_dir}")
    return 0



def main(argv: list[str] | None = None) -> int:
    return run_main(_train, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
