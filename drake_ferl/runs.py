"""The training run folder: what is in it, and writing it safely.

A run folder holds everything needed to reproduce, evaluate and resume a run:

    config.yaml          the resolved TrainConfig (scenario, env, ppo, budget, seed)
    command.txt          the command lines that created and resumed it
    git.txt              the git commit (and whether the tree had uncommitted changes)
    model.zip            the latest model (SB3 PPO) ...
    vecnormalize.pkl     ... and its VecNormalize statistics, always saved together (pickles:
                         read by train --resume and --init-from only)
    policy.pt            the same model's actor (weights only) and its statistics as JSON:
    normalization.json   what every command that runs a policy reads (policy_files)
    checkpoints/         model_<steps>.zip, vecnormalize_<steps>.pkl, policy_<steps>.pt and
                         normalization_<steps>.json, every checkpoint
    progress.csv         the learning curve, one row per PPO update
    state.json           counters for resuming (env steps, wall-clock seconds)
    tb/                  TensorBoard events
"""

from __future__ import annotations

import json
import math
import os
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np

from drake_ferl.cli import write_csv
from drake_ferl.config import PACKAGE_ROOT, TrainConfig
from drake_ferl.config_io import atomic_write_text, save_yaml
from drake_ferl.policy_files import policy_paths, save_policy_files
from drake_ferl.policy_io import CONFIG_FILE, MODEL_FILE, NORMALIZATION_FILE

CHECKPOINT_DIR = "checkpoints"
PROGRESS_FILE = "progress.csv"
STATE_FILE = "state.json"
COMMAND_FILE = "command.txt"
GIT_FILE = "git.txt"
TENSORBOARD_DIR = "tb"
PAPER_TIME_STEP = 0.005  # s: one "step" in the paper is one 5 ms Unity physics step


def git_description(root: Path = PACKAGE_ROOT) -> str:
    """The commit of the code, with a note if the work tree differs from it."""
    try:
        commit = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], check=True,
                                capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--",
                                "drake_ferl", "sdf", "pyproject.toml"],
                               check=True, capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown (not a git checkout)\n"
    return f"{commit}\n" + ("uncommitted changes in drake_ferl/, sdf/ or pyproject.toml\n"
                           if dirty else "clean\n")


def write_run_metadata(run_dir: Path, config: TrainConfig, argv: list[str] | None) -> None:
    run_dir.mkdir(parents=True, exist_ok=True)
    save_yaml(run_dir / CONFIG_FILE, config)
    atomic_write_text(run_dir / GIT_FILE, git_description())
    append_command(run_dir, argv)


def append_command(run_dir: Path, argv: list[str] | None) -> None:
    args = sys.argv[1:] if argv is None else argv
    line = shlex.join(["python", "-m", "drake_ferl.train", *args])
    path = run_dir / COMMAND_FILE
    previous = path.read_text() if path.exists() else ""
    atomic_write_text(path, previous + line + "\n")


def read_state(run_dir: Path) -> dict:
    path = run_dir / STATE_FILE
    return json.loads(path.read_text()) if path.exists() else {}


def write_state(run_dir: Path, state: dict) -> None:
    atomic_write_text(run_dir / STATE_FILE, json.dumps(state, indent=2) + "\n")


def save_model_and_statistics(model, venv, run_dir: Path, steps: int | None = None) -> Path:
    """Save the model with its VecNormalize statistics next to it, and the safe pair (actor
    weights, statistics as JSON), each through a temporary file and a rename. ``steps`` also
    keeps a numbered copy under checkpoints/."""
    targets = [(run_dir / MODEL_FILE, run_dir / NORMALIZATION_FILE, policy_paths(run_dir))]
    if steps is not None:
        folder = run_dir / CHECKPOINT_DIR
        folder.mkdir(parents=True, exist_ok=True)
        targets.append((folder / f"model_{steps:09d}.zip",
                        folder / f"vecnormalize_{steps:09d}.pkl", policy_paths(folder, steps)))
    for model_path, stats_path, safe in targets:
        save_policy_files(model.policy, venv, *safe)
        tmp_model = model_path.with_name(f".{model_path.stem}.tmp.zip")
        model.save(tmp_model)
        tmp_stats = stats_path.with_name(f".{stats_path.name}.tmp")
        venv.save(str(tmp_stats))
        os.replace(tmp_stats, stats_path)
        os.replace(tmp_model, model_path)
    return targets[-1][0]


PROGRESS_COLUMNS = ("env_steps", "simulated_seconds", "paper_steps", "wall_seconds", "episodes",
                    "mean_episode_reward", "mean_episode_seconds", "mean_forward_speed",
                    "full_length_fraction", "push_force_max", "reached_goal_fraction",
                    "stairs_rise")


TERM_COLUMN_PREFIX = "term_"  # + a reward term's name: its mean per env step in the update


def progress_columns(rows: list[dict]) -> list[str]:
    """PROGRESS_COLUMNS, then every reward-term column any row has (sorted)."""
    terms = sorted({c for r in rows for c in r if c.startswith(TERM_COLUMN_PREFIX)})
    return [*PROGRESS_COLUMNS, *terms]


def write_progress(run_dir: Path, rows: list[dict]) -> None:
    write_csv(run_dir / PROGRESS_FILE,
              {c: [r.get(c, math.nan) for r in rows] for c in progress_columns(rows)})


def read_progress(run_dir: Path) -> list[dict]:
    path = run_dir / PROGRESS_FILE
    if not path.exists() or path.stat().st_size == 0:
        return []
    table = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True))
    names = table.dtype.names  # a run from before a column existed gets nan in it
    terms = [c for c in names if c.startswith(TERM_COLUMN_PREFIX)]
    return [{c: float(row[c]) if c in names else math.nan for c in (*PROGRESS_COLUMNS, *terms)}
            for row in table]
