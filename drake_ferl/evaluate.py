"""``python -m drake_ferl.evaluate``: run a trained policy (or the reference alone) in the
closed-loop Drake diagram, episode by episode, and summarise what it did.

The policy runs as the diagram's PolicySystem with the run's saved observation
normalisation, not through the training env. Episode i uses seed ``--seed + i`` for its
pushes and initial-state noise, drawn in the same order as the env draws them.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from drake_ferl.cli import (
    TORQUE_SPEED_SERVO_HELP,
    UsageError,
    check_writable_outputs,
    describe,
    require_at_least,
    run_main,
    write_json,
)
from drake_ferl.config import (
    EnvConfig,
    GaitConfig,
    PerturbationConfig,
    Scenario,
    StairsConfig,
    StairsPlanConfig,
    TrainConfig,
)
from drake_ferl.config_io import ConfigError, atomic_write_text, from_dict, load_config, with_overrides
from drake_ferl.diagram import build_closed_loop
from drake_ferl.env import episode_pushes
from drake_ferl.rollout import Rollout, episode_rules
from drake_ferl.systems.pusher import Push
from drake_ferl.terrain import tread_of


def last_push_before(pushes: Sequence[Push], fall_time: float | None) -> dict | None:
    """The last push that began before a fall, as a record (None: no fall, or no push before
    it): which push felled a walker under the paper's schedule, and how long it fought."""
    if fall_time is None:
        return None
    before = [p for p in pushes if p.time <= fall_time]
    if not before:
        return None
    push = max(before, key=lambda p: p.time)
    return {"time": float(push.time), "seconds_before_fall": float(fall_time - push.time),
            "force": [float(f) for f in push.force],
            "magnitude": float(np.linalg.norm(push.force))}


EPISODE_KEYS = ("survival_time", "fell", "distance_x", "lateral_drift", "mean_vx", "return")


@dataclasses.dataclass(frozen=True)
class EvaluateConfig:
    episodes: int = 10
    seed: int = 1000  # episode i uses seed + i; training seeds its envs from 0 up


def evaluate_episodes(scenario: Scenario, env: EnvConfig, *, policy=None,
                      include_phase: bool = False, episodes: int, seed: int,
                      html: Path | None = None) -> dict:
    """Run ``episodes`` closed-loop episodes; returns the JSON-ready summary."""
    meshcat = None
    if html is not None:
        from drake_ferl.viewer import start_meshcat

        meshcat = start_meshcat()
    ferl = build_closed_loop(scenario, policy, include_phase=include_phase,
                             include_pusher=env.perturbation.enabled, meshcat=meshcat)
    rollout = Rollout(ferl)
    rules = episode_rules(env, scenario.sim)
    records = []
    for i in range(episodes):
        rng = np.random.default_rng(seed + i)
        pushes = episode_pushes(rng, env, scenario.gait.period)
        rollout.reset(rng, pushes)
        if meshcat is not None and i == 0:
            ferl.visualizer.StartRecording()
        result = rollout.run(env.episode_seconds, stop_on_fall=True, rules=rules)
        if meshcat is not None and i == 0:
            ferl.visualizer.StopRecording()
            ferl.visualizer.PublishRecording()
            atomic_write_text(html, meshcat.StaticHtml())
        if env.task == "stairs":
            stairs = scenario.sim.stairs
            # the landing at the flight's end (the top, or the ground going down), and the
            # risers passed
            extra = {"reached_top": bool(result.max_x >= stairs.success_x),
                     "steps_climbed": int(tread_of(result.max_x, stairs))}
        else:
            extra = {}
        records.append({
            "seed": seed + i, **extra,
            "survival_time": result.fall_time if result.fell else result.seconds_simulated,
            "fell": result.fell, "distance_x": result.distance_x,
            "lateral_drift": result.lateral_drift, "mean_vx": result.mean_vx,
            "return": result.episode_return, "reward_terms": result.reward_terms,
            "pushes": len(pushes), "impulse_total": float(sum(p.impulse for p in pushes)),
            "last_push_before_fall": last_push_before(pushes, result.fall_time if result.fell else None),
            **({"simulator_error": result.simulator_error} if result.simulator_error else {})})
    mean = {k: float(np.mean([r[k] for r in records])) for k in EPISODE_KEYS}
    terms = sorted({t for r in records for t in r["reward_terms"]})
    mean["reward_terms"] = {t: float(np.mean([r["reward_terms"].get(t, 0.0) for r in records]))
                            for t in terms}
    mean["survived_fraction"] = float(np.mean([not r["fell"] for r in records]))
    if env.task == "stairs":
        mean["reached_top_fraction"] = float(np.mean([r["reached_top"] for r in records]))
        mean["steps_climbed"] = float(np.mean([r["steps_climbed"] for r in records]))
    return {"episodes": records, "mean": mean,
            "settings": {"episodes": episodes, "seed": seed, "episode_seconds": env.episode_seconds,
                         "perturbation": dataclasses.asdict(env.perturbation),
                         "weight": scenario.control.weight, "reference": scenario.control.reference,
                         "task": env.task, "reward": env.reward,
                         **({"stairs_rise": scenario.sim.stairs.rise,
                             "stairs_direction": scenario.sim.stairs.direction}
                            if env.task == "stairs" else {}),
                         **({"stairs_plan": dataclasses.asdict(scenario.control.stairs_plan)}
                            if scenario.control.stairs_plan.enabled else {}),
                         **({"servo_torque_speed": True}
                            if scenario.sim.servo_torque_speed else {})}}


def _parser() -> argparse.ArgumentParser:
    d = EvaluateConfig()
    p = argparse.ArgumentParser(prog="python -m drake_ferl.evaluate", description=describe(__doc__))
    p.add_argument("run_dir", type=Path, nargs="?", metavar="RUN_DIR", help="a training run folder")
    p.add_argument("--reference-only", action="store_true",
                   help="evaluate the reference gait alone (w = 0) instead of a policy")
    p.add_argument("--gait", type=Path, metavar="FILE.yaml", help="with --reference-only: the gait")
    p.add_argument("--capture-step", action="store_true",
                   help="with --reference-only: its capture-point-foothold variant")
    p.add_argument("--stairs-plan", type=Path, metavar="PLAN.yaml",
                   help="with --reference-only: follow this stairs plan (a control.stairs_plan "
                        "YAML, e.g. drake_ferl/configs/stairs_reference_plan.yaml)")
    p.add_argument("--model", type=Path, help="a checkpoint (default: RUN_DIR/model.zip)")
    p.add_argument("--checkpoints", action="store_true",
                   help="evaluate every checkpoint of RUN_DIR (one line each) instead of the model")
    p.add_argument("--episodes", type=int, help=f"default {d.episodes}")
    p.add_argument("--seed", type=int, help=f"seed of the first episode (default {d.seed})")
    p.add_argument("--perturb", action="store_true", help="the paper's random pushes, on")
    p.add_argument("--force-range", type=float, nargs=2, metavar=("MIN", "MAX"),
                   help="push forces [N] (implies --perturb; default the paper's 10 300)")
    p.add_argument("--task", choices=("walk", "stairs"), help="with --reference-only (default walk)")
    p.add_argument("--rise", type=float, metavar="M",
                   help="on the stairs task: the steps' height [m] (default the task's, "
                        f"{StairsConfig().rise})")
    p.add_argument("--descend", action="store_true",
                   help="on the stairs task: the same flight going down (from a platform)")
    p.add_argument("--torque-speed-servo", action="store_true", help=TORQUE_SPEED_SERVO_HELP)
    p.add_argument("--html", type=Path, help="Meshcat replay of the first episode")
    p.add_argument("--json", type=Path, help="write the per-episode records and their means")
    return p


def _evaluate(args: argparse.Namespace) -> int:
    settings = with_overrides(EvaluateConfig(), episodes=args.episodes, seed=args.seed)
    require_at_least(settings.episodes, 1, "--episodes")
    require_at_least(settings.seed, 0, "--seed")
    check_writable_outputs(args.json, args.html)
    if (args.run_dir is None) == (not args.reference_only):
        raise UsageError("give either RUN_DIR or --reference-only")
    policy, include_phase = None, False
    if args.capture_step and not args.reference_only:
        raise UsageError("--capture-step goes with --reference-only (a run folder's policy "
                         "walks on its own config's reference)")
    if args.stairs_plan is not None and not args.reference_only:
        raise UsageError("--stairs-plan goes with --reference-only (a run folder's policy "
                         "walks on its own config's reference)")
    if args.reference_only:
        scenario = reference_scenario(args.gait, args.capture_step, args.stairs_plan)
        env = with_overrides(EnvConfig(), task=args.task)
    elif args.checkpoints:
        if args.rise is not None or args.descend or args.torque_speed_servo:
            raise UsageError("--rise, --descend and --torque-speed-servo do not go with "
                             "--checkpoints")
        return _evaluate_checkpoints(args, settings)
    else:
        from drake_ferl.policy_io import load_policy

        loaded = load_policy(args.run_dir, args.model)
        policy, include_phase, scenario = loaded.act, loaded.include_phase, loaded.scenario
        env = run_env_config(args.run_dir, perturb=False)
    scenario = scenario_for_task(scenario, env.task)
    if args.rise is not None or args.descend:
        scenario = with_stairs(scenario, env.task, args.rise, "down" if args.descend else None)
    env = with_pushes(env, args.perturb, args.force_range)
    scenario = on_torque_speed_servo(scenario, args.torque_speed_servo)
    summary = evaluate_episodes(scenario, env, policy=policy, include_phase=include_phase,
                                episodes=settings.episodes, seed=settings.seed, html=args.html)
    summary["settings"]["run_dir"] = str(args.run_dir) if args.run_dir else "reference-only"
    _print(summary)
    if args.json:
        write_json(args.json, summary)
        print(f"wrote {args.json}")
    if args.html:
        print(f"wrote {args.html}")
    return 0


def evaluate_checkpoints(run_dir: Path, env: EnvConfig, *, episodes: int, seed: int,
                      min_steps: int = 0, max_steps: int | None = None,
                      verbose: bool = True) -> list[dict]:
    """Evaluate every numbered checkpoint of ``run_dir`` from ``min_steps`` env steps on (up
    to ``max_steps``, None: all): one row each, oldest first."""
    from drake_ferl.policy_files import policy_paths
    from drake_ferl.policy_io import checkpoint_steps, load_policy
    from drake_ferl.runs import CHECKPOINT_DIR

    folder = Path(run_dir) / CHECKPOINT_DIR
    saved = {checkpoint_steps(p) for pattern in ("model_*.zip", "policy_*.pt")
             for p in folder.glob(pattern)} - {None}
    paths = [policy_paths(folder, steps)[0] for steps in sorted(saved)
             if steps >= min_steps and (max_steps is None or steps <= max_steps)]
    if not paths:
        raise UsageError(f"run folder {run_dir} has no checkpoints"
                         + (f" from {min_steps:,} env steps on" if min_steps else "")
                         + (f" up to {max_steps:,} env steps" if max_steps is not None else ""))
    table = []
    if verbose:
        print(f"{'env steps':>10} {'survived':>8} {'vx [m/s]':>8} {'drift [m]':>9} "
              f"{'max drift':>9} {'return':>8}" + (f" {'top':>5}" if env.task == "stairs" else ""))
    for path in paths:
        loaded = load_policy(run_dir, path)
        summary = evaluate_episodes(scenario_for_task(loaded.scenario, env.task), env,
                                    policy=loaded.act,
                                    include_phase=loaded.include_phase,
                                    episodes=episodes, seed=seed)
        m = summary["mean"]
        row = {"checkpoint": path.name, "env_steps": int(path.stem.split("_")[-1]),
               "survived_fraction": m["survived_fraction"], "mean_vx": m["mean_vx"],
               "lateral_drift": m["lateral_drift"],
               "max_lateral_drift": max(e["lateral_drift"] for e in summary["episodes"]),
               "survival_time": m["survival_time"], "return": m["return"],
               **({"reached_top_fraction": m["reached_top_fraction"]}
                  if "reached_top_fraction" in m else {})}
        table.append(row)
        if verbose:
            print(f"{row['env_steps']:>10,} {row['survived_fraction']:>8.0%} "
                  f"{row['mean_vx']:>8.3f} {row['lateral_drift']:>9.3f} "
                  f"{row['max_lateral_drift']:>9.3f} {row['return']:>8.1f}"
                  + (f" {row['reached_top_fraction']:>5.0%}" if "reached_top_fraction" in row
                     else ""), flush=True)
    return table


REFERENCE_LABEL = "reference"


@dataclasses.dataclass(frozen=True)
class PolicyUnderTest:
    """A policy that a command runs (or the reference alone), with what it runs in."""

    label: str  # the run folder's name, or "reference"
    scenario: Scenario  # the run's scenario, with its task's terrain
    env: EnvConfig  # the run's env with pushes off (the reference: the task's defaults)
    loaded: object | None = None  # policy_io.LoadedPolicy; None: the reference alone

    @property
    def act(self):
        return None if self.loaded is None else self.loaded.act

    @property
    def include_phase(self) -> bool:
        return False if self.loaded is None else self.loaded.include_phase


def on_torque_speed_servo(scenario: Scenario, enabled: bool = True) -> Scenario:
    """``scenario`` with its servos on their torque-speed line (``--torque-speed-servo``,
    ``sim.servo_torque_speed``) when ``enabled``, else as it is."""
    if not enabled:
        return scenario
    return dataclasses.replace(scenario,
                               sim=with_overrides(scenario.sim, servo_torque_speed=True))


def policies_under_test(run_dirs: list[Path], *, reference_only: bool,
                        gait: Path | None = None, task: str = "walk",
                        torque_speed_servo: bool = False) -> list[PolicyUnderTest]:
    """The policies that ``RUN_DIR... [--reference-only [--gait G] [--task T]]`` name, each
    folder read through the safe loader now, before any rollout; labels must be unique. With
    ``torque_speed_servo`` every one runs on the torque-speed servo."""
    from drake_ferl.policy_io import load_policy

    if not run_dirs and not reference_only:
        raise UsageError("give RUN_DIR(s), --reference-only, or both")
    if gait is not None and not reference_only:
        raise UsageError("--gait needs --reference-only (it sets the reference's gait)")
    policies = []
    if reference_only:
        env = with_overrides(EnvConfig(), task=task)
        policies.append(PolicyUnderTest(REFERENCE_LABEL,
                                        scenario_for_task(reference_scenario(gait), task), env))
    for run_dir in run_dirs:
        if Path(run_dir).suffix == ".onnx":  # an exported policy: the file alone
            from drake_ferl.onnx_policy import OnnxPolicy
            from drake_ferl.robot import load_robot
            from drake_ferl.systems.observer import observation_size

            exported = OnnxPolicy.load(run_dir)
            scenario = exported.scenario()
            robot = load_robot(scenario.sim.sdf_path)
            exported.require_shape(observation_size(exported.include_phase), robot.num_joints)
            # The file holds the scenario, not the run's EnvConfig: the return is scored with
            # the task's default reward (survival, speed and drift do not depend on it).
            env = with_overrides(EnvConfig(), task=task)
            policies.append(PolicyUnderTest(Path(run_dir).name,
                                            scenario_for_task(scenario, task), env, exported))
            continue
        loaded = load_policy(run_dir)
        env = run_env_config(run_dir, perturb=False)
        policies.append(PolicyUnderTest(Path(run_dir).resolve().name,
                                        scenario_for_task(loaded.scenario, env.task), env, loaded))
    labels = [p.label for p in policies]
    repeated = sorted({n for n in labels if labels.count(n) > 1})
    if repeated:
        raise UsageError(f"two policies would both be labelled {repeated[0]!r}")
    return [dataclasses.replace(p, scenario=on_torque_speed_servo(p.scenario, torque_speed_servo))
            for p in policies]


def reference_scenario(gait: str | Path | None = None, capture_step: bool = False,
                       stairs_plan: str | Path | None = None) -> Scenario:
    """The default scenario with w = 0: the reference gait alone (``gait``: a GaitConfig YAML;
    None: the default gait; ``capture_step``: its capture-point-foothold variant;
    ``stairs_plan``: a StairsPlanConfig YAML that it follows)."""
    scenario = Scenario()
    if gait is not None:
        try:
            scenario = dataclasses.replace(scenario, gait=load_config(GaitConfig, gait))
        except ConfigError as error:
            raise UsageError(f"--gait {gait}: {error}") from None
    control = with_overrides(scenario.control, weight=0.0)
    if capture_step:
        control = dataclasses.replace(
            control, capture_step=with_overrides(control.capture_step, enabled=True))
    if stairs_plan is not None:
        try:
            plan = load_config(StairsPlanConfig, stairs_plan)
        except ConfigError as error:
            raise UsageError(f"--stairs-plan {stairs_plan}: {error}") from None
        control = dataclasses.replace(control, stairs_plan=plan)
    return dataclasses.replace(scenario, control=control)


def scenario_for_task(scenario: Scenario, task: str) -> Scenario:
    """The scenario with the task's terrain (the stairs task walks on the stairs)."""
    if task != "stairs":
        return scenario
    return dataclasses.replace(scenario, sim=with_overrides(scenario.sim, terrain="stairs"))


def with_stairs(scenario: Scenario, task: str, rise: float | None,
                direction: str | None = None) -> Scenario:
    """``scenario`` with stairs of step height ``rise`` [m] (``--rise``) and/or going
    ``direction`` (``--descend``); None keeps the scenario's. The stairs task only."""
    option = "--rise" if rise is not None else "--descend"
    if task != "stairs":
        given = f"--rise {rise}" if rise is not None else option
        raise UsageError(f"{given} needs the stairs task (this evaluation is on {task})")
    try:
        stairs = with_overrides(scenario.sim.stairs, rise=rise, direction=direction)
    except ConfigError as error:
        raise UsageError(f"{option}: {error}") from None
    return dataclasses.replace(scenario, sim=dataclasses.replace(scenario.sim, stairs=stairs))


def run_env_config(run_dir: Path, perturb: bool | None,
                   force_range: tuple[float, float] | None = None) -> EnvConfig:
    """The env a run trained on, with the pushes switched as asked (None: as it trained),
    over the task's own episode length (``EnvConfig``'s, the paper's 25 s) and with the paper's
    push schedule (every cycle, any axis, every episode), whatever the run trained with: every
    evaluation scores the same episodes."""
    from drake_ferl.policy_io import read_run_config

    env = from_dict(TrainConfig, read_run_config(run_dir)).env
    paper = PerturbationConfig()
    env = with_overrides(env, episode_seconds=EnvConfig.episode_seconds,
                         perturbation=with_overrides(env.perturbation, axes=paper.axes,
                                                     every_cycles=paper.every_cycles,
                                                     calm_fraction=paper.calm_fraction))
    if perturb is None and force_range is None:
        return env
    return with_pushes(env, bool(perturb), force_range)


def with_pushes(env: EnvConfig, perturb: bool,
                force_range: tuple[float, float] | None = None) -> EnvConfig:
    """``env`` with pushes on or off (``force_range`` [N] implies on)."""
    changes: dict = {"enabled": bool(perturb or force_range)}
    if force_range is not None:
        changes.update(force_min=float(force_range[0]), force_max=float(force_range[1]))
    try:
        return dataclasses.replace(env, perturbation=with_overrides(env.perturbation, **changes))
    except ConfigError as error:
        raise UsageError(f"--force-range: {error}") from None


def _evaluate_checkpoints(args: argparse.Namespace, settings: EvaluateConfig) -> int:
    """One line per checkpoint: for choosing a model, and for seeing when a run got good."""
    env = run_env_config(args.run_dir, args.perturb, args.force_range)
    table = evaluate_checkpoints(args.run_dir, env, episodes=settings.episodes, seed=settings.seed)
    if args.json:
        write_json(args.json, {"checkpoints": table, "episodes": settings.episodes,
                               "seed": settings.seed, "perturb": env.perturbation.enabled})
        print(f"wrote {args.json}")
    return 0


def _print(summary: dict) -> None:
    print(f"{'seed':>6} {'survived s':>10} {'fell':>5} {'x [m]':>7} {'drift [m]':>9} "
          f"{'vx [m/s]':>8} {'return':>8}")
    for r in summary["episodes"]:
        print(f"{r['seed']:>6} {r['survival_time']:>10.2f} {str(r['fell']):>5} "
              f"{r['distance_x']:>7.3f} {r['lateral_drift']:>9.3f} {r['mean_vx']:>8.3f} "
              f"{r['return']:>8.1f}")
    m = summary["mean"]
    print(f"{'mean':>6} {m['survival_time']:>10.2f} {1 - m['survived_fraction']:>5.0%} "
          f"{m['distance_x']:>7.3f} {m['lateral_drift']:>9.3f} {m['mean_vx']:>8.3f} "
          f"{m['return']:>8.1f}   survived the whole episode: {m['survived_fraction']:.0%}")


def main(argv: list[str] | None = None) -> int:
    return run_main(_evaluate, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
