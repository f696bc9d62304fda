"""One trial: walk a policy in the closed-loop diagram, push it, and record what happened.

Each process builds a policy's diagram once (``_SIMULATIONS``) and reuses it for every trial
of that policy; the workers of ``backends`` call ``run_trial``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from drake_ferl.cli import UsageError
from drake_ferl.config import Scenario
from drake_ferl.config_io import ConfigError, from_dict
from drake_ferl.montecarlo.sampling import (
    applied_impulse,
    direction_vector,
    push_cycle,
    sample_trial,
    trial_rng,
)
from drake_ferl.montecarlo.settings import MonteCarloConfig, PolicySpec


def recover_time(times: np.ndarray, tilt: np.ndarray, push_time: float, threshold: float,
                 fell: bool) -> float | None:
    """Seconds from ``push_time`` until ``tilt`` is under ``threshold`` for good (see the
    module docstring); None after a fall or if it is above at the last sample."""
    if fell:
        return None
    after = times >= push_time - 1e-9
    t, a = times[after], tilt[after]
    above = np.flatnonzero(a >= threshold)
    if above.size == 0:
        return 0.0
    last = int(above[-1])
    if last == len(a) - 1:
        return None
    return float(t[last + 1] - push_time)


@dataclasses.dataclass
class TrialSimulation:
    ferl: object
    rollout: object
    scenario: Scenario


_SIMULATIONS: dict[PolicySpec, TrialSimulation] = {}  # per process: built once, reused per trial


def policy_scenario(policy: PolicySpec) -> Scenario:
    """The scenario a policy walks in (validates a run folder without loading its model)."""
    from drake_ferl.evaluate import (
        on_torque_speed_servo,
        reference_scenario,
        run_env_config,
        scenario_for_task,
    )

    if policy.run_dir is None:
        scenario = reference_scenario(policy.gait, policy.capture_step)
    else:
        from drake_ferl.policy_io import CONFIG_FILE, read_run_config

        try:
            scenario = from_dict(Scenario, read_run_config(Path(policy.run_dir))["scenario"],
                                 "scenario")
        except ConfigError as error:
            raise UsageError(f"{Path(policy.run_dir) / CONFIG_FILE}: {error}") from None
        scenario = scenario_for_task(scenario,
                                     run_env_config(Path(policy.run_dir), perturb=None).task)
    return on_torque_speed_servo(scenario, policy.torque_speed_servo)


def build_simulation(policy: PolicySpec, meshcat=None) -> TrialSimulation:
    """The closed-loop diagram (with a Pusher) of ``policy`` and a Rollout over it."""
    from drake_ferl.diagram import build_closed_loop
    from drake_ferl.rollout import Rollout

    scenario = policy_scenario(policy)
    act, include_phase = None, False
    if policy.run_dir is not None:
        import torch

        from drake_ferl.policy_io import load_policy

        torch.set_num_threads(1)  # the same arithmetic in every process
        loaded = load_policy(policy.run_dir)
        act, include_phase = loaded.act, loaded.include_phase
        if policy.mirror != "none":
            from drake_ferl.mirror import with_mirror
            from drake_ferl.robot import load_robot

            act = with_mirror(act, policy.mirror, load_robot(scenario.sim.sdf_path),
                              include_phase)
    ferl = build_closed_loop(scenario, act, include_phase=include_phase, include_pusher=True,
                             meshcat=meshcat)
    return TrialSimulation(ferl, Rollout(ferl), scenario)


def run_trial(policy: PolicySpec, settings: MonteCarloConfig, index: int) -> dict:
    """Trial ``index`` of ``policy``: its JSON-ready record. Reuses this process's diagram."""
    simulation = _SIMULATIONS.get(policy)
    if simulation is None:
        simulation = _SIMULATIONS[policy] = build_simulation(policy)
    return simulate_trial(simulation, policy, settings, index)


def simulate_trial(simulation: TrialSimulation, policy: PolicySpec, settings: MonteCarloConfig,
                   index: int, *, on_reset: Callable[[], None] | None = None) -> dict:
    """Trial ``index`` on a built simulation; ``on_reset`` runs after the reset (e.g. to start
    a Meshcat recording)."""
    scenario = simulation.scenario
    rng = trial_rng(settings.seed, index)
    sampled = sample_trial(rng, settings, scenario.gait)
    primary = sampled[0]
    time_step = scenario.sim.time_step
    simulation.rollout.reset(rng, [s.push for s in sampled])  # then draws the joint noise
    if on_reset is not None:
        on_reset()
    record = {
        "policy": policy.label, "run_dir": policy.run_dir, "index": index,
        "seed": settings.seed, "seed_sequence": [settings.seed, index],
        "force": list(primary.push.force), "magnitude": primary.magnitude,
        "duration": primary.push.duration, "impulse": primary.push.impulse,
        "impulse_applied": applied_impulse(primary.push, time_step),
        "direction": primary.direction, "direction_vector": direction_vector(primary.direction).tolist(),
        "phase": primary.phase, "time": primary.push.time,
        "cycle": push_cycle(scenario.gait, settings.cycles_after_ramp),
        "pushes_per_cycle": len(sampled),
        "pushes": [{"time": s.push.time, "phase": s.phase, "duration": s.push.duration,
                    "force": list(s.push.force), "magnitude": s.magnitude,
                    "direction": s.direction, "impulse": s.push.impulse} for s in sampled],
        "impulse_total": float(sum(s.push.impulse for s in sampled)),
        "horizon": settings.horizon, "recover_tilt": settings.recover_tilt,
    }
    result = simulation.rollout.run(settings.horizon, stop_on_fall=True, record=True)
    if result.simulator_error is not None:  # e.g. the contact solver failing under a huge push
        record.update(survived=None, fell=None, fall_time=None, recover_time=None,
                      peak_tilt=None, distance_x=None, lateral_drift=None,
                      simulator_error=result.simulator_error)
        return record
    trace = result.trace
    from drake_ferl.rollout import trace_tilt

    tilt = trace_tilt(trace)
    after = trace["time"] >= primary.push.time - 1e-9
    record.update(
        survived=not result.fell, fell=result.fell, fall_time=result.fall_time,
        recover_time=recover_time(trace["time"], tilt, primary.push.time,
                                  math.radians(settings.recover_tilt), result.fell),
        peak_tilt=float(np.degrees(tilt[after].max())) if after.any() else None,
        distance_x=result.distance_x, lateral_drift=result.lateral_drift, simulator_error=None)
    return record
