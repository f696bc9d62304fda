"""The plan: which runs the grid has, what each still needs (as commands), and the refusal
of a run folder made with other settings."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import yaml

from drake_ferl.cli import UsageError
from drake_ferl.config import TrainConfig, resolve_sdf
from drake_ferl.config_io import ConfigError, load_config, to_dict
from drake_ferl.policy_io import CONFIG_FILE, MODEL_FILE
from drake_ferl.runs import read_state
from drake_ferl.sweep.grid import SweepConfig, SweepEntry, entry_train_config, expand, run_name

EVALUATION_FILE = "evaluation.json"
PUSH_EVALUATION_FILE = "evaluation_push.json"
GAIT_DIR = "gait"  # python -m drake_ferl.gait_quality: metrics, snapshot strip, Meshcat replay
LOG_DIR = "logs"  # OUT/logs/<run>.log: each run's command output (not in the run folder,
# which train must find empty or absent)
TRAIN_CONFIG_DIR = "configs"  # OUT/configs/<run>.yaml: the TrainConfig each training reads
STATUS_FILE = "sweep.json"
PYTHON = "{python}"  # replaced by the interpreter of whichever process runs the command


@dataclasses.dataclass(frozen=True)
class Job:
    """What one run still needs, as commands (picklable, so a Ray task can run it)."""

    name: str
    run_dir: str  # absolute
    train_command: tuple[str, ...] | None  # None: nothing (more) to train
    evaluations: tuple[tuple[str, tuple[str, ...]], ...]  # (JSON file name, command)
    steps_target: int  # env steps the run will have trained (0: untrained reference)
    log: str  # absolute path of the output log
    crash_retries: int = 0  # resumes after a crash of the training (SweepConfig.crash_retries)
    train_config: tuple[str, str] | None = None  # (path, YAML): what train_command's --config reads


def _resolved(path: str | None) -> str | None:
    return None if path is None else str(Path(path).resolve())


def train_config_path(run_dir: Path) -> Path:
    """Where the sweep writes the TrainConfig that a run's training reads (``--config``)."""
    return run_dir.parent / TRAIN_CONFIG_DIR / f"{run_dir.name}.yaml"


def train_command(run_dir: Path) -> list[str]:
    """The training of a run folder, from the TrainConfig the sweep wrote for it."""
    return [PYTHON, "-m", "drake_ferl.train", "--config", str(train_config_path(run_dir)),
            "--run-dir", str(run_dir)]


def evaluation_commands(config: SweepConfig, entry: SweepEntry,
                        run_dir: Path) -> list[tuple[str, list[str]]]:
    common = ["--episodes", str(config.evaluate_episodes), "--seed", str(config.evaluate_seed)]
    if entry.train:
        target = [str(run_dir)]
    else:
        target = ["--reference-only", "--task", entry.task]
        if config.gait:
            target += ["--gait", _resolved(config.gait)]
    base = [PYTHON, "-m", "drake_ferl.evaluate", *target, *common]
    commands = [(EVALUATION_FILE, [*base, "--json", str(run_dir / EVALUATION_FILE)])]
    if config.evaluate_pushes:
        commands.append((PUSH_EVALUATION_FILE,
                         [*base, "--perturb", "--json", str(run_dir / PUSH_EVALUATION_FILE)]))
    if config.gait_quality:
        from drake_ferl.gait_quality import SUMMARY_FILE

        commands.append((f"{GAIT_DIR}/{SUMMARY_FILE}",
                         [PYTHON, "-m", "drake_ferl.gait_quality", *target,
                          "--out", str(run_dir / GAIT_DIR)]))
    return commands


def trained_steps(run_dir: Path) -> int:
    """Env steps the run folder's model has trained (0 when it has none)."""
    if not (run_dir / MODEL_FILE).is_file():
        return 0
    return int(read_state(run_dir).get("env_steps", 0))


# A run folder may differ from its grid entry in these fields only: a finished run is
# extended when the grid's budget grows.
EXTENSIBLE_FIELDS = frozenset({"timesteps", "workers"})  # workers: a layout, not a setting
SHOWN_DIFFERENCES = 6  # a refusal names at most this many fields


def _flatten(settings: dict, prefix: str = "") -> dict[str, object]:
    flat: dict[str, object] = {}
    for key, value in settings.items():
        if isinstance(value, dict):
            flat.update(_flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def _same_setting(name: str, made: object, wanted: object) -> bool:
    if made == wanted:
        return True
    if name == "scenario.sim.sdf":  # an old folder's absolute path, which moved with its clone
        try:
            return resolve_sdf(str(made)).read_bytes() == resolve_sdf(str(wanted)).read_bytes()
        except (OSError, ConfigError):
            return False
    return False


def differing_settings(made: TrainConfig, wanted: TrainConfig) -> list[tuple[str, object, object]]:
    """(field, made, wanted) for every TrainConfig field in which a run folder's config differs
    from the one its grid entry would train with, apart from EXTENSIBLE_FIELDS."""
    made_flat, wanted_flat = _flatten(to_dict(made)), _flatten(to_dict(wanted))
    return [(name, made_flat.get(name), wanted_flat.get(name))
            for name in sorted(made_flat.keys() | wanted_flat.keys())
            if name not in EXTENSIBLE_FIELDS
            and not _same_setting(name, made_flat.get(name), wanted_flat.get(name))]


def check_run_folder(run_dir: Path, config: SweepConfig, entry: SweepEntry, seed: int) -> None:
    """Refuse a run folder that another grid made: the sweep never overwrites one, and never
    resumes or adopts a run trained with any other setting (PPO, rewards, gait, ...)."""
    if not (run_dir / CONFIG_FILE).is_file():
        if run_dir.exists() and any(run_dir.iterdir()):
            raise UsageError(f"{run_dir} exists but is not a run folder (no {CONFIG_FILE}); "
                             "move it away or choose another --out")
        return
    try:
        made = load_config(TrainConfig, run_dir / CONFIG_FILE)
    except ConfigError as error:
        raise UsageError(f"{run_dir} has an unreadable {CONFIG_FILE}: {error}") from None
    differ = differing_settings(made, entry_train_config(config, entry, seed))
    if differ:
        detail = ", ".join(f"{name} {found!r} (the grid: {wanted!r})"
                           for name, found, wanted in differ[:SHOWN_DIFFERENCES])
        if len(differ) > SHOWN_DIFFERENCES:
            detail += f" and {len(differ) - SHOWN_DIFFERENCES} more"
        raise UsageError(f"{run_dir} was made with other settings: {detail}; move it away or "
                         "choose another --out")


def _stale(json_path: Path, run_dir: Path) -> bool:
    if not json_path.is_file():
        return True
    model = run_dir / MODEL_FILE
    return model.is_file() and json_path.stat().st_mtime < model.stat().st_mtime


def plan(config: SweepConfig, out: Path, only: list[str] | None = None) -> list[Job]:
    """One Job per run of the grid (complete runs get a Job with nothing left to do)."""
    runs = expand(config)
    known = {e.name for e in config.entries} | {run_name(e, s) for e, s in runs}
    for name in only or []:
        if name not in known:
            raise UsageError(f"--only {name}: no such entry or run (the grid has: "
                             f"{', '.join(e.name for e in config.entries)})")
    jobs = []
    for entry, seed in runs:
        if only and entry.name not in only and run_name(entry, seed) not in only:
            continue
        run_dir = (out / run_name(entry, seed)).resolve()
        command = train_config = None
        if seed is not None:
            check_run_folder(run_dir, config, entry, seed)
            steps = trained_steps(run_dir)
            if steps == 0:
                command = train_command(run_dir)
                train_config = (str(train_config_path(run_dir)),
                                yaml.safe_dump(to_dict(entry_train_config(config, entry, seed)),
                                               sort_keys=False))
                if run_dir.exists():  # a folder whose first checkpoint never came
                    command.append("--force")
            elif steps < config.timesteps or not read_state(run_dir).get("finished", False):
                command = resume_command(run_dir, config.timesteps, config.workers)
        evaluations = tuple((name, tuple(cmd)) for name, cmd in
                            evaluation_commands(config, entry, run_dir)
                            if command is not None or _stale(run_dir / name, run_dir))
        jobs.append(Job(run_name(entry, seed), str(run_dir),
                        None if command is None else tuple(command), evaluations,
                        0 if seed is None else config.timesteps,
                        str((out / LOG_DIR / f"{run_name(entry, seed)}.log").resolve()),
                        config.crash_retries, train_config))
    return jobs


def resume_command(run_dir: Path, timesteps: int, workers: int | None = None) -> list[str]:
    command = [PYTHON, "-m", "drake_ferl.train", "--resume", str(run_dir), "--timesteps",
               str(timesteps)]
    return command + (["--workers", str(workers)] if workers is not None else [])


def job_state(job: Job) -> str:
    if job.train_command is None and not job.evaluations:
        return "complete"
    if job.train_command is None:
        return "evaluate"
    return "resume" if "--resume" in job.train_command else "train"


def job_progress(job: Job) -> str:
    """How far the job's training is, for the status list ('' for the untrained reference)."""
    if not job.steps_target:
        return ""
    return f"{trained_steps(Path(job.run_dir)):>9,} / {job.steps_target:,} env steps"
