"""Where a training run's time goes: ``python -m drake_ferl.train ARGS`` under cProfile in this
process, split into named parts, in ms per env step and as a share of the run.

    .venv/bin/python scripts/profile_training.py --out prof.out -- --config \\
        drake_ferl/configs/ferl_walk.yaml --timesteps 40960 --workers 1 --run-dir /tmp/p --force

The envs must step in this process for their parts to be seen: ``--workers 1`` today, or
``--n-envs 1`` with the code before ``rollout_workers`` (run it from that tree with
``PYTHONPATH=TREE``). With worker processes the profile sees the main process only: the
waiting on the pipes, the inference and the update. Drake's ``AdvanceTo`` is timed through a
thin Python wrapper (cProfile does not see into the C++ call otherwise). cProfile slows the
Python parts more than the C++ ones, so the Python shares here are upper bounds.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import sys
from pathlib import Path


class TimedSimulator:
    """Drake's Simulator behind one Python frame, so that cProfile times ``AdvanceTo``."""

    def __init__(self, simulator) -> None:
        self._simulator = simulator

    def AdvanceTo(self, time):  # noqa: N802 (Drake's name)
        return self._simulator.AdvanceTo(time)

    def __getattr__(self, name):
        return getattr(self._simulator, name)


def _wrap_simulators() -> None:
    from drake_ferl.env import KHR3HVEnv

    build = KHR3HVEnv._build

    def timed_build(self) -> None:
        build(self)
        self._simulator = TimedSimulator(self._simulator)

    KHR3HVEnv._build = timed_build


def _cumulative(stats: pstats.Stats, path_part: str, name: str) -> float:
    """Cumulative seconds of the functions called ``name`` in files whose path has
    ``path_part`` (0 when there is none)."""
    return sum(entry[3] for (file, _, function), entry in stats.stats.items()
               if function == name and path_part in file)


def _own(stats: pstats.Stats, label: str) -> float:
    """Own seconds of the built-in functions whose label contains ``label``."""
    return sum(entry[2] for (file, _, function), entry in stats.stats.items()
               if file == "~" and label in function)


def split(stats: pstats.Stats, env_steps: int) -> list[tuple[str, float]]:
    """The run's seconds by part, in the order of issue 14's table."""
    advance = _cumulative(stats, "profile_training", "AdvanceTo")
    env_python = (_cumulative(stats, "drake_ferl/env.py", "step")
                  + _cumulative(stats, "drake_ferl/env.py", "reset") - advance)
    inference = (_cumulative(stats, "stable_baselines3/common/policies.py", "forward")
                 + _cumulative(stats, "stable_baselines3/common/policies.py", "predict_values")
                 + _cumulative(stats, "drake_ferl/rollout_workers.py", "_mean_action"))
    ipc = sum(_own(stats, label) for label in ("posix.read", "posix.write", "_pickle.loads",
                                               "'dump' of '_pickle.Pickler'"))
    update = _cumulative(stats, "stable_baselines3/ppo/ppo.py", "train")
    collect = (_cumulative(stats, "on_policy_algorithm.py", "collect_rollouts")
               + _cumulative(stats, "drake_ferl/ppo.py", "collect_rollouts"))
    learn = _cumulative(stats, "on_policy_algorithm.py", "learn")
    glue = collect - advance - env_python - inference - ipc
    parts = [("Drake AdvanceTo", advance), ("the env's own Python (step, reset)", env_python),
             ("policy inference in the rollout (actor, values)", inference),
             ("VecNormalize, Monitor, callbacks, buffer: the rest of the rollout loop", glue),
             ("inter-process traffic (pipe reads and writes, pickling)", ipc),
             ("PPO update", update),
             ("the rest of learn (logging, checkpoints, curves)", learn - collect - update),
             ("start-up (imports, diagrams, workers)", stats.total_tt - learn)]
    return parts


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, help="also keep the raw profile (pstats)")
    parser.add_argument("train_args", nargs=argparse.REMAINDER,
                        help="-- then the arguments of python -m drake_ferl.train")
    args = parser.parse_args(argv)
    train_args = args.train_args[1:] if args.train_args[:1] == ["--"] else args.train_args
    from drake_ferl import train

    _wrap_simulators()
    profile = cProfile.Profile()
    code = profile.runcall(train.main, train_args)
    if code != 0:
        return code
    if args.out:
        profile.dump_stats(str(args.out))
    stats = pstats.Stats(profile)
    steps = int(train_args[train_args.index("--timesteps") + 1])
    print(f"{steps:,} env steps, {stats.total_tt:.1f} s under cProfile")
    print("| part | s | ms per env step | share |\n|---|---|---|---|")
    for label, seconds in split(stats, steps):
        print(f"| {label} | {seconds:.1f} | {1e3 * seconds / steps:.3f} | "
              f"{seconds / stats.total_tt:.0%} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
