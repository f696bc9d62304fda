"""``python -m drake_ferl.convert_run RUN_DIR...``: write the safe policy files (``policy.pt``,
``normalization.json``, and the same for every checkpoint) of run folders made before they
existed.

This reads SB3's ``model.zip`` and ``vecnormalize.pkl``, which are pickles: opening them runs
whatever code they hold. Convert only folders you made yourself or otherwise trust; once
converted, every command that runs a policy reads the safe files only.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from drake_ferl.cli import UsageError, describe, run_main
from drake_ferl.policy_files import policy_paths, save_policy_files
from drake_ferl.policy_io import MODEL_FILE, checkpoint_steps, normalization_path_for
from drake_ferl.runs import CHECKPOINT_DIR


def sb3_models(run_dir: Path) -> list[tuple[Path, tuple[Path, Path]]]:
    """Each SB3 model of a run folder with the safe pair that stands for it."""
    pairs = [(run_dir / MODEL_FILE, policy_paths(run_dir))]
    for model in sorted((run_dir / CHECKPOINT_DIR).glob("model_*.zip")):
        pairs.append((model, policy_paths(model.parent, checkpoint_steps(model))))
    return [(model, safe) for model, safe in pairs if model.is_file()]


def convert(run_dir: Path, overwrite: bool = False) -> int:
    """Write the missing safe files of ``run_dir``; returns how many models were converted."""
    import pickle

    from stable_baselines3 import PPO

    converted = 0
    for model_path, safe in sb3_models(run_dir):
        if safe[0].is_file() and safe[1].is_file() and not overwrite:
            continue
        stats_path = normalization_path_for(model_path)
        if not stats_path.is_file():
            raise UsageError(f"{model_path} has no statistics {stats_path.name} beside it")
        model = PPO.load(model_path, device="cpu")
        with open(stats_path, "rb") as handle:
            statistics = pickle.load(handle)  # a VecNormalize without its env
        save_policy_files(model.policy, statistics, *safe)
        converted += 1
    return converted


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m drake_ferl.convert_run",
                                description=describe(__doc__))
    p.add_argument("run_dirs", type=Path, nargs="+", metavar="RUN_DIR")
    p.add_argument("--overwrite", action="store_true", help="rewrite safe files that exist")
    return p


def _convert(args: argparse.Namespace) -> int:
    for run_dir in args.run_dirs:
        if not (run_dir / MODEL_FILE).is_file():
            raise UsageError(f"{run_dir} has no {MODEL_FILE} to convert")
    print("convert_run: reading SB3 pickles, which run code when opened; convert only folders "
          "you trust", file=sys.stderr)
    for run_dir in args.run_dirs:
        print(f"{run_dir}: {convert(run_dir, args.overwrite)} model(s) converted")
    return 0


def main(argv: list[str] | None = None) -> int:
    return run_main(_convert, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
