"""``python -m drake_ferl.bench``: throughput of the simulation, measured on this machine.

It reports the real-time factor (simulated seconds per wall-clock second) of
- the closed-loop FERL diagram playing the reference gait (the Python reference, weighted
  adder and observer in place), stepped at the control period as play does, without and
  with the Pusher system;
- the bare plant: the same robot and the same reference trajectory, fed from a C++
  TrajectorySource, with no Python system at all, advanced in one AdvanceTo call.
- the Gymnasium env: env steps per second (20 ms each) and real-time factor for one env in
  one process and for ``--n-envs`` SubprocVecEnv workers (zero actions: the reference walks);
  one env of the main job's config (its faster gait costs the contact solver more), alone and
  with the shipped walker's actions;
- one PPO update at Table I's sizes (20480 samples, batch 2048, 4 epochs, 3 x 512 networks);
- training: a real ``python -m drake_ferl.train`` run of the main job's config for two updates
  (40,960 env steps), timed from the process's start to its end, in env steps per second,
  against one env of that config; the same for train's defaults (the default gait) against
  one env of the default gait; with
  ``--baseline-tree DIR`` the same run of the code in DIR (a ``git worktree`` of an older
  commit) in the same rounds; and two such runs side by side with one worker each (the
  sweep's layout), in env steps per second of both together;
- policy inference per control step (one observation) of each shipped policy: the safe numpy
  actor that every command runs, SB3's torch MlpPolicy, and the exported ONNX file in
  onnxruntime, with the ONNX file's size.
Timing belongs here, never in the tests.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from drake_ferl.cli import UsageError, check_writable, describe, require_at_least, run_main, write_json
from drake_ferl.config import Scenario
from drake_ferl.config_io import with_overrides


@dataclasses.dataclass(frozen=True)
class BenchConfig:
    seconds: float = 20.0  # simulated seconds per measurement
    repeats: int = 5  # interleaved rounds; the best round of each figure is reported
    n_envs: int = 2  # SubprocVecEnv workers for the vector-env figure
    ppo_update: bool = True  # also time one PPO update at Table I's sizes
    train_timesteps: int = 40_960  # env steps of each timed training run (two updates)
    train: bool = True  # also time real training runs
    baseline_tree: str | None = None  # a source tree of older code, timed beside this one
    inference: bool = True  # also time policy inference (numpy, torch, onnxruntime)
    inference_calls: int = 2000  # single-observation calls per timing


def _env_steps_per_second(scenario: Scenario, seconds: float, env_config=None) -> float:
    """One env stepped with zero actions (the reference walks alone)."""
    from drake_ferl.env import KHR3HVEnv

    env = KHR3HVEnv(scenario=scenario, env_config=env_config)
    env.reset(seed=0)
    action = np.zeros(env.action_space.shape, np.float32)
    steps = int(round(seconds / env.control_period))
    start = time.perf_counter()
    for _ in range(steps):
        if any(env.step(action)[2:4]):
            env.reset()
    return steps / (time.perf_counter() - start)


WALKER = Path("analysis") / "policies" / "ferl_walk_w0.2"  # the shipped walker, in a tree


def _env_with_walker_steps_per_second(seconds: float) -> float:
    """One env stepped with the shipped walker's own actions on its own gait: the physics
    that training pays for (a walking policy's commands cost the contact solver more than
    the reference alone does). The policy's inference is not timed."""
    from drake_ferl.config import PACKAGE_ROOT
    from drake_ferl.env import KHR3HVEnv
    from drake_ferl.evaluate import run_env_config
    from drake_ferl.policy_io import load_policy

    loaded = load_policy(PACKAGE_ROOT / WALKER)
    env = KHR3HVEnv(scenario=loaded.scenario,
                    env_config=run_env_config(PACKAGE_ROOT / WALKER, perturb=None))
    obs, _ = env.reset(seed=0)
    steps = int(round(seconds / env.control_period))
    stepping = 0.0
    for _ in range(steps):
        action = loaded.act(obs).astype(np.float32)
        start = time.perf_counter()
        obs, _, terminated, truncated, _ = env.step(action)
        stepping += time.perf_counter() - start
        if terminated or truncated:
            obs, _ = env.reset()
    return steps / stepping


def _vec_env_steps_per_second(n_envs: int, seconds: float) -> float:
    """SB3's SubprocVecEnv, stepped in lockstep from this process (the layout training used
    before ``rollout_workers``), zero actions."""
    import os

    from stable_baselines3.common.vec_env import SubprocVecEnv

    from drake_ferl.config import TrainConfig
    from drake_ferl.rollout_workers import make_env

    os.environ["OMP_NUM_THREADS"] = "1"
    venv = SubprocVecEnv([functools.partial(make_env, TrainConfig()) for _ in range(n_envs)],
                         start_method="forkserver")
    venv.reset()
    steps = int(round(seconds / TrainConfig().scenario.sim.control_period))
    action = np.zeros((n_envs, 10), np.float32)
    start = time.perf_counter()
    for _ in range(steps):
        venv.step(action)
    rate = steps * n_envs / (time.perf_counter() - start)
    venv.close()
    return rate


MAIN_JOB_CONFIG = Path("drake_ferl") / "configs" / "ferl_walk.yaml"  # relative to a tree


def _main_job_env_steps_per_second(seconds: float) -> float:
    """One env of the main job's config (its fast gait and its env), zero actions: the env
    that the main job's training steps, so its training figure is measured against it."""
    from drake_ferl.config import PACKAGE_ROOT, TrainConfig
    from drake_ferl.config_io import load_config

    config = load_config(TrainConfig, PACKAGE_ROOT / MAIN_JOB_CONFIG)
    return _env_steps_per_second(config.scenario, seconds, config.env)


def _tree_env(tree: Path) -> dict:
    import os

    return {**os.environ, "PYTHONPATH": str(tree), "PYTHONWARNINGS": "ignore"}


def check_tree(tree: Path) -> str:
    """The commit of source tree ``tree``, after checking that Python imports drake_ferl from
    it (and not from the installed package) when it is on PYTHONPATH."""
    import subprocess

    if not (tree / "drake_ferl" / "train.py").is_file():
        raise UsageError(f"--baseline-tree {tree} has no drake_ferl/train.py")
    found = subprocess.run([sys.executable, "-c", "import drake_ferl; print(drake_ferl.__file__)"],
                           cwd=tempfile.gettempdir(), env=_tree_env(tree), capture_output=True,
                           text=True)
    if found.returncode != 0 or not Path(found.stdout.strip()).is_relative_to(tree.resolve()):
        raise UsageError(f"--baseline-tree {tree}: Python does not import drake_ferl from it "
                         f"({found.stdout.strip() or found.stderr.strip()[-300:]})")
    commit = subprocess.run(["git", "-C", str(tree), "rev-parse", "HEAD"], capture_output=True,
                            text=True)
    return commit.stdout.strip() or "unknown"


def _train_steps_per_second(tree: Path, timesteps: int, copies: int = 1,
                            extra: tuple[str, ...] = (), main_job: bool = True) -> float:
    """Env steps per second of ``copies`` concurrent ``train`` runs of the code in ``tree``,
    each timed from its process's start to its end (imports and diagram builds included).
    ``main_job``: train the main job's config; else train's own defaults (the default gait,
    as ``Scenario()`` and the one-env figure have it)."""
    import subprocess

    tree = tree.resolve()
    config = ("--config", str(tree / MAIN_JOB_CONFIG)) if main_job else ()
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        processes = [subprocess.Popen(
            [sys.executable, "-m", "drake_ferl.train", *config,
             "--timesteps", str(timesteps), "--run-dir", str(Path(folder) / f"run{i}"),
             *extra], cwd=folder, env=_tree_env(tree), stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE, text=True) for i in range(copies)]
        for process in processes:
            _, err = process.communicate()
            if process.returncode != 0:
                raise RuntimeError(f"bench: training in {tree} failed:\n{err[-2000:]}")
        return copies * timesteps / (time.perf_counter() - start)


def _ppo_update_seconds(threads: int) -> float:
    """Seconds for one PPO ``train()`` call on a full Table I buffer of random data."""
    import gymnasium as gym
    import torch
    from stable_baselines3.common.logger import configure
    from stable_baselines3.common.vec_env import DummyVecEnv

    from drake_ferl.config import TrainConfig
    from drake_ferl.systems.observer import observation_size
    from drake_ferl.train import build_model

    class SpacesOnly(gym.Env):
        observation_space = gym.spaces.Box(-1.0, 1.0, (observation_size(),), np.float32)
        action_space = gym.spaces.Box(-1.0, 1.0, (10,), np.float32)

        def reset(self, *, seed=None, options=None):
            return np.zeros(self.observation_space.shape, np.float32), {}

        def step(self, action):
            return np.zeros(self.observation_space.shape, np.float32), 0.0, False, False, {}

    torch.set_num_threads(threads)
    config = TrainConfig(n_envs=1)
    with tempfile.TemporaryDirectory() as folder:
        model = build_model(config, DummyVecEnv([SpacesOnly]), Path(folder))
        model.set_logger(configure(None, []))
        buffer = model.rollout_buffer
        rng = np.random.default_rng(0)
        for name in ("observations", "actions", "rewards", "returns", "values", "log_probs",
                     "advantages"):
            array = getattr(buffer, name)
            array[...] = rng.normal(size=array.shape).astype(array.dtype)
        buffer.log_probs[...] = -5.0
        buffer.full, buffer.pos = True, buffer.buffer_size
        start = time.perf_counter()
        model.train()
        return time.perf_counter() - start


def _closed_loop_rtf(scenario: Scenario, seconds: float, include_pusher: bool) -> float:
    from drake_ferl.diagram import build_diagram
    from drake_ferl.rollout import Rollout

    rollout = Rollout(build_diagram(scenario, action_source="zero",
                                    include_pusher=include_pusher))
    rollout.reset(np.random.default_rng(0))
    start = time.perf_counter()
    rollout.run(seconds)
    return seconds / (time.perf_counter() - start)


def _bare_plant_rtf(scenario: Scenario, seconds: float) -> float:
    from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    from drake_ferl.diagram import build_diagram, set_initial_state
    from drake_ferl.robot import add_robot
    from drake_ferl.terrain import add_terrain

    ferl = build_diagram(scenario, action_source="zero")  # for the gait and the initial pose
    sim = scenario.sim
    times = np.arange(0.0, seconds + sim.control_period, sim.control_period)
    reference = np.vstack([ferl.gait.joint_reference(times).T, ferl.gait.joint_rates(times).T])
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=sim.time_step, discrete_contact_approximation=sim.contact_approximation),
        builder)
    model = add_robot(plant, sim.sdf_path)
    add_terrain(plant, sim)
    plant.Finalize()
    source = builder.AddSystem(TrajectorySource(
        PiecewisePolynomial.ZeroOrderHold(times, reference)))
    builder.Connect(source.get_output_port(), plant.get_desired_state_input_port(model))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    # Same initial state as the FERL diagram: copy the plant positions over.
    ferl_context = ferl.diagram.CreateDefaultContext()
    set_initial_state(ferl, ferl_context, np.random.default_rng(0))
    q0 = ferl.plant.GetPositions(ferl.plant.GetMyContextFromRoot(ferl_context))
    plant.SetPositions(plant.GetMyMutableContextFromRoot(simulator.get_mutable_context()), q0)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(seconds)
    return seconds / (time.perf_counter() - start)


def _best_call_seconds(fn, x: np.ndarray, calls: int, repeats: int = 3) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            fn(x)
        best = min(best, (time.perf_counter() - start) / calls)
    return best


def policy_inference(calls: int) -> dict:
    """Per-observation inference time [us] of each shipped policy in numpy, SB3's torch and
    onnxruntime (torch and onnxruntime on one thread, as in a rollout), and its ONNX size."""
    import gymnasium as gym
    import torch
    from stable_baselines3.common.policies import ActorCriticPolicy

    from drake_ferl.config import PACKAGE_ROOT
    from drake_ferl.export import export_policy
    from drake_ferl.policy_files import load_state_dict

    torch.set_num_threads(1)
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for folder in sorted((PACKAGE_ROOT / "analysis" / "policies").iterdir()):
            if not (folder / "policy.pt").is_file():
                continue
            onnx_path = Path(tmp) / f"{folder.name}.onnx"
            onnx_policy, loaded = export_policy(folder, onnx_path)
            state = load_state_dict(folder / "policy.pt")
            hidden = [loaded.normalizer.mean.size] + [w.shape[0] for w, _ in loaded.actor.layers]
            sb3 = ActorCriticPolicy(
                gym.spaces.Box(-np.inf, np.inf, (hidden[0],), np.float32),
                gym.spaces.Box(-1.0, 1.0, (loaded.actor.num_actions,), np.float32),
                lambda _: 3e-4, net_arch={"pi": hidden[1:-1], "vf": hidden[1:-1]})
            sb3.load_state_dict(state)

            def torch_act(obs, sb3=sb3, loaded=loaded):
                return sb3.predict(loaded.normalizer(obs), deterministic=True)[0]

            x = np.zeros(hidden[0], dtype=np.float32)
            out[folder.name] = {
                "numpy_us": 1e6 * _best_call_seconds(loaded.act, x, calls),
                "torch_sb3_us": 1e6 * _best_call_seconds(torch_act, x, calls),
                "onnxruntime_us": 1e6 * _best_call_seconds(onnx_policy, x, calls),
                "onnx_bytes": onnx_path.stat().st_size}
    return out


def measure(config: BenchConfig, scenario: Scenario, baseline_commit: str | None = None) -> dict:
    """Real-time factors, measured in ``repeats`` interleaved rounds.

    This machine's speed drifts by 2x within seconds (shared cores), and noise only ever slows
    a run down, so every figure is the best of its rounds (as timeit's minimum), and the
    rounds interleave the figures so that each one sees the same spells of the machine. Each
    ratio (env / bare plant, ...) is the ratio of the two best figures; the JSON keeps every
    round.
    """
    from drake_ferl.config import PACKAGE_ROOT

    period = scenario.sim.control_period
    rounds = []
    for _ in range(config.repeats):
        figures = {
            "closed_loop_rtf": _closed_loop_rtf(scenario, config.seconds, False),
            "closed_loop_with_pusher_rtf": _closed_loop_rtf(scenario, config.seconds, True),
            "bare_plant_rtf": _bare_plant_rtf(scenario, config.seconds),
            "env_steps_per_second": _env_steps_per_second(scenario, config.seconds),
            "main_job_env_steps_per_second": _main_job_env_steps_per_second(config.seconds),
            "env_with_walker_steps_per_second": _env_with_walker_steps_per_second(config.seconds),
            "vec_env_steps_per_second": _vec_env_steps_per_second(config.n_envs,
                                                                  config.seconds),
        }
        if config.train:
            figures["train_steps_per_second"] = _train_steps_per_second(
                PACKAGE_ROOT, config.train_timesteps)
            figures["train_default_steps_per_second"] = _train_steps_per_second(
                PACKAGE_ROOT, config.train_timesteps, main_job=False)
            figures["train_two_runs_steps_per_second"] = _train_steps_per_second(
                PACKAGE_ROOT, config.train_timesteps, copies=2, extra=("--workers", "1"))
            if config.baseline_tree:
                figures["baseline_train_steps_per_second"] = _train_steps_per_second(
                    Path(config.baseline_tree), config.train_timesteps)
                figures["baseline_train_default_steps_per_second"] = _train_steps_per_second(
                    Path(config.baseline_tree), config.train_timesteps, main_job=False)
        rounds.append(figures)
    results = {key: max(r[key] for r in rounds) for key in rounds[0]}

    def best_ratio(numerator, denominator, scale=1.0):
        return results[numerator] * scale / results[denominator]

    results["closed_loop_fraction_of_bare"] = best_ratio("closed_loop_rtf", "bare_plant_rtf")
    results["env_rtf"] = results["env_steps_per_second"] * period
    results["env_fraction_of_bare"] = best_ratio("env_steps_per_second", "bare_plant_rtf", period)
    results["vec_env_n"] = config.n_envs
    results["vec_env_rtf"] = results["vec_env_steps_per_second"] * period
    results["vec_env_speedup_over_env"] = best_ratio("vec_env_steps_per_second",
                                                     "env_steps_per_second")
    results["env_with_walker_fraction_of_env"] = best_ratio("env_with_walker_steps_per_second",
                                                            "env_steps_per_second")
    results["main_job_env_fraction_of_env"] = best_ratio("main_job_env_steps_per_second",
                                                         "env_steps_per_second")
    results["env_with_walker_fraction_of_main_job_env"] = best_ratio(
        "env_with_walker_steps_per_second", "main_job_env_steps_per_second")
    if config.train:
        results["train_fraction_of_env"] = best_ratio("train_steps_per_second",
                                                      "env_steps_per_second")
        results["train_fraction_of_main_job_env"] = best_ratio("train_steps_per_second",
                                                               "main_job_env_steps_per_second")
        results["train_default_fraction_of_env"] = best_ratio("train_default_steps_per_second",
                                                              "env_steps_per_second")
        results["train_fraction_of_env_with_walker"] = best_ratio(
            "train_steps_per_second", "env_with_walker_steps_per_second")
        results["train_two_runs_fraction_of_env"] = best_ratio(
            "train_two_runs_steps_per_second", "env_steps_per_second")
        results["train_minutes_per_million_steps"] = 1e6 / results["train_steps_per_second"] / 60
        if config.baseline_tree:
            results["baseline_train_fraction_of_env"] = best_ratio(
                "baseline_train_steps_per_second", "env_steps_per_second")
            results["train_speedup_over_baseline"] = best_ratio(
                "train_steps_per_second", "baseline_train_steps_per_second")
            results["baseline_train_default_fraction_of_env"] = best_ratio(
                "baseline_train_default_steps_per_second", "env_steps_per_second")
            results["train_default_speedup_over_baseline"] = best_ratio(
                "train_default_steps_per_second", "baseline_train_default_steps_per_second")
    results["rounds"] = rounds
    if config.inference:
        results["policy_inference"] = policy_inference(config.inference_calls)
    if config.ppo_update:
        results["ppo_update_seconds_1_thread"] = _ppo_update_seconds(1)
        results["ppo_update_seconds_2_threads"] = _ppo_update_seconds(2)
    results["settings"] = {"time_step": scenario.sim.time_step,
                           "control_period": scenario.sim.control_period,
                           "contact_approximation": scenario.sim.contact_approximation,
                           "simulated_seconds": config.seconds, "repeats": config.repeats,
                           "train_timesteps": config.train_timesteps,
                           "train_config": str(MAIN_JOB_CONFIG),
                           "baseline_tree": config.baseline_tree,
                           "baseline_commit": baseline_commit,
                           "machine": f"{platform.machine()}, {platform.python_version()}"}
    return results


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m drake_ferl.bench", description=describe(__doc__))
    p.add_argument("--seconds", type=float, help=f"simulated seconds (default {BenchConfig.seconds})")
    p.add_argument("--repeats", type=int, help=f"runs per figure (default {BenchConfig.repeats})")
    p.add_argument("--n-envs", type=int, help=f"vector-env workers (default {BenchConfig.n_envs})")
    p.add_argument("--no-ppo", action="store_true", help="skip the PPO update timing")
    p.add_argument("--no-train", action="store_true", help="skip the training runs")
    p.add_argument("--no-inference", action="store_true", help="skip the policy inference timing")
    p.add_argument("--train-timesteps", type=int,
                   help=f"env steps of each timed training run (default {BenchConfig.train_timesteps:,})")
    p.add_argument("--baseline-tree", metavar="DIR",
                   help="also time training with the code in DIR (e.g. a git worktree of an "
                        "older commit), in the same rounds")
    p.add_argument("--json", type=Path, help="also write the figures as JSON")
    return p


def _bench(args: argparse.Namespace) -> int:
    config = with_overrides(BenchConfig(), seconds=args.seconds, repeats=args.repeats,
                            n_envs=args.n_envs, ppo_update=False if args.no_ppo else None,
                            train=False if args.no_train else None,
                            inference=False if args.no_inference else None,
                            train_timesteps=args.train_timesteps,
                            baseline_tree=args.baseline_tree)
    if config.seconds <= 0 or config.repeats < 1 or config.n_envs < 1:
        raise UsageError(f"--seconds must be > 0, --repeats >= 1 and --n-envs >= 1, got "
                         f"{config.seconds}, {config.repeats}, {config.n_envs}")
    require_at_least(config.train_timesteps, 1, "--train-timesteps")
    if args.json is not None:
        check_writable(args.json)
    commit = check_tree(Path(config.baseline_tree)) if config.baseline_tree else None
    scenario = Scenario()
    results = measure(config, scenario, commit)
    s = results["settings"]
    print(f"plant step {s['time_step'] * 1e3:.1f} ms, control period "
          f"{s['control_period'] * 1e3:.1f} ms, {s['contact_approximation']} SAP, "
          f"{config.repeats} interleaved rounds of {config.seconds:g} s simulated; best round shown")
    print(f"  closed-loop FERL diagram (reference gait): {results['closed_loop_rtf']:6.1f} x real time")
    print(f"  the same with the Pusher system in place:  "
          f"{results['closed_loop_with_pusher_rtf']:6.1f} x real time")
    print(f"  bare plant, same trajectory from C++:      {results['bare_plant_rtf']:6.1f} x real time")
    print(f"  closed loop / bare plant:                  {results['closed_loop_fraction_of_bare']:6.0%}")
    print(f"  Gymnasium env, 1 env:     {results['env_steps_per_second']:6.0f} steps/s = "
          f"{results['env_rtf']:5.1f} x real time ({results['env_fraction_of_bare']:.0%} of the bare plant)")
    print(f"  one env of the main job's config ({MAIN_JOB_CONFIG}, its fast gait alone): "
          f"{results['main_job_env_steps_per_second']:6.0f} steps/s "
          f"({results['main_job_env_fraction_of_env']:.2f} x the default gait's)")
    print(f"  the same env with the shipped walker's actions: "
          f"{results['env_with_walker_steps_per_second']:6.0f} steps/s "
          f"({results['env_with_walker_fraction_of_main_job_env']:.2f} x its gait alone)")
    print(f"  SubprocVecEnv, {results['vec_env_n']} envs:    {results['vec_env_steps_per_second']:6.0f} "
          f"steps/s = {results['vec_env_rtf']:5.1f} x real time in all "
          f"({results['vec_env_speedup_over_env']:.2f} x one env)")
    for name, row in results.get("policy_inference", {}).items():
        print(f"  inference per control step, {name}: numpy {row['numpy_us']:.0f} us, SB3 torch "
              f"{row['torch_sb3_us']:.0f} us, onnxruntime {row['onnxruntime_us']:.0f} us "
              f"(ONNX file {row['onnx_bytes'] / 1e6:.2f} MB)")
    if config.ppo_update:
        print(f"  PPO update at Table I sizes: {results['ppo_update_seconds_1_thread']:.2f} s "
              f"(1 torch thread), {results['ppo_update_seconds_2_threads']:.2f} s (2 threads)")
    if config.train:
        print(f"  training ({config.train_timesteps:,} env steps of {MAIN_JOB_CONFIG}, start to end): "
              f"{results['train_steps_per_second']:6.0f} steps/s = "
              f"{results['train_fraction_of_env']:.2f} x one env, "
              f"{results['train_fraction_of_main_job_env']:.2f} x one env of that config, "
              f"{results['train_fraction_of_env_with_walker']:.2f} x one env with the walker "
              f"({results['train_minutes_per_million_steps']:.1f} min per million steps)")
        print(f"  training with train's defaults (the default gait, as the 1-env figure): "
              f"{results['train_default_steps_per_second']:6.0f} steps/s = "
              f"{results['train_default_fraction_of_env']:.2f} x one env")
        print(f"  two such runs side by side, 1 worker each: "
              f"{results['train_two_runs_steps_per_second']:6.0f} steps/s in all = "
              f"{results['train_two_runs_fraction_of_env']:.2f} x one env")
        if config.baseline_tree:
            print(f"  the same training with {config.baseline_tree} ({commit[:10]}): "
                  f"{results['baseline_train_steps_per_second']:6.0f} steps/s = "
                  f"{results['baseline_train_fraction_of_env']:.2f} x one env; now "
                  f"{results['train_speedup_over_baseline']:.2f} x faster")
            print(f"  the same with train's defaults: "
                  f"{results['baseline_train_default_steps_per_second']:6.0f} steps/s = "
                  f"{results['baseline_train_default_fraction_of_env']:.2f} x one env; now "
                  f"{results['train_default_speedup_over_baseline']:.2f} x faster")
    if args.json:
        write_json(args.json, results)
    return 0


def main(argv: list[str] | None = None) -> int:
    return run_main(_bench, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
