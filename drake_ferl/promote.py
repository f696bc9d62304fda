"""``python -m drake_ferl.promote RUN_DIR --out DIR``: pick a run's best checkpoint on
validation seeds and export it as a small, shippable run folder.

PPO's last update is not always its best: the default walker's final update collapsed its
episodes from 25 s to 3 s. So every numbered checkpoint is evaluated deterministically in the
closed-loop diagram on validation seeds (2000 up by default, apart from ``evaluate``'s 1000 up,
so the reported evaluation is not the one that chose the model), and the best one is copied
out with its normalisation, the run's config, command, commit and learning curve.

With ``--max-saturation F``, only checkpoints that stay a FERL gait compete: each one also
walks ``gait_quality``'s 10 s alone on the first validation seed (on the first K with
``--saturation-seeds K``, judged by the worst), and one whose servos sit at their effort limit
in F of the samples or more (or that falls) is passed over; a push-recovery run can buy
survival with saturated servos as it trains. One 10 s walk is a noisy measure: a checkpoint
saturated 0.2 % on seed 2000 and 6.4 % on seed 1000 (analysis/pushes/recovery_effort/).

Best = on the stairs, the highest fraction of episodes that reached the top; then the highest
fraction of episodes survived whole (on the stairs, standing 25 s at the foot of the flight
survives too), then the highest mean return.
"""

from __future__ import annotations

import argparse
import dataclasses
import shutil
import sys
from collections.abc import Sequence
from pathlib import Path

from drake_ferl.cli import UsageError, describe, require_at_least, run_main, write_json
from drake_ferl.config_io import atomic_write_text
from drake_ferl.evaluate import evaluate_checkpoints, run_env_config
from drake_ferl.policy_files import RunFolderError, policy_paths
from drake_ferl.policy_io import (
    CONFIG_FILE,
    MODEL_FILE,
    NORMALIZATION_FILE,
    checkpoint_steps,
    normalization_path_for,
)
from drake_ferl.runs import CHECKPOINT_DIR, COMMAND_FILE, GIT_FILE, PROGRESS_FILE, STATE_FILE

SELECTION_FILE = "selection.json"


@dataclasses.dataclass(frozen=True)
class PromoteConfig:
    episodes: int = 5  # validation episodes per checkpoint
    seed: int = 2000  # validation seeds: seed, seed + 1, ...; evaluate's default starts at 1000
    # walks alone per checkpoint under --max-saturation, on the first validation seeds (1: as
    # every selection recorded before 2026-12-22 was made)
    saturation_seeds: int = 1


def best_checkpoint(table: list[dict]) -> dict:
    """The row that reaches the stairs' top most often (rows without it: walking), then the
    one that survives most often; ties go to the higher mean return."""
    return max(table, key=lambda row: (row.get("reached_top_fraction", 0.0),
                                       row["survived_fraction"], row["return"]))


def servo_saturation(run_dir: Path, checkpoint: str, task: str,
                     seeds: Sequence[int]) -> float | None:
    """The worst of ``gait_quality``'s ``torque_saturated_fraction`` of one checkpoint walking
    alone on the ``task``'s terrain for ``GaitQualityConfig.seconds``, once from each seed
    (None: it fell too early to measure on one of them)."""
    from drake_ferl.evaluate import scenario_for_task
    from drake_ferl.gait_quality import GaitQualityConfig, walk_alone
    from drake_ferl.policy_io import load_policy

    loaded = load_policy(run_dir, run_dir / CHECKPOINT_DIR / checkpoint)
    scenario = scenario_for_task(loaded.scenario, task)
    worst = 0.0
    for seed in seeds:
        _, metrics = walk_alone(scenario, loaded.act, loaded.include_phase,
                                GaitQualityConfig.seconds, seed)
        saturated = metrics.get("torque_saturated_fraction")
        if saturated is None:
            return None
        worst = max(worst, saturated)
    return worst


def within_saturation(table: list[dict], max_saturation: float) -> list[dict]:
    """The rows whose measured ``servo_saturated_fraction`` is below ``max_saturation``."""
    keep = [row for row in table if row.get("servo_saturated_fraction") is not None
            and row["servo_saturated_fraction"] < max_saturation]
    if not keep:
        measured = [r for r in table if r.get("servo_saturated_fraction") is not None]
        lowest = min(measured, key=lambda r: r["servo_saturated_fraction"], default=None)
        raise UsageError(f"no checkpoint saturates its servos in under {max_saturation:g} of "
                         "the samples" + (f" (lowest: {lowest['servo_saturated_fraction']:.3f} "
                                          f"at {lowest['env_steps']:,} env steps)" if lowest
                                          else " (every one fell)"))
    return keep


def export_run(run_dir: Path, steps: int, out: Path, slim: bool = False) -> None:
    """Copy the checkpoint of ``steps`` env steps as the folder's policy (its safe policy and
    statistics files, and unless ``slim`` SB3's model and VecNormalize pickles, which warm
    starts need) with the run's small files."""
    checkpoints = run_dir / CHECKPOINT_DIR
    sources = policy_paths(checkpoints, steps)
    if not all(path.is_file() for path in sources):
        saved = sorted(checkpoint_steps(path) for path in checkpoints.glob("policy_*.pt"))
        raise RunFolderError(f"{run_dir} has no checkpoint of {steps} env steps (saved: "
                             f"{', '.join(map(str, saved)) or 'none'})")
    out.mkdir(parents=True, exist_ok=True)
    pairs = list(zip(sources, policy_paths(out), strict=True))
    if not slim:
        model = checkpoints / f"model_{steps:09d}.zip"
        pairs += [(model, out / MODEL_FILE),
                  (normalization_path_for(model), out / NORMALIZATION_FILE)]
    pairs += [(run_dir / name, out / name) for name in (CONFIG_FILE, COMMAND_FILE, GIT_FILE,
                                                         PROGRESS_FILE, STATE_FILE)]
    for source, target in pairs:
        if source.is_file():
            tmp = target.with_name(f".{target.name}.tmp")
            shutil.copyfile(source, tmp)
            tmp.replace(target)
    command = out / COMMAND_FILE
    if command.is_file():  # this machine's paths, as the shipped folders record them: relative
        here = f"{Path.cwd().resolve()}/"
        atomic_write_text(command, command.read_text().replace(here, ""))


def _parser() -> argparse.ArgumentParser:
    d = PromoteConfig()
    p = argparse.ArgumentParser(prog="python -m drake_ferl.promote",
                                description=describe(__doc__))
    p.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a training run folder")
    p.add_argument("--out", type=Path, required=True, help="the folder to write the best model to")
    p.add_argument("--episodes", type=int, default=d.episodes,
                   help=f"validation episodes per checkpoint (default {d.episodes})")
    p.add_argument("--seed", type=int, default=d.seed,
                   help=f"first validation seed (default {d.seed})")
    p.add_argument("--min-steps", type=int, default=0,
                   help="skip checkpoints before this many env steps (default: none skipped)")
    p.add_argument("--max-steps", type=int,
                   help="skip checkpoints after this many env steps, to choose within a "
                        "budget such as the paper's 1 M paper steps = 245,760 (default: none)")
    p.add_argument("--perturb", action="store_true",
                   help="validate with the paper's pushes on (default: as the run trained)")
    p.add_argument("--force-range", type=float, nargs=2, metavar=("MIN", "MAX"),
                   help="validate with pushes of this range [N] (implies --perturb)")
    p.add_argument("--max-saturation", type=float, metavar="F",
                   help="choose only among checkpoints whose servos are saturated in under F "
                        "(0-1) of gait_quality's samples, walking alone (default: any)")
    p.add_argument("--saturation-seeds", type=int, metavar="K",
                   default=d.saturation_seeds,
                   help="with --max-saturation: walk alone from the first K validation seeds "
                        "and judge by the worst (default %(default)s)")
    p.add_argument("--slim", action="store_true",
                   help="the safe policy files only, without SB3's pickles (no warm starts)")
    p.add_argument("--force", action="store_true", help="overwrite a non-empty --out")
    return p


def _promote(args: argparse.Namespace) -> int:
    require_at_least(args.episodes, 1, "--episodes")
    if args.max_steps is not None and args.max_steps < args.min_steps:
        raise UsageError(f"--max-steps {args.max_steps} is below --min-steps {args.min_steps}")
    if not args.run_dir.is_dir():
        raise UsageError(f"run folder {args.run_dir} does not exist")
    if args.out.resolve() == args.run_dir.resolve():
        raise UsageError("--out must be a different folder from RUN_DIR")
    if args.out.exists() and any(args.out.iterdir()) and not args.force:
        raise UsageError(f"{args.out} already exists; pass --force to overwrite it")
    require_at_least(args.saturation_seeds, 1, "--saturation-seeds")
    if args.max_saturation is not None and not 0 < args.max_saturation <= 1:
        raise UsageError(f"--max-saturation must be in (0, 1], got {args.max_saturation}")
    env = run_env_config(args.run_dir, perturb=True if args.perturb else None,
                         force_range=args.force_range)
    table = evaluate_checkpoints(args.run_dir, env, episodes=args.episodes, seed=args.seed,
                              min_steps=args.min_steps, max_steps=args.max_steps)
    candidates = table
    if args.max_saturation is not None:
        for row in table:
            row["servo_saturated_fraction"] = servo_saturation(
                args.run_dir, row["checkpoint"], env.task,
                range(args.seed, args.seed + args.saturation_seeds))
            saturated = row["servo_saturated_fraction"]
            print(f"{row['env_steps']:>10,} servos saturated: "
                  + ("fell" if saturated is None else f"{saturated:.1%}"))
        candidates = within_saturation(table, args.max_saturation)
    best = best_checkpoint(candidates)
    if args.out.exists():
        shutil.rmtree(args.out)
    export_run(args.run_dir, best["env_steps"], args.out, slim=args.slim)
    write_json(args.out / SELECTION_FILE, {
        "run_dir": str(args.run_dir), "chosen": best, "rule": __doc__.strip().splitlines()[-1],
        "episodes": args.episodes, "seed": args.seed, "perturb": env.perturbation.enabled,
        "min_steps": args.min_steps, "max_steps": args.max_steps,
        "force_range": args.force_range, "max_saturation": args.max_saturation,
        "saturation_seeds": args.saturation_seeds,
        "checkpoints": table})
    print(f"best: {best['checkpoint']} ({best['env_steps']:,} env steps, survived "
          f"{best['survived_fraction']:.0%}, return {best['return']:.1f}); wrote {args.out}")
    return 0


def main(argv: list[str] | None = None) -> int:
    return run_main(_promote, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
