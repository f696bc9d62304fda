"""The training grid: its entries (one configuration each, trained once per seed), the
grid's settings, and the TrainConfig of each run."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from drake_ferl.config import TrainConfig
from drake_ferl.config_io import load_config
from drake_ferl.config_io import require as _require
from drake_ferl.evaluate import EvaluateConfig
from drake_ferl.train import with_training_settings

BACKENDS = ("local", "ray")
TASKS = ("walk", "stairs")
PAPER_BUDGET_ENV_STEPS = 1_000_000  # 4 M paper steps of 5 ms = 1 M env steps of 20 ms


@dataclasses.dataclass(frozen=True)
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


@dataclasses.dataclass(frozen=True)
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


def load_grid(path: Path | None) -> SweepConfig:
    """The grid of a YAML file (any subset of SweepConfig's fields), or the default grid."""
    return SweepConfig() if path is None else load_config(SweepConfig, path)
