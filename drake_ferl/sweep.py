"""``python -m drake_ferl.sweep``: train and evaluate a grid of FERL / plain-RL runs.

Usage::

    python -m drake_ferl.sweep [--grid FILE.yaml] [--out DIR] [--only NAME ...]
        [--timesteps N] [--parallel K] [--backend {local,ray}] [--address ADDR] [--status]

The default grid is the paper's weight sweep (section III-A/B): the reference alone (w = 0,
evaluated, not trained), FERL with w = 0.2 (3 seeds), 0.4, 0.6, 0.8, 1.0 (1 seed each) and
plain RL (3 seeds), each trained for the paper's budget of 4 M paper-equivalent 5 ms steps
(1 M env steps of 20 ms) with Table I's PPO and Table III's reward on the default gait.
``drake_ferl/configs/sweep_paper.yaml`` adds the other experiments to it: training with
pushes (III-C) and the stairs task (III-D), for FERL w = 0.2 and plain RL.

Every run is a folder ``OUT/<entry>-seed<k>`` made by ``python -m drake_ferl.train --config
OUT/configs/<entry>-seed<k>.yaml`` (the TrainConfig the sweep builds from the grid; the
reference alone: ``OUT/<entry>``; every command's output goes to ``OUT/logs/<run>.log``), then
evaluated by ``python -m drake_ferl.evaluate`` on flat ground (``evaluation.json``) and with
the paper's pushes (``evaluation_push.json``), and measured by ``python -m
drake_ferl.gait_quality`` (``gait/``: gait metrics, a snapshot strip and a Meshcat replay). Runs go
in seed-major order (every entry's first seed, then the second seeds, ...), so a partial sweep
already covers every configuration once. Re-running the command skips what is complete,
resumes interrupted trainings from their last checkpoint (``train --resume``), continues
finished ones when ``--timesteps`` grew, and redoes an evaluation older than its model. A
folder made with other settings than the grid's is refused, never overwritten.

Backends. ``local`` runs ``--parallel`` runs at once, each in its own process with
``workers`` rollout processes (by default one run at a time with two: faster on 2 cores than
two runs of one process each, see the README's speed section). ``--backend ray [--address
ADDR]`` sends each run out as one Ray task of ``workers`` CPUs; the task runs the same
commands on whichever node takes it, so OUT must be a folder every node can reach under the
same path (a shared file system), and drake_ferl must be installed on every node.

Ctrl-C or SIGTERM stops the running trainings, each with a checkpoint (they get SIGTERM
once, from here), and exits 130; the same command then resumes. A training that dies from a
signal the sweep did not send (a segfault, an abort, the OOM killer) is resumed from its last
checkpoint up to ``crash_retries`` times (a grid field, default 2); a Python error is not
retried, since it would fail the same way.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import dataclasses
import json
import os
import shlex
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import yaml

from drake_ferl.cli import UsageError, describe, raise_keyboard_interrupt, run_main, write_json
from drake_ferl.config import (
    ConfigError,
    GaitConfig,
    TrainConfig,
    atomic_write_text,
    load_config,
    resolve_sdf,
    to_dict,
    with_overrides,
)
from drake_ferl.evaluate import EvaluateConfig
from drake_ferl.policy_io import CONFIG_FILE, MODEL_FILE
from drake_ferl.runs import read_progress, read_state
from drake_ferl.train import with_training_settings

BACKENDS = ("local", "ray")
TASKS = ("walk", "stairs")
EVALUATION_FILE = "evaluation.json"
PUSH_EVALUATION_FILE = "evaluation_push.json"
GAIT_DIR = "gait"  # python -m drake_ferl.gait_quality: metrics, snapshot strip, Meshcat replay
LOG_DIR = "logs"  # OUT/logs/<run>.log: each run's command output (not in the run folder,
# which train must find empty or absent)
TRAIN_CONFIG_DIR = "configs"  # OUT/configs/<run>.yaml: the TrainConfig each training reads
STATUS_FILE = "sweep.json"
PYTHON = "{python}"  # replaced by the interpreter of whichever process runs the command
PAPER_BUDGET_ENV_STEPS = 1_000_000  # 4 M paper steps of 5 ms = 1 M env steps of 20 ms


@dataclasses.dataclass
class SweepEntry:
    """One configuration of the grid, trained once per seed."""

    name: str
    weight: float = 0.2  # w; ignored for plain RL
    reference: bool = True  # False: plain RL (the policy commands the joints alone)
    train: bool = True  # False: the reference alone (w = 0), evaluated without training
    seeds: list[int] = dataclasses.field(default_factory=lambda: [0])
    task: str = "walk"
    perturb: bool = False  # train with the paper's pushes on
    config: str | None = None  # a TrainConfig YAML for this entry, in place of base_config

    def __post_init__(self) -> None:
        where = f"entry {self.name!r}"
        _require(bool(self.name) and "/" not in self.name and not self.name.startswith("."),
                 f"{where}: a name must be a plain folder name")
        _require(0.0 <= self.weight <= 1.0, f"{where}: weight must be in [0, 1], got {self.weight}")
        _require(self.task in TASKS, f"{where}: task must be walk or stairs, got {self.task!r}")
        _require(len(self.seeds) > 0, f"{where}: seeds must not be empty")
        _require(len(set(self.seeds)) == len(self.seeds), f"{where}: seeds repeat: {self.seeds}")
        if not self.train:
            _require(self.reference and self.weight == 0.0 and not self.perturb,
                     f"{where}: an untrained entry is the reference alone: weight 0, "
                     "reference true, perturb false")


def weight_sweep() -> list[SweepEntry]:
    """The default grid: the reference alone, FERL at five weights, plain RL."""
    return [SweepEntry("reference", weight=0.0, train=False),
            SweepEntry("ferl-w0.2", weight=0.2, seeds=[0, 1, 2]),
            SweepEntry("plain", reference=False, seeds=[0, 1, 2]),
            *(SweepEntry(f"ferl-w{w:.1f}", weight=w) for w in (0.4, 0.6, 0.8, 1.0))]


@dataclasses.dataclass
class SweepConfig:
    """A grid and how to run it. Fields left out of a grid YAML keep these defaults."""

    entries: list[SweepEntry] = dataclasses.field(default_factory=weight_sweep)
    timesteps: int = PAPER_BUDGET_ENV_STEPS  # env steps per training run
    n_envs: int | None = None  # envs per run (None: TrainConfig's)
    workers: int = 2  # rollout processes per run (its CPUs on Ray)
    parallel: int = 1  # local backend: runs at once (one run on both cores measured faster
    # than two runs of one core each: README, speed)
    base_config: str | None = None  # a TrainConfig YAML under every run (the grid's flags win)
    gait: str | None = None  # a gait YAML for every run (default: the default gait)
    evaluate_episodes: int = EvaluateConfig.episodes  # per evaluation, flat and pushed
    evaluate_seed: int = EvaluateConfig.seed
    # A training killed by a signal that the sweep did not send (a segfault, an abort, the
    # out-of-memory killer) is resumed from its last checkpoint up to this many times.
    crash_retries: int = 2
    evaluate_pushes: bool = True  # also evaluate with the paper's pushes on
    gait_quality: bool = True  # gait metrics, snapshot strip and replay of every run

    def __post_init__(self) -> None:
        _require(len(self.entries) > 0, "the grid has no entries")
        names = [e.name for e in self.entries]
        repeated = sorted({n for n in names if names.count(n) > 1})
        _require(not repeated, f"entry names repeat: {', '.join(repeated)}")
        _require(self.timesteps > 0, f"timesteps must be > 0, got {self.timesteps}")
        _require(self.n_envs is None or self.n_envs >= 1, f"n_envs must be >= 1, got {self.n_envs}")
        _require(self.workers >= 1, f"workers must be >= 1, got {self.workers}")
        _require(self.parallel >= 1, f"parallel must be >= 1, got {self.parallel}")
        _require(self.crash_retries >= 0,
                 f"crash_retries must be >= 0, got {self.crash_retries}")
        _require(self.evaluate_episodes >= 1,
                 f"evaluate_episodes must be >= 1, got {self.evaluate_episodes}")


def _require(condition: bool, message: str) -> None:
    if not condition:
        raise ConfigError(message)


# --- the plan: which runs, and what each still needs ----------------------------------------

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


def expand(config: SweepConfig) -> list[tuple[SweepEntry, int | None]]:
    """The grid's runs in seed-major order; the untrained reference is one run (seed None)."""
    runs: list[tuple[SweepEntry, int | None]] = []
    for rank in range(max(len(e.seeds) for e in config.entries)):
        for entry in config.entries:
            if not entry.train:
                if rank == 0:
                    runs.append((entry, None))
            elif rank < len(entry.seeds):
                runs.append((entry, entry.seeds[rank]))
    return runs


def run_name(entry: SweepEntry, seed: int | None) -> str:
    return entry.name if seed is None else f"{entry.name}-seed{seed}"


def _resolved(path: str | None) -> str | None:
    return None if path is None else str(Path(path).resolve())


def train_config_path(run_dir: Path) -> Path:
    """Where the sweep writes the TrainConfig that a run's training reads (``--config``)."""
    return run_dir.parent / TRAIN_CONFIG_DIR / f"{run_dir.name}.yaml"


def train_command(run_dir: Path) -> list[str]:
    """The training of a run folder, from the TrainConfig the sweep wrote for it."""
    return [PYTHON, "-m", "drake_ferl.train", "--config", str(train_config_path(run_dir)),
            "--run-dir", str(run_dir)]


def entry_train_config(config: SweepConfig, entry: SweepEntry, seed: int) -> TrainConfig:
    """What the entry's run with ``seed`` trains with: its YAML (the entry's or the grid's
    base_config), then the grid's settings, as train's flags (--task, --weight or
    --no-reference, --perturb, --gait, budget and layout) would apply them."""
    return with_training_settings(
        expected_train_config(config, entry),
        weight=entry.weight if entry.reference else None,
        reference=None if entry.reference else False, gait=config.gait, perturb=entry.perturb,
        task=entry.task, timesteps=config.timesteps, n_envs=config.n_envs,
        workers=config.workers, seed=seed)


def entry_config_file(config: SweepConfig, entry: SweepEntry) -> str | None:
    """The TrainConfig YAML under the entry's runs: its own, else the grid's base_config."""
    return entry.config or config.base_config


def expected_train_config(config: SweepConfig, entry: SweepEntry) -> TrainConfig:
    """What the entry's runs are trained with, before the grid's flags (task, weight, ...)."""
    config_file = entry_config_file(config, entry)
    return load_config(TrainConfig, config_file) if config_file else TrainConfig()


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


# --- running one job ------------------------------------------------------------------------

_children: set[subprocess.Popen] = set()
_children_lock = threading.Lock()
_stopping = threading.Event()  # set on Ctrl-C / SIGTERM: start no new child


def _run_logged(command: tuple[str, ...], log_path: Path) -> int:
    """Run ``command`` in its own session with output appended to ``log_path``. On Ctrl-C in
    this process (or Ray's cancel), the child gets SIGTERM and time to save a checkpoint."""
    argv = [sys.executable if part == PYTHON else part for part in command]
    # PYTHONFAULTHANDLER: a crash in native code leaves the Python stack in the log.
    env = dict(os.environ, OMP_NUM_THREADS="1", PYTHONUNBUFFERED="1", PYTHONFAULTHANDLER="1")
    if _stopping.is_set():
        return 130
    with open(log_path, "a") as log:
        log.write(f"\n$ {shlex.join(argv)}\n")
        log.flush()
        child = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=env,
                                 start_new_session=True)
        with _children_lock:
            _children.add(child)
        try:
            return child.wait()
        except BaseException:
            child.send_signal(signal.SIGTERM)
            child.wait()
            raise
        finally:
            with _children_lock:
                _children.discard(child)


def stop_children() -> None:
    """SIGTERM to every running child (trainings checkpoint and exit), and start no more."""
    _stopping.set()
    with _children_lock:
        for child in _children:
            if child.poll() is None:
                child.send_signal(signal.SIGTERM)


def crashed(returncode: int) -> bool:
    """Killed by a signal that the sweep did not send (a segfault, an abort, the OOM killer),
    or stopped because one of its rollout workers was."""
    from drake_ferl.rollout_workers import WORKER_DIED_EXIT

    return ((returncode < 0 and returncode not in (-signal.SIGTERM, -signal.SIGINT))
            or returncode == WORKER_DIED_EXIT) and not _stopping.is_set()


def _train_with_retries(job: Job, log: Path) -> tuple[int, int]:
    """Run the job's training; after a crash, resume it from its last checkpoint (or start it
    again if it died before the first one). Returns (exit code, retries used)."""
    code = _run_logged(job.train_command, log)
    retries = 0
    while crashed(code) and retries < job.crash_retries:
        retries += 1
        run_dir = Path(job.run_dir)
        if trained_steps(run_dir) > 0:
            command = tuple(resume_command(run_dir, job.steps_target))
        else:
            command = tuple(part for part in job.train_command if part != "--force") + ("--force",)
        with open(log, "a") as stream:
            stream.write(f"\n# sweep: the training died from signal {-code}; retry {retries} of "
                         f"{job.crash_retries} from {trained_steps(run_dir):,} steps\n")
        code = _run_logged(command, log)
    return code, retries


def execute(job: Job) -> dict:
    """Train (or resume) the run, then evaluate it. Returns what happened, for the status."""
    run_dir = Path(job.run_dir)
    log = Path(job.log)
    log.parent.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    result = {"name": job.name, "run_dir": job.run_dir, "log": job.log, "status": "complete"}
    steps = [("train", job.train_command)] if job.train_command else []
    steps += [(f"evaluate {name}", command) for name, command in job.evaluations]
    if job.train_config is not None and job.train_command is not None:
        path, text = job.train_config
        atomic_write_text(path, text)
    for what, command in steps:
        if what == "train":
            code, retries = _train_with_retries(job, log)
            if retries:
                result["crash_retries"] = retries
        else:
            code = _run_logged(command, log)
        if code != 0:
            result.update(status="interrupted" if code in (130, -signal.SIGTERM) else "failed",
                          step=what, returncode=code)
            break
    result["seconds"] = time.monotonic() - start
    evaluation = run_dir / EVALUATION_FILE
    if result["status"] == "complete" and evaluation.is_file():
        result["evaluation"] = json.loads(evaluation.read_text())["mean"]
    return result


# --- backends and progress ------------------------------------------------------------------

def run_local(jobs: list[Job], parallel: int, on_result) -> None:
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=parallel)
    futures = [pool.submit(execute, job) for job in jobs]
    try:
        for future in concurrent.futures.as_completed(futures):
            on_result(future.result())
    except BaseException:
        for future in futures:
            future.cancel()
        stop_children()
        pool.shutdown(wait=True)
        raise
    pool.shutdown(wait=True)


def run_ray(jobs: list[Job], config: SweepConfig, on_result, address: str | None) -> None:
    from drake_ferl.ray_backend import run_ray_tasks

    run_ray_tasks(execute, [(job,) for job in jobs], num_cpus=config.workers,
                  on_result=on_result, address=address, local_cpus=config.parallel * config.workers)


class ProgressPoller:
    """A tqdm bar over the env steps of every training job, read from the run folders."""

    def __init__(self, jobs: list[Job]) -> None:
        from tqdm import tqdm

        self.jobs = [j for j in jobs if j.train_command is not None]
        self.start = {j.name: self._steps(j) for j in self.jobs}
        total = sum(j.steps_target - self.start[j.name] for j in self.jobs)
        self.bar = tqdm(total=max(total, 0), unit="step", unit_scale=True, desc="sweep",
                        mininterval=2.0, smoothing=0.05)
        # A log file (no terminal) gets a line a minute, not one per poll.
        self.poll_seconds = 5.0 if sys.stderr.isatty() else 60.0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)

    @staticmethod
    def _steps(job: Job) -> int:
        rows = read_progress(Path(job.run_dir))
        return int(rows[-1]["env_steps"]) if rows else 0

    def _loop(self) -> None:
        while not self._stop.wait(self.poll_seconds):
            self.refresh()

    def refresh(self) -> None:
        done = sum(min(self._steps(j), j.steps_target) - self.start[j.name] for j in self.jobs)
        if max(done, 0) != self.bar.n:
            self.bar.n = max(done, 0)
            self.bar.refresh()

    def write(self, line: str) -> None:
        self.bar.write(line)

    def __enter__(self) -> ProgressPoller:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()
        self.refresh()
        self.bar.close()


def describe_result(result: dict) -> str:
    line = f"{result['name']}: {result['status']} in {result['seconds'] / 60:.1f} min"
    if "step" in result:
        line += f" ({result['step']} exited {result['returncode']}; see {result['log']})"
    if result.get("crash_retries"):
        line += f" after {result['crash_retries']} resume(s) from a crash"
    if "evaluation" in result:
        mean = result["evaluation"]
        line += (f"; evaluation: survived {mean['survived_fraction']:.0%}, "
                 f"{mean['mean_vx']:.3f} m/s, drift {mean['lateral_drift']:.2f} m")
        if "reached_top_fraction" in mean:
            line += f", reached the top {mean['reached_top_fraction']:.0%}"
    return line


# --- the command ----------------------------------------------------------------------------

def load_grid(path: Path | None) -> SweepConfig:
    """The grid of a YAML file (any subset of SweepConfig's fields), or the default grid."""
    return SweepConfig() if path is None else load_config(SweepConfig, path)


def _parser() -> argparse.ArgumentParser:
    d = SweepConfig()
    p = argparse.ArgumentParser(prog="python -m drake_ferl.sweep",
                                description=describe(__doc__))
    p.add_argument("--grid", type=Path, metavar="FILE.yaml",
                   help="a SweepConfig YAML (default: the weight sweep)")
    p.add_argument("--out", type=Path, default=Path("runs/sweep"),
                   help="where the run folders go (default runs/sweep)")
    p.add_argument("--only", nargs="+", metavar="NAME",
                   help="run only these entries (all their seeds) or runs (ENTRY-seedN)")
    p.add_argument("--timesteps", type=int, help=f"env steps per run (default {d.timesteps:,})")
    p.add_argument("--parallel", type=int, help=f"local runs at once (default {d.parallel})")
    p.add_argument("--backend", choices=BACKENDS, default="local")
    p.add_argument("--address", help="with --backend ray: the cluster (default: start Ray locally)")
    p.add_argument("--status", action="store_true", help="list the runs and what each needs; run nothing")
    return p


def _sweep(args: argparse.Namespace) -> int:
    config = load_grid(args.grid)
    config = with_overrides(config, timesteps=args.timesteps, parallel=args.parallel)
    for name, path in (("base_config", config.base_config), ("gait", config.gait)):
        if path is not None and not Path(path).is_file():
            raise UsageError(f"the grid's {name} {path} does not exist")
    for entry in config.entries:
        if entry.config is not None and not Path(entry.config).is_file():
            raise UsageError(f"entry {entry.name!r}: config {entry.config} does not exist")
        expected_train_config(config, entry)  # a bad file is named now, not in a run's log
    if config.gait:
        load_config(GaitConfig, config.gait)
    if args.backend == "ray":
        from drake_ferl.ray_backend import check_ray

        check_ray(args.address)
    elif args.address is not None:
        raise UsageError("--address needs --backend ray")
    jobs = plan(config, args.out, args.only)
    width = max((len(job.name) for job in jobs), default=0) + 2
    for job in jobs:
        print(f"{job.name:<{width}}{job_state(job):<10}{job_progress(job)}".rstrip())
    if args.status:
        return 0
    todo = [j for j in jobs if job_state(j) != "complete"]
    results = {}
    status_path = args.out / STATUS_FILE

    def on_result(result: dict) -> None:
        results[result["name"]] = result
        poller.write(describe_result(result))
        write_json(status_path, {"runs": [results.get(j.name, {"name": j.name,
                                                                "status": job_state(j)})
                                          for j in jobs]})

    previous = signal.signal(signal.SIGTERM, raise_keyboard_interrupt)
    interrupted = False
    try:
        with ProgressPoller(todo) as poller:
            if args.backend == "ray":
                run_ray(todo, config, on_result, args.address)
            else:
                run_local(todo, config.parallel, on_result)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        signal.signal(signal.SIGTERM, previous)
    failed = [r for r in results.values() if r["status"] == "failed"]
    if interrupted or any(r["status"] == "interrupted" for r in results.values()):
        print("interrupted: the trainings saved checkpoints; run the same command to resume",
              file=sys.stderr)
        return 130
    if failed:
        print(f"{len(failed)} run(s) failed: {', '.join(r['name'] for r in failed)}",
              file=sys.stderr)
        return 1
    print(f"sweep complete: {len(jobs)} runs in {args.out}")
    return 0



def main(argv: list[str] | None = None) -> int:
    return run_main(_sweep, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
