"""The SB3 callbacks of a training run, one job each, combined by ``training_callbacks``.

- ``UpdateThreads``: one torch thread while the envs step, the run's threads for the update.
- ``LearningCurve``: the progress bar and progress.csv's row of each PPO update.
- ``PushCurriculum`` and ``StairsCurriculum``: raise the push ceiling or the step height after
  an update the policy coped with.
- ``Checkpoints``: the model, its statistics and state.json after every update (numbered ones
  every ``checkpoint_every`` steps).

Besides SB3's hooks, each takes part in two of its own, which ``TrainingCallbacks`` hands on
in list order: ``before_learning`` (train() calls it before ``learn``, whose first reset then
starts the first episode with the curricula's values) and ``on_update_end`` (after each PPO
update: ``RolloutPPO.update_listeners``). The order after an update is the point of the list:
the learning curve records the values the update trained with, then the curricula advance,
then the checkpoint saves their new values, so a resumed run continues from them.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback, CallbackList

from drake_ferl.config import TrainConfig
from drake_ferl.rewards import add_terms
from drake_ferl.runs import (
    PAPER_TIME_STEP,
    PROGRESS_COLUMNS,
    TERM_COLUMN_PREFIX,
    save_model_and_statistics,
    write_progress,
    write_state,
)


class UpdateCallback(BaseCallback):
    """An SB3 callback that also hears of ``before_learning`` and ``on_update_end``."""

    def _on_step(self) -> bool:
        return True  # RolloutPPO reports once per rollout, not per step

    def before_learning(self) -> None:
        """Before ``learn``: hand the envs what their first episode needs."""

    def on_update_end(self) -> None:
        """After each PPO update."""


class TrainingCallbacks(CallbackList):
    """SB3's ``CallbackList`` that also passes ``before_learning`` and ``on_update_end`` on,
    in list order."""

    def __init__(self, callbacks: list[UpdateCallback]) -> None:
        super().__init__(callbacks)

    def before_learning(self) -> None:
        for callback in self.callbacks:
            callback.before_learning()

    def on_update_end(self) -> None:
        for callback in self.callbacks:
            callback.on_update_end()


class UpdateThreads(UpdateCallback):
    """One torch thread while the envs step (policy inference is tiny), the run's threads for
    the PPO update: two threads halve Table I's update time here."""

    def __init__(self, update_threads: int) -> None:
        super().__init__()
        self.update_threads = update_threads

    def _on_rollout_start(self) -> None:
        import torch

        torch.set_num_threads(1)

    def _on_rollout_end(self) -> None:
        import torch

        torch.set_num_threads(self.update_threads)


class WallClock:
    """Training seconds of the run, counting the earlier sessions of a resumed run."""

    def __init__(self, earlier_seconds: float) -> None:
        self.earlier_seconds = earlier_seconds
        self.start = time.perf_counter()

    def restart(self) -> None:
        self.start = time.perf_counter()

    def this_session(self) -> float:
        return time.perf_counter() - self.start

    def seconds(self) -> float:
        return self.earlier_seconds + self.this_session()


def _episodes(callback: BaseCallback) -> list[dict]:
    """The finished episodes of the rollout that just ended (``RolloutPPO``'s ``rollout``)."""
    return callback.locals["rollout"].episodes


class Curriculum(UpdateCallback):
    """A value the envs train with (``setter``), raised by ``step`` up to ``ceiling`` after an
    update whose episodes reached ``promote_at`` on the curriculum's measure."""

    column = ""  # progress.csv's column and state.json's key of the value
    setter = ""  # the env method that sets it

    def __init__(self, venv, value: float, step: float, ceiling: float, promote_at: float) -> None:
        super().__init__()
        self.venv, self.value = venv, value
        self.step, self.ceiling, self.promote_at = step, ceiling, promote_at
        self.measures: list[float] = []

    def measure(self, episode: dict) -> float:
        """1 for an episode that counts towards promotion, else 0."""
        raise NotImplementedError

    def before_learning(self) -> None:
        self.venv.env_method(self.setter, self.value)

    def _on_rollout_end(self) -> None:
        self.measures.extend(self.measure(e) for e in _episodes(self))

    def on_update_end(self) -> None:
        fraction = float(np.mean(self.measures)) if self.measures else math.nan
        self.measures = []
        if fraction >= self.promote_at and self.value < self.ceiling:
            self.value = min(self.value + self.step, self.ceiling)
            self.venv.env_method(self.setter, self.value)


class PushCurriculum(Curriculum):
    """The push ceiling (N): up by one step after an update whose episodes mostly lasted the
    whole episode."""

    column, setter = "push_force_max", "set_push_force_max"

    def __init__(self, venv, config: TrainConfig, state: dict) -> None:
        curriculum = config.push_curriculum
        super().__init__(venv, float(state.get(self.column, curriculum.start_force_max)),
                         curriculum.step, config.env.perturbation.force_max, curriculum.promote_at)
        self.full_seconds = full_episode_seconds(config)
        self.period = config.scenario.sim.control_period

    def measure(self, episode: dict) -> float:
        return float(episode["l"] * self.period >= self.full_seconds)


class StairsCurriculum(Curriculum):
    """The step height (m): up by one increment after an update in which enough episodes
    climbed to the goal."""

    column, setter = "stairs_rise", "set_stairs_rise"

    def __init__(self, venv, config: TrainConfig, state: dict) -> None:
        curriculum = config.stairs_curriculum
        super().__init__(venv, float(state.get(self.column, curriculum.start_rise)),
                         curriculum.step, config.scenario.sim.stairs.rise, curriculum.promote_at)

    def measure(self, episode: dict) -> float:
        return float(episode["reached_goal"])


def full_episode_seconds(config: TrainConfig) -> float:
    """An episode at least this long lasted the whole episode."""
    return config.env.episode_seconds - 1e-6


def fixed_columns(config: TrainConfig) -> dict[str, float]:
    """The push ceiling and step height of a run without curricula (nan: none)."""
    pushes = config.env.perturbation
    return {PushCurriculum.column: pushes.force_max if pushes.enabled else math.nan,
            StairsCurriculum.column: (config.scenario.sim.stairs.rise
                                      if config.env.task == "stairs" else math.nan)}


class LearningCurve(UpdateCallback):
    """The progress bar, and after each update the row of progress.csv for the rollout it
    trained on."""

    def __init__(self, run_dir: Path, config: TrainConfig, rows: list[dict], clock: WallClock,
                 curricula: list[Curriculum]) -> None:
        super().__init__()
        self.run_dir, self.config, self.rows, self.clock = run_dir, config, rows, clock
        self.curricula = curricula
        self.period = config.scenario.sim.control_period
        self.has_goal = config.env.goal_x(config.scenario.sim) is not None
        self.episodes: list[tuple[float, float, float, bool]] = []
        self.term_sums: dict[str, float] = {}  # each reward term over the update's episodes
        self.recent: list[float] = []
        self.bar = None
        self.start_steps = 0

    def _on_training_start(self) -> None:
        from tqdm import tqdm

        self.start_steps = self.model.num_timesteps
        self.clock.restart()
        self.bar = tqdm(total=self.config.timesteps, initial=self.start_steps,
                        unit="step", dynamic_ncols=True,
                        mininterval=0.5 if sys.stderr.isatty() else 30.0)

    def columns(self) -> dict[str, float]:
        """The curricula's values now, else the run's fixed ones."""
        return {**fixed_columns(self.config), **{c.column: c.value for c in self.curricula}}

    def _on_rollout_end(self) -> None:
        """Take in the rollout's finished episodes and move the bar."""
        for episode in _episodes(self):
            seconds = episode["l"] * self.period
            self.episodes.append((episode["r"], seconds, episode["x"] / seconds,
                                  episode["reached_goal"]))
            add_terms(self.term_sums, episode.get("terms", {}))
            self.recent = (self.recent + [episode["r"]])[-20:]
        steps = self.model.num_timesteps
        self.bar.update(steps - self.bar.n)
        rate = (steps - self.start_steps) / max(self.clock.this_session(), 1e-9)
        reward = np.mean(self.recent) if self.recent else float("nan")
        shown = ""
        for curriculum in self.curricula:
            shown += (f", pushes <= {curriculum.value:.0f} N" if isinstance(curriculum, PushCurriculum)
                      else f", rise {1000 * curriculum.value:.1f} mm")
        self.bar.set_postfix_str(f"sim {steps * self.period:,.0f} s, ep reward {reward:.0f}, "
                                 f"{rate:,.0f} steps/s{shown}")

    def on_update_end(self) -> None:
        steps = self.model.num_timesteps
        sim_s = steps * self.period
        goal = math.nan
        if self.episodes:
            rewards, seconds, speeds, reached = (np.array(c) for c in zip(*self.episodes,
                                                                            strict=True))
            row_stats = (len(rewards), rewards.mean(), seconds.mean(), speeds.mean(),
                         float(np.mean(seconds >= full_episode_seconds(self.config))))
            if self.has_goal:
                goal = float(np.mean(reached))
        else:
            row_stats = (0, math.nan, math.nan, math.nan, math.nan)
        columns = self.columns()
        row = dict(zip(PROGRESS_COLUMNS, (
            steps, sim_s, sim_s / PAPER_TIME_STEP, self.clock.seconds(), *row_stats,
            columns[PushCurriculum.column], goal, columns[StairsCurriculum.column]), strict=True))
        self.rows.append(row | self.term_means())
        self.episodes, self.term_sums = [], {}
        write_progress(self.run_dir, self.rows)

    def term_means(self) -> dict[str, float]:
        """Each named reward term's mean per env step over the update's finished episodes
        (``term_<name>`` columns): what the return is made of, say how often the
        ``servo_effort`` reward charged a saturated servo."""
        steps = sum(seconds for _, seconds, _, _ in self.episodes) / self.period
        if not steps:
            return {}
        return {TERM_COLUMN_PREFIX + name: total / steps for name, total in self.term_sums.items()}

    def _on_training_end(self) -> None:
        self.close()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


class Checkpoints(UpdateCallback):
    """The model, its statistics and state.json after every update, as ``model.zip`` and,
    every ``checkpoint_every`` steps, numbered in ``checkpoints/``. ``trained_steps`` counts
    the env steps of the updates done: an interrupted rollout was never trained on."""

    def __init__(self, run_dir: Path, config: TrainConfig, venv, clock: WallClock,
                 curricula: list[Curriculum]) -> None:
        super().__init__()
        self.run_dir, self.config, self.venv, self.clock = run_dir, config, venv, clock
        self.curricula = curricula
        self.next_checkpoint = 0
        self.trained_steps = 0

    def _on_training_start(self) -> None:
        self.trained_steps = self.num_timesteps = self.model.num_timesteps
        every = self.config.checkpoint_every
        self.next_checkpoint = (self.num_timesteps // every + 1) * every

    def on_update_end(self) -> None:
        steps = self.num_timesteps = self.trained_steps = self.model.num_timesteps
        # Numbered, but not at the budget's end: train() saves that checkpoint after learn.
        numbered = self.next_checkpoint <= steps < self.config.timesteps
        if numbered:
            while self.next_checkpoint <= steps:
                self.next_checkpoint += self.config.checkpoint_every
        self.save(numbered=numbered)

    def state(self, finished: bool) -> dict:
        state = {"env_steps": self.num_timesteps, "wall_seconds": self.clock.seconds(),
                 "finished": finished}
        state.update({c.column: c.value for c in self.curricula})
        return state

    def save(self, numbered: bool) -> Path:
        path = save_model_and_statistics(self.model, self.venv, self.run_dir,
                                         self.num_timesteps if numbered else None)
        write_state(self.run_dir, self.state(finished=False))
        return path


def training_callbacks(run_dir: Path, config: TrainConfig, venv, rows: list[dict],
                       state: dict) -> tuple[TrainingCallbacks, LearningCurve, Checkpoints]:
    """A run's callbacks in their order, with its learning curve and checkpoints (which
    train() uses after ``learn``). ``rows`` and ``state`` continue a resumed run."""
    clock = WallClock(float(state.get("wall_seconds", 0.0)))
    curricula: list[Curriculum] = []
    if config.push_curriculum.enabled:
        curricula.append(PushCurriculum(venv, config, state))
    if config.stairs_curriculum.enabled:
        curricula.append(StairsCurriculum(venv, config, state))
    curve = LearningCurve(run_dir, config, rows, clock, curricula)
    checkpoints = Checkpoints(run_dir, config, venv, clock, curricula)
    callbacks = TrainingCallbacks([UpdateThreads(config.ppo.torch_threads), curve, *curricula,
                                   checkpoints])
    return callbacks, curve, checkpoints
