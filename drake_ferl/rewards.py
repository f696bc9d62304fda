"""The rewards of Table III as named terms, and the named variants beside them.

Each reward function maps a ``RewardState`` to a dict of named terms; the step reward is
their sum, and the env reports every term in ``info["reward_terms"]``.

Reading of Table III (Unity is y-up, Drake z-up):
- r_s = -0.01 (theta_roll + theta_pitch + theta_yaw): the trunk's absolute deviation angles,
  in degrees (Unity reports Euler angles in degrees; in radians the term would vanish). We
  use Drake's roll-pitch-yaw of the trunk in the world frame, each in (-180, 180].
- r_a, walking: 3 exp(-|v_x - 0.3|), v_x the trunk's forward (world x) velocity.
- r_a, stairs: exp(-|v_x - 0.3|) + p_y + p_x, where the paper's p_y is the height (our world
  z of the trunk origin) and p_x the forward position (our world x; the robot starts at 0).
- r_l: +1 per step (walking) and -2 per step (stairs).

Beside Table III, the ``servo_effort`` variant charges the steps in which a servo reached its
torque limit (it needs ``RewardState.effort_fraction``; ``reads_effort`` says which rewards
do), and ``fall_charge`` gives the ``fall`` term of the episode rule
``EnvConfig.charge_falls``: a fall pays the negative living reward of the steps it cuts off.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable

import numpy as np


@dataclasses.dataclass(frozen=True)
class RewardState:
    """What the rewards look at, after one control step."""

    roll: float  # rad, trunk roll-pitch-yaw in the world frame
    pitch: float
    yaw: float
    velocity: np.ndarray  # (3,) m/s, trunk origin, world frame
    position: np.ndarray  # (3,) m, trunk origin, world frame
    target_speed: float  # m/s
    # (10,) each servo's largest |joint torque| / effort limit over the step's plant steps,
    # joint order; None where not read (only the rewards that ``reads_effort`` read it)
    effort_fraction: np.ndarray | None = None
    # a push acted within ``EnvConfig.saturation_grace`` of this step (the env's schedule);
    # the servo_effort reward does not charge saturation then
    pushed: bool = False


def _stability(s: RewardState) -> float:
    return -0.01 * float(np.degrees(abs(s.roll) + abs(s.pitch) + abs(s.yaw)))


def paper_walk(s: RewardState) -> dict[str, float]:
    """Table III, task I: walking on flat ground."""
    return {"alive": 1.0, "stability": _stability(s),
            "velocity": 3.0 * float(np.exp(-abs(s.velocity[0] - s.target_speed)))}


def paper_stairs(s: RewardState) -> dict[str, float]:
    """Table III, task II: climbing the stairs."""
    return {"alive": -2.0, "stability": _stability(s),
            "velocity": float(np.exp(-abs(s.velocity[0] - s.target_speed))),
            "height": float(s.position[2]), "forward": float(s.position[0])}


def straight_walk(s: RewardState) -> dict[str, float]:
    """Table III, task I, plus two terms that ask for a straight walk. The legs have no hip
    yaw, so the heading drifts unless the reward asks for it; Table III's yaw share of r_s
    (0.01 per degree) was too weak: a w = 0.2 policy drifted 2 m sideways in 25 s. Both new
    terms use observed quantities (the trunk quaternion and velocity)."""
    terms = paper_walk(s)
    terms["heading"] = -10.0 * abs(s.yaw)  # rad: 0.1 rad (5.7 deg) costs 1 per step
    terms["lateral_velocity"] = -1.0 * abs(float(s.velocity[1]))  # m/s
    return terms


PROGRESS_GAIN = 3.0  # per m/s of the trunk's climb rate, forward plus up (stairs_progress)


def stairs_progress(s: RewardState) -> dict[str, float]:
    """Table III, task II, plus a progress term: PROGRESS_GAIN (v_x + v_z), the rate at which
    the trunk gains forward position and height. Table III's p_x + p_y pay for where the trunk
    is, every step, so a step climbed pays 15 mm per control step from then on; this term pays
    for the climbing itself when it happens (at the stairs reference's 0.076 m/s, 0.23 per
    step). Summed over an episode it is about PROGRESS_GAIN / control period times the
    distance and height gained, whatever the path: a potential-like term."""
    terms = paper_stairs(s)
    terms["progress"] = PROGRESS_GAIN * float(s.velocity[0] + s.velocity[2])
    return terms


SATURATED = 0.99  # of the effort limit: a servo at its torque limit (gait_quality's test too)
def servo_effort_walk(s: RewardState, cost: float) -> dict[str, float]:
    """Table III, task I, plus a ``saturation`` term: -``cost`` for a step in which
    any servo reached SATURATED of its torque limit (in any of its plant steps). Issue 18's
    push walkers bought their survival with saturated servos as they trained (10 % of the
    time at the 491 k checkpoint, over 28 % later, analysis/pushes/recovery_timing/); a FERL
    gait must stay under 5 % (gait_quality's ``torque_saturated_fraction``, the same test on
    every plant step). ``cost`` is ``EnvConfig.saturation_cost``. A ``pushed`` step is not
    charged (the term is 0): the FERL criterion is measured walking alone, and a recovery
    may need the servos' full torque."""
    if s.effort_fraction is None:
        raise ValueError("the servo_effort reward needs the joint torques "
                         "(RewardState.effort_fraction), and this engine gave none")
    terms = paper_walk(s)
    saturated = not s.pushed and bool(np.any(s.effort_fraction >= SATURATED))
    terms["saturation"] = -cost * float(saturated)
    return terms


RewardFn = Callable[[RewardState], dict[str, float]]

_READS_EFFORT: frozenset[RewardFn] = frozenset({servo_effort_walk})


def reads_effort(reward: RewardFn | None) -> bool:
    """Whether ``reward`` looks at the joint torques (so a rollout must read them)."""
    return getattr(reward, "func", reward) in _READS_EFFORT

def add_terms(total: dict[str, float], terms: dict[str, float]) -> None:
    """Add each named term of ``terms`` into the running sums ``total`` (in place): an
    episode's terms over its steps, or an update's over its episodes."""
    for name, value in terms.items():
        total[name] = total.get(name, 0.0) + float(value)


FALL_TERM = "fall"


def fall_charge(terms: dict[str, float], steps_left: int,
                cap: int | None = None) -> dict[str, float]:
    """The term a fall adds under ``EnvConfig.charge_falls``: the step's living reward
    (``alive``) for each of the ``steps_left`` steps the fall cuts off (at most ``cap`` of
    them, ``EnvConfig.fall_charge_cap``), when that reward is negative (the stairs' r_l = -2),
    so that no fall ends a costly episode early. Empty for walking, whose r_l = +1 a fall
    already forgoes."""
    alive = terms.get("alive", 0.0)
    charged = steps_left if cap is None else min(steps_left, cap)
    return {FALL_TERM: alive * charged} if alive < 0 and charged > 0 else {}

# variant name -> task -> reward function. "paper" is the default of every task.
REWARDS: dict[str, dict[str, RewardFn]] = {
    "paper": {"walk": paper_walk, "stairs": paper_stairs},
    "straight": {"walk": straight_walk},
    "progress": {"stairs": stairs_progress},
    "servo_effort": {"walk": servo_effort_walk},
}


def reward_function(variant: str, task: str, saturation_cost: float | None = None) -> RewardFn:
    """The reward of ``variant`` for ``task``; ``saturation_cost`` (``EnvConfig``'s) is
    needed by the rewards that read the servos' effort."""
    from drake_ferl.config_io import ConfigError

    if variant not in REWARDS:
        raise ConfigError(f"unknown reward variant {variant!r} (known: {', '.join(REWARDS)})")
    if task not in REWARDS[variant]:
        raise ConfigError(f"reward variant {variant!r} has no {task!r} task")
    reward = REWARDS[variant][task]
    if reads_effort(reward):
        if saturation_cost is None:
            raise ConfigError(f"reward variant {variant!r} needs env.saturation_cost")
        return functools.partial(reward, cost=saturation_cost)
    return reward
