"""``python -m drake_ferl.play``: simulate the KHR-3HV closed loop and record what it does.

With no ``--policy`` it plays the reference gait alone (w = 0). With ``--policy RUN_DIR``
it runs the trained policy of a run folder through the PolicySystem, with that run's saved
observation normalisation and scenario.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

from drake_ferl.cli import (
    TORQUE_SPEED_SERVO_HELP,
    UsageError,
    check_writable_outputs,
    describe,
    require_at_least,
    run_main,
    write_csv,
    write_json,
)
from drake_ferl.config import EnvConfig, GaitConfig, Scenario
from drake_ferl.config_io import atomic_write_text, load_config, with_overrides
from drake_ferl.diagram import build_closed_loop
from drake_ferl.rollout import Rollout, episode_rules
from drake_ferl.viewer import DEFAULT_MESHCAT_HOST, start_meshcat

CONNECT_WAIT_SECONDS = 30.0  # --meshcat: how long to wait for a browser before starting


@dataclasses.dataclass(frozen=True)
class PlayConfig:
    """Defaults of ``play`` that are not part of the scenario."""

    seconds: float = 10.0  # s simulated
    seed: int = 0  # seeds the initial-state noise (and any other randomness)
    stop_on_fall: bool = False  # stop at the fall instead of simulating on


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m drake_ferl.play", description=describe(__doc__))
    p.add_argument("--weight", type=float, help="RL weight w in [0, 1]; 0 is the reference alone "
                   "(default: 0, or the run's weight with --policy)")
    p.add_argument("--policy", type=Path, metavar="RUN_DIR", help="a training run folder")
    p.add_argument("--seconds", type=float, help=f"simulated time (default {PlayConfig.seconds})")
    p.add_argument("--terrain", choices=("flat", "stairs"), help="default: flat, or the run's")
    p.add_argument("--seed", type=int, help=f"random seed (default {PlayConfig.seed})")
    p.add_argument("--torque-speed-servo", action="store_true", help=TORQUE_SPEED_SERVO_HELP)
    p.add_argument("--gait", type=Path, metavar="FILE.yaml", help="reference gait parameters")
    p.add_argument("--sdf", type=Path, metavar="FILE.sdf", help="robot model (default: sdf/khr3hv.sdf)")
    p.add_argument("--stop-on-fall", action="store_true", default=None,
                   help="end the simulation when the robot falls")
    p.add_argument("--html", type=Path, metavar="FILE", help="write a self-contained Meshcat replay")
    p.add_argument("--meshcat", action="store_true",
                   help="show the run live in Meshcat, at real-time speed")
    p.add_argument("--meshcat-host", default=DEFAULT_MESHCAT_HOST,
                   help=f"the address Meshcat listens on (default {DEFAULT_MESHCAT_HOST}: this "
                        "machine only; 0.0.0.0 opens it to the network)")
    p.add_argument("--trace", type=Path, metavar="FILE.csv", help="write one row per control step")
    p.add_argument("--json", type=Path, metavar="FILE", help="write a summary")
    return p


def scenario_for(args: argparse.Namespace, base: Scenario) -> Scenario:
    """The scenario named by the command line, on top of ``base``."""
    gait = load_config(GaitConfig, args.gait) if args.gait else base.gait
    sim = with_overrides(base.sim, terrain=args.terrain, sdf=str(args.sdf.resolve()) if args.sdf else None,
                         servo_torque_speed=True if args.torque_speed_servo else None)
    control = with_overrides(base.control, weight=args.weight)
    return dataclasses.replace(base, gait=gait, sim=sim, control=control)


def _play(args: argparse.Namespace) -> int:
    settings = with_overrides(PlayConfig(), seconds=args.seconds, seed=args.seed,
                              stop_on_fall=args.stop_on_fall)
    if not (np.isfinite(settings.seconds) and settings.seconds > 0):
        raise UsageError(f"--seconds must be a finite number > 0, got {settings.seconds}")
    require_at_least(settings.seed, 0, "--seed")
    check_writable_outputs(args.html, args.trace, args.json)
    if args.weight is not None and not 0.0 <= args.weight <= 1.0:
        raise UsageError(f"--weight must be in [0, 1], got {args.weight}")
    policy = None
    include_phase = False
    if args.policy is not None:
        from drake_ferl.policy_io import load_policy

        loaded = load_policy(args.policy)
        policy, base, include_phase = loaded.act, loaded.scenario, loaded.include_phase
    else:
        if args.weight not in (None, 0.0):
            raise UsageError(f"--weight {args.weight} needs --policy: without a policy only the "
                             "reference plays (w = 0)")
        base = dataclasses.replace(Scenario(), control=with_overrides(Scenario().control,
                                                                      weight=0.0))
    scenario = scenario_for(args, base)
    meshcat = None
    if args.html or args.meshcat:
        meshcat = start_meshcat(args.meshcat_host)
    ferl = build_closed_loop(scenario, policy, include_phase=include_phase, include_pusher=False,
                             meshcat=meshcat)
    rollout = Rollout(ferl)
    rollout.reset(np.random.default_rng(settings.seed))
    if args.meshcat:
        _wait_for_a_browser(meshcat)
        rollout.simulator.set_target_realtime_rate(1.0)
    if args.html:
        ferl.visualizer.StartRecording()
    # scored as evaluate scores it, but a replay does not stop at the stairs' top
    rules = dataclasses.replace(episode_rules(_scored_env(args, scenario), scenario.sim),
                                goal_x=None)
    result = rollout.run(settings.seconds, record=bool(args.trace),
                         stop_on_fall=settings.stop_on_fall, rules=rules)
    summary = {**result.summary(), "weight": scenario.control.weight,
               "reference": scenario.control.reference, "terrain": scenario.sim.terrain,
               "seed": settings.seed, "policy": str(args.policy) if args.policy else None,
               "nominal_speed": scenario.gait.nominal_speed}
    if args.trace:
        write_csv(args.trace, result.trace)
    if args.json:
        write_json(args.json, summary)
    if args.html:
        ferl.visualizer.StopRecording()
        ferl.visualizer.PublishRecording()
        atomic_write_text(args.html, meshcat.StaticHtml())
    fell = f"fell at {result.fall_time:.2f} s" if result.fell else "did not fall"
    print(f"simulated {result.seconds_simulated:.2f} s: {fell}; walked "
          f"{result.distance_x:.3f} m forward (mean {result.mean_vx:.3f} m/s), "
          f"{result.lateral_drift:.3f} m sideways")
    for path in (args.trace, args.json, args.html):
        if path:
            print(f"wrote {path}")
    return 0


def _scored_env(args: argparse.Namespace, scenario: Scenario) -> EnvConfig:
    """The reward and episode rules the walk is scored by: the run's (as ``evaluate`` scores
    it), or the task's defaults for the reference alone."""
    task = "stairs" if scenario.sim.terrain == "stairs" else "walk"
    if args.policy is None:
        return with_overrides(EnvConfig(), task=task)
    from drake_ferl.evaluate import run_env_config

    return with_overrides(run_env_config(args.policy, perturb=False), task=task)


def _wait_for_a_browser(meshcat) -> None:
    """Give the user time to open the live view before the robot starts walking."""
    import time

    print(f"open {meshcat.web_url()} in a browser; starting when it connects (at most "
          f"{CONNECT_WAIT_SECONDS:.0f} s)", flush=True)
    deadline = time.monotonic() + CONNECT_WAIT_SECONDS
    while meshcat.GetNumActiveConnections() == 0 and time.monotonic() < deadline:
        time.sleep(0.2)


def main(argv: list[str] | None = None) -> int:
    return run_main(_play, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
