"""What trial i is: its pushes, drawn from the trial's own generator (common random numbers).

Every draw of trial i comes from ``np.random.default_rng(np.random.SeedSequence([seed, i]))``
in a fixed order: first the number of pushes k, then per push its phase, magnitude, duration
and direction. The generator then goes on to the initial joint noise (drawn by the rollout's
reset), so trial i does not depend on the worker or backend that runs it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from drake_ferl.config import GaitConfig
from drake_ferl.montecarlo.settings import MonteCarloConfig
from drake_ferl.systems.pusher import Push


def trial_rng(seed: int, index: int) -> np.random.Generator:
    """Trial ``index``'s own generator: independent of every other trial and of scheduling."""
    return np.random.default_rng(np.random.SeedSequence([seed, index]))


def push_cycle(gait: GaitConfig, cycles_after_ramp: int = 0) -> int:
    """Index of the pushed gait cycle: the first whole cycle after the start-up ramp, or
    ``cycles_after_ramp`` cycles later."""
    return max(1, math.ceil(gait.ramp_time / gait.period - 1e-9)) + cycles_after_ramp


def direction_vector(direction: str) -> np.ndarray:
    """Unit world vector of an axis direction such as ``"y-"``."""
    vector = np.zeros(3)
    vector["xyz".index(direction[0])] = 1.0 if direction[1] == "+" else -1.0
    return vector


@dataclasses.dataclass(frozen=True)
class SampledPush:
    push: Push
    magnitude: float  # N
    direction: str  # one of AXIS_DIRECTIONS
    phase: float  # in [0, 1) of the pushed cycle


def sample_trial(rng: np.random.Generator, settings: MonteCarloConfig,
                 gait: GaitConfig) -> list[SampledPush]:
    """A trial's pushes, the primary push first. Draws, in order: k, then per push its phase,
    magnitude, duration and direction."""
    count = int(rng.integers(settings.pushes_min, settings.pushes_max + 1))
    cycle = push_cycle(gait, settings.cycles_after_ramp)
    pushes = []
    for _ in range(count):
        phase = float(rng.uniform())
        magnitude = float(rng.uniform(settings.force_min, settings.force_max))
        duration = float(rng.uniform(settings.duration_min, settings.duration_max))
        direction = settings.directions[int(rng.integers(len(settings.directions)))]
        force = tuple(float(f) for f in magnitude * direction_vector(direction))
        pushes.append(SampledPush(Push((cycle + phase) * gait.period, duration, force),
                                  magnitude, direction, phase))
    return pushes


def applied_impulse(push: Push, time_step: float) -> float:
    """The impulse the discrete plant delivers: the force is held over each plant step whose
    start time falls inside [time, time + duration)."""
    first = math.ceil(push.time / time_step - 1e-9)
    end = math.ceil((push.time + push.duration) / time_step - 1e-9)
    return float(np.linalg.norm(push.force) * time_step * max(0, end - first))
