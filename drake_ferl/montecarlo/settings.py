"""The Monte Carlo analysis's settings and the policies it tests, as plain data.

Plain data because the trials run in other processes: Drake objects do not pickle, so each
worker builds its own diagram from a ``PolicySpec``.
"""

from __future__ import annotations

import dataclasses
import math

from drake_ferl.config import PerturbationConfig
from drake_ferl.config_io import ConfigError

AXIS_DIRECTIONS = ("x+", "x-", "y+", "y-", "z+", "z-")
BACKENDS = ("local", "ray")
REFERENCE_LABEL = "reference"
CAPTURE_STEP_LABEL = "reference_capture_step"
MAX_PUSHES = 64  # the Pusher's schedule size


@dataclasses.dataclass(frozen=True)
class MonteCarloConfig:
    """Every default of the Monte Carlo analysis (the CLI overrides them one by one)."""

    trials: int = 100  # trials per policy
    seed: int = 0  # trial i of every policy draws from SeedSequence([seed, i])
    force_min: float = PerturbationConfig.force_min  # N, push magnitude range
    force_max: float = PerturbationConfig.force_max  # N
    duration_min: float = PerturbationConfig.duration  # s, push duration range
    duration_max: float = PerturbationConfig.duration  # s
    pushes_min: int = PerturbationConfig.pushes_per_cycle  # pushes in the pushed gait cycle
    pushes_max: int = PerturbationConfig.pushes_per_cycle
    directions: tuple[str, ...] = AXIS_DIRECTIONS  # world axis directions to draw from
    horizon: float = 5.0  # s simulated per trial
    # Whole gait cycles walked after the start-up ramp's first one before the pushed one (0:
    # push the first whole cycle after the ramp, where every earlier result pushed).
    cycles_after_ramp: int = 0
    recover_tilt: float = 15.0  # deg, "recovered" threshold on the trunk tilt
    workers: int = 2  # local worker processes (the Ray backend starts this many CPUs locally)
    backend: str = "local"  # local (process pool) or ray
    impulse_bins: int = 8  # summary bins over the impulse range
    phase_bins: int = 8  # summary bins over the gait phase [0, 1)
    torque_speed_servo: bool = False  # every policy on the servo's torque-speed line (a variant)

    def __post_init__(self) -> None:
        def require(condition: bool, message: str) -> None:
            if not condition:
                raise ConfigError(message)

        require(self.trials >= 1, f"--trials must be >= 1, got {self.trials}")
        require(self.seed >= 0, f"--seed must be >= 0, got {self.seed}")
        forces = f"--force-range {self.force_min:g} {self.force_max:g}"
        require(math.isfinite(self.force_min) and math.isfinite(self.force_max),
                f"{forces}: both ends must be finite")
        require(self.force_min <= self.force_max, f"{forces} is inverted: MIN must be <= MAX")
        require(self.force_min >= 0, f"{forces}: MIN must be >= 0 N")
        require(self.force_max > 0, f"{forces} is empty: MAX must be > 0 N")
        durations = f"--duration {self.duration_min:g} {self.duration_max:g}"
        require(math.isfinite(self.duration_max), f"{durations}: MAX must be finite")
        require(self.duration_min <= self.duration_max, f"{durations} is inverted: MIN must be <= MAX")
        require(self.duration_min > 0, f"{durations}: MIN must be > 0 s")
        pushes = f"--pushes-per-cycle {self.pushes_min} {self.pushes_max}"
        require(self.pushes_min <= self.pushes_max, f"{pushes} is inverted: MIN must be <= MAX")
        require(self.pushes_min >= 1, f"{pushes}: MIN must be >= 1")
        require(self.pushes_max <= MAX_PUSHES, f"{pushes}: MAX must be <= {MAX_PUSHES}")
        require(len(self.directions) >= 1, "--directions needs at least one direction")
        unknown = [d for d in self.directions if d not in AXIS_DIRECTIONS]
        require(not unknown, f"--directions: unknown direction {unknown[0] if unknown else ''!r} "
                             f"(known: {', '.join(AXIS_DIRECTIONS)})")
        require(len(set(self.directions)) == len(self.directions),
                f"--directions {' '.join(self.directions)} repeats a direction")
        require(math.isfinite(self.horizon) and self.horizon > 0,
                f"--horizon must be > 0 s, got {self.horizon:g}")
        require(self.cycles_after_ramp >= 0,
                f"--cycles-after-ramp must be >= 0, got {self.cycles_after_ramp}")
        require(0 < self.recover_tilt < 180, f"--recover-tilt must be in (0, 180) deg, "
                                             f"got {self.recover_tilt:g}")
        require(self.workers >= 1, f"--workers must be >= 1, got {self.workers}")
        require(self.backend in BACKENDS, f"--backend must be local or ray, got {self.backend!r}")
        require(self.impulse_bins >= 1, f"--impulse-bins must be >= 1, got {self.impulse_bins}")
        require(self.phase_bins >= 1, f"--phase-bins must be >= 1, got {self.phase_bins}")

    @property
    def impulse_range(self) -> tuple[float, float]:
        """Nominal impulse range of the primary push (N s)."""
        return self.force_min * self.duration_min, self.force_max * self.duration_max


# Fields that define what trial i is: a resumed run must keep them.
TRIAL_FIELDS = ("seed", "force_min", "force_max", "duration_min", "duration_max", "pushes_min",
                "pushes_max", "directions", "horizon", "recover_tilt", "torque_speed_servo")


@dataclasses.dataclass(frozen=True)
class PolicySpec:
    """A policy to test, as plain data (Drake objects do not pickle; workers build their own)."""

    label: str  # name in the records: the run folder's name, or "reference"
    run_dir: str | None = None  # None: the reference gait alone (w = 0)
    gait: str | None = None  # the reference's gait YAML (None: the GaitConfig defaults)
    capture_step: bool = False  # the reference alone with capture-point footholds (a variant)
    torque_speed_servo: bool = False  # sim.servo_torque_speed on, whatever the run trained on
    mirror: str = "none"  # a run folder's policy as trained, mirrored or symmetrized (mirror.py)
