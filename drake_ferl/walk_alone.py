"""Does a reference gait walk on its own? A short closed-loop simulation, as a feasibility check.

The feasibility pass checks the nominal motion (reach, rates, ZMP, torques). It cannot tell
whether that motion is a *stable* limit cycle of the compliant simulated robot: the first
optimised gaits passed every check and still fell within 2 s when played alone, rocking in
roll, while the hand-set default, which fails the ZMP check, walked (analysis/gait_opt/README).
This check plays the reference alone (w = 0, the policy's action held at zero) in the same
Drake diagram that ``play``, ``evaluate`` and training use, from a few seeds of the scenario's
initial joint noise, and passes when every rollout stays up for the whole horizon.

Its margin is the smallest distance of the trunk's tilt from the fall threshold over all
rollouts (rad; degrees in the extra fields), and its time is when that happens (s since the
gait started, not into the sampled cycle as for the other checks).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from drake_ferl.checks import Check, CheckResult
from drake_ferl.config import CaptureStepConfig, ControlConfig, GaitConfig, Scenario, SimConfig

if TYPE_CHECKING:
    from drake_ferl.rollout import Rollout

DEFAULT_SECONDS = 10.0  # simulated per rollout: about 13 cycles of the default gait after its ramp
DEFAULT_SEEDS = (0, 1, 2)


@dataclasses.dataclass(frozen=True)
class WalkRollout:
    """One rollout of the reference alone."""

    seed: int
    fell: bool
    fall_time: float | None
    distance_x: float
    lateral_drift: float
    peak_tilt: float  # rad, largest trunk tilt before the fall (or over the horizon)
    peak_tilt_time: float  # s


def walking_scenario(capture_step: CaptureStepConfig | None = None,
                     torque_speed_servo: bool = False) -> Scenario:
    """The scenario the walking check plays a gait in: the default one, on the torque-speed
    servo (``sim.servo_torque_speed``) when asked, and with ``capture_step`` on the
    capture-step reference (a variant; enabled whatever the config says)."""
    control = ControlConfig() if capture_step is None else ControlConfig(
        capture_step=dataclasses.replace(capture_step, enabled=True))
    return Scenario(sim=SimConfig(servo_torque_speed=torque_speed_servo), control=control)


def alone_scenario(gait: GaitConfig, scenario: Scenario | None = None) -> Scenario:
    """``scenario`` (default: ``Scenario()``) with ``gait`` as its reference and w = 0: the
    reference alone, in either simulator."""
    base = scenario or Scenario()
    return dataclasses.replace(base, gait=gait,
                               control=dataclasses.replace(base.control, weight=0.0))


def check_horizon(seconds: float, seeds: Sequence[int]) -> None:
    """Refuse a walking check without time or seeds."""
    if seconds <= 0:
        raise ValueError(f"seconds must be > 0, got {seconds}")
    if not seeds:
        raise ValueError("at least one seed is needed")


def reference_alone(gait: GaitConfig, scenario: Scenario | None = None) -> Rollout:
    """A rollout of ``gait`` alone in ``scenario`` (default: ``Scenario()``): w = 0, the
    policy's action held at zero, no pusher. Reset it with a seed before each run."""
    from drake_ferl.diagram import build_diagram
    from drake_ferl.rollout import Rollout

    return Rollout(build_diagram(alone_scenario(gait, scenario), action_source="zero",
                                 include_pusher=False))


def rollout_reference(gait: GaitConfig, seconds: float = DEFAULT_SECONDS,
                      seeds: Sequence[int] = DEFAULT_SEEDS,
                      scenario: Scenario | None = None) -> list[WalkRollout]:
    """Play ``gait`` alone (w = 0) for ``seconds`` from each seed; one diagram for all."""
    from drake_ferl.rollout import trace_tilt

    check_horizon(seconds, seeds)
    rollout = reference_alone(gait, scenario)
    results = []
    for seed in seeds:
        rollout.reset(np.random.default_rng(seed))
        run = rollout.run(seconds, record=True, stop_on_fall=True)
        trace = run.trace
        tilt = trace_tilt(trace)
        worst = int(np.argmax(tilt))
        results.append(WalkRollout(seed=int(seed), fell=run.fell, fall_time=run.fall_time,
                                   distance_x=run.distance_x, lateral_drift=run.lateral_drift,
                                   peak_tilt=float(tilt[worst]),
                                   peak_tilt_time=float(trace["time"][worst])))
    return results


class WalksAlone(Check):
    """The reference played alone stays up from every seed. Margin: the trunk tilt's smallest
    distance to the fall threshold (rad)."""

    name, unit = "walks_alone", "rad"

    def run(self, gait: GaitConfig, seconds: float = DEFAULT_SECONDS,
            seeds: Sequence[int] = DEFAULT_SEEDS, scenario: Scenario | None = None) -> CheckResult:
        """The check's result for ``gait`` (see the module docstring)."""
        base = scenario or Scenario()
        rollouts = rollout_reference(gait, seconds, seeds, base)
        max_tilt = base.fall.max_tilt
        margins = [max_tilt - r.peak_tilt for r in rollouts]
        worst = int(np.argmin(margins))
        fallen = [r for r in rollouts if r.fell]
        if fallen:
            first = min(fallen, key=lambda r: r.fall_time)
            where = f"seed {first.seed} fell at {first.fall_time:.2f} s"
            worst_time = first.fall_time
        else:
            where = f"seed {rollouts[worst].seed}, peak trunk tilt"
            worst_time = rollouts[worst].peak_tilt_time
        return self.result(
            not fallen, float(min(margins)), float(worst_time), None, where,
            seconds=float(seconds), seeds=[int(s) for s in seeds],
            survived=len(rollouts) - len(fallen), rollouts=len(rollouts),
            worst_margin_deg=float(np.degrees(min(margins))),
            max_tilt_deg=float(np.degrees(max_tilt)),
            mean_distance_x=float(np.mean([r.distance_x for r in rollouts])),
            per_seed=[dataclasses.asdict(r) for r in rollouts])

    @staticmethod
    def describe_result(check: CheckResult) -> str:
        x = check.extra
        return (f"{x['survived']} of {x['rollouts']} rollouts of {x['seconds']:g} s stay up "
                f"(w = 0, seeds {x['seeds']}); tilt margin {x['worst_margin_deg']:.1f} deg "
                f"to the {x['max_tilt_deg']:.0f} deg fall threshold ({check.where}, "
                f"{check.worst_time:.2f} s); mean distance {x['mean_distance_x']:.2f} m")
