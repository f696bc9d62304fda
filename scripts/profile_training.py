"""Where a training run's time goes: ``python -m drake_ferl.train ARGS`` in this process, with
timers around the functions that make up a training step, split into named parts, in ms per
env step and as a share of the run.

    .venv/bin/python scripts/profile_training.py -- --config \\
        drake_ferl/configs/ferl_walk.yaml --timesteps 40960 --workers 1 --run-dir /tmp/p --force

The envs must step in this process for their parts to be seen: ``--workers 1`` today, or
``--n-envs 1`` with the code from before ``rollout_workers`` (run this script with
``PYTHONPATH=TREE`` to time that tree's code). With worker processes the timers see the main
process only: waiting on the pipes, the value batch and the update.

Why timers and not cProfile: cProfile sees no time inside Drake's C++ ``AdvanceTo`` (a
pybind11 call), and under it the SB3 training loop's cumulative times came out inconsistent
(``collect_rollouts`` shorter than the ``AdvanceTo`` calls inside it). A ``perf_counter``
around each of a dozen functions costs about a microsecond per call.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import sys
import time
from collections import defaultdict

TOTALS: dict[str, float] = defaultdict(float)
CALLS: dict[str, int] = defaultdict(int)

# (module, class, method, timer): the functions timed, where the code has them
TIMED = [
    ("stable_baselines3.common.on_policy_algorithm", "OnPolicyAlgorithm", "learn", "learn"),
    ("stable_baselines3.common.on_policy_algorithm", "OnPolicyAlgorithm", "collect_rollouts",
     "collect"),
    ("drake_ferl.ppo", "RolloutPPO", "collect_rollouts", "collect"),
    ("stable_baselines3.ppo.ppo", "PPO", "train", "update"),
    ("stable_baselines3.common.policies", "ActorCriticPolicy", "forward", "inference"),
    ("stable_baselines3.common.policies", "ActorCriticPolicy", "predict_values", "inference"),
    ("drake_ferl.rollout_workers", "RolloutWorker", "_mean_action", "inference"),
    ("drake_ferl.env", "KHR3HVEnv", "step", "env"),
    ("drake_ferl.env", "KHR3HVEnv", "reset", "env"),
    ("multiprocessing.connection", "_ConnectionBase", "send", "ipc"),
    ("multiprocessing.connection", "_ConnectionBase", "recv", "ipc"),
]


ACTIVE: set[str] = set()  # the timers running now


def _timed(function, timer: str):
    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        if timer == "ipc" and "collect" not in ACTIVE:  # start-up and resets: not a step's
            return function(*args, **kwargs)
        start = time.perf_counter()
        ACTIVE.add(timer)
        try:
            return function(*args, **kwargs)
        finally:
            ACTIVE.discard(timer)
            TOTALS[timer] += time.perf_counter() - start
            CALLS[timer] += 1

    return wrapper


class TimedSimulator:
    """Drake's Simulator with a timer around ``AdvanceTo``."""

    def __init__(self, simulator) -> None:
        self._simulator = simulator

    def AdvanceTo(self, time_s):  # noqa: N802 (Drake's name)
        start = time.perf_counter()
        try:
            return self._simulator.AdvanceTo(time_s)
        finally:
            TOTALS["advance"] += time.perf_counter() - start

    def __getattr__(self, name):
        return getattr(self._simulator, name)


def install_timers() -> None:
    for module_name, class_name, method, timer in TIMED:
        try:
            cls = getattr(importlib.import_module(module_name), class_name)
        except (ImportError, AttributeError):  # not in this version of the code
            continue
        if method in vars(cls):
            setattr(cls, method, _timed(vars(cls)[method], timer))
    from drake_ferl.env import KHR3HVEnv

    build = KHR3HVEnv._build

    def timed_build(self) -> None:
        build(self)
        self._simulator = TimedSimulator(self._simulator)

    KHR3HVEnv._build = timed_build


def split(total: float) -> list[tuple[str, float]]:
    """The run's seconds by part, in the order of issue 14's table."""
    t = TOTALS
    env_python = t["env"] - t["advance"]
    glue = t["collect"] - t["env"] - t["inference"] - t["ipc"]
    return [("Drake AdvanceTo", t["advance"]),
            ("the env's own Python (step, reset: reward, observation, fall check)", env_python),
            ("policy inference in the rollout (SB3: actor and value per step; now: the actor "
             "per step, the values in one batch)", t["inference"]),
            ("VecNormalize, Monitor, callbacks, rollout buffer: the rest of the rollout loop",
             glue),
            ("inter-process traffic in the rollout: pipe sends and receives, waiting for the "
             "workers included", t["ipc"]),
            ("PPO update (Table I: 4 epochs of 10 batches)", t["update"]),
            ("the rest of learn (logging, checkpoints, progress.csv)",
             t["learn"] - t["collect"] - t["update"]),
            ("start-up (imports, diagrams, worker processes) and the final save",
             total - t["learn"])]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("train_args", nargs=argparse.REMAINDER,
                        help="-- then the arguments of python -m drake_ferl.train")
    args = parser.parse_args(argv)
    train_args = args.train_args[1:] if args.train_args[:1] == ["--"] else args.train_args
    start = time.perf_counter()
    from drake_ferl import train

    install_timers()
    code = train.main(train_args)
    total = time.perf_counter() - start
    if code != 0:
        return code
    steps = int(train_args[train_args.index("--timesteps") + 1])
    print(f"{steps:,} env steps in {total:.1f} s ({steps / total:.0f} steps/s), "
          f"{CALLS['update']} updates")
    print("| part | s | ms per env step | share |\n|---|---|---|---|")
    for label, seconds in split(total):
        print(f"| {label} | {seconds:.1f} | {1e3 * seconds / steps:.3f} | {seconds / total:.0%} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
