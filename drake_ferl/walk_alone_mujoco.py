"""Does a reference gait walk on its own in the second simulator? ``walks_alone`` in MuJoCo.

``walks_alone`` plays the reference in Drake only, and some references that pass it near the
servo's speed limit walk less surely in MuJoCo: the 67.5-72.5 mm roll-lift references stay up
10 s in Drake from seeds 0-2 and fall in MuJoCo from one or two of them
(analysis/gait_walk_0.3/mujoco_walk/). A reference meant for the real robot should not hang on
one contact model. This check plays
the same reference alone (w = 0) in MuJoCo, through ``sim2sim``'s model and controller (the
capture-step reference included, on the same servo), from the same seeds of the initial joint
noise as ``walks_alone``, and passes when every rollout stays up for the whole horizon.

Its margin is the shortest time a rollout stayed up less the horizon (s): 0 when all stay up,
negative by how early the first one fell. MuJoCo needs the ``mujoco`` extra.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from drake_ferl.checks import Check, CheckResult
from drake_ferl.config import EnvConfig, GaitConfig, Scenario
from drake_ferl.walk_alone import (
    DEFAULT_SECONDS,
    DEFAULT_SEEDS,
    WalksAlone,
    alone_scenario,
    check_horizon,
)


def rollout_reference_mujoco(gait: GaitConfig, seconds: float = DEFAULT_SECONDS,
                             seeds: Sequence[int] = DEFAULT_SEEDS,
                             scenario: Scenario | None = None) -> list[dict]:
    """Play ``gait`` alone (w = 0) in MuJoCo for ``seconds`` from each seed: per seed
    ``sim2sim``'s episode keys (survival_time, fell, distance_x, lateral_drift, ...)."""
    from drake_ferl.rollout import episode_rules
    from drake_ferl.sim2sim import MujocoEpisodes

    check_horizon(seconds, seeds)
    alone = alone_scenario(gait, scenario)
    runner = MujocoEpisodes(alone)
    rules = episode_rules(EnvConfig(), alone.sim)
    return [{"seed": int(seed), **runner.run(seconds, np.random.default_rng(seed), (), rules)}
            for seed in seeds]


class WalksAloneMujoco(Check):
    """The reference played alone in MuJoCo stays up from every seed. Margin: the shortest
    rollout's time up less the horizon (s; 0 when none fell)."""

    name, unit = "walks_alone_mujoco", "s"

    def run(self, gait: GaitConfig, seconds: float = DEFAULT_SECONDS,
            seeds: Sequence[int] = DEFAULT_SEEDS, scenario: Scenario | None = None) -> CheckResult:
        """The check's result for ``gait`` (see the module docstring)."""
        rollouts = rollout_reference_mujoco(gait, seconds, seeds, scenario)
        shortest = min(rollouts, key=lambda r: r["survival_time"])
        fallen = [r for r in rollouts if r["fell"]]
        where = (f"seed {shortest['seed']} fell at {shortest['survival_time']:.2f} s" if fallen
                 else "every seed stayed up")
        return self.result(
            not fallen, float(shortest["survival_time"] - seconds) if fallen else 0.0,
            float(shortest["survival_time"]), None, where,
            seconds=float(seconds), seeds=[int(s) for s in seeds],
            survived=len(rollouts) - len(fallen), rollouts=len(rollouts),
            mean_distance_x=float(np.mean([r["distance_x"] for r in rollouts])),
            per_seed=[{k: r[k] for k in ("seed", "fell", "survival_time", "distance_x",
                                          "lateral_drift")} for r in rollouts])

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        x = check.extra
        return (f"{x['survived']} of {x['rollouts']} rollouts of {x['seconds']:g} s stay up in "
                f"MuJoCo (w = 0, seeds {x['seeds']}; {check.where}); mean distance "
                f"{x['mean_distance_x']:.2f} m")


def walking_checks(mujoco: bool = False) -> list[Check]:
    """The walking checks of the feasibility pass: ``walks_alone``, and with ``mujoco``
    ``walks_alone_mujoco`` too."""
    return [WalksAlone(), WalksAloneMujoco()] if mujoco else [WalksAlone()]
