"""``python -m drake_ferl.export RUN_DIR --onnx FILE [--angles FILE.csv]``: the policy as one file.

Writes the run's deterministic policy as ONNX (``drake_ferl.onnx_policy``: observation
normalisation and action clip folded in, the servo-command recipe and the scenario in its
metadata), checks it with ``onnx.checker`` and checks that onnxruntime gives the safe policy
files' actions on a rollout's observations. ``--angles`` also runs the ONNX policy closed loop
in Drake and writes the commanded joint angles ``q_cmd`` at every control step (50 Hz), in
radians: the KHR-3HV's ICS servos take positions in their own units, and no mapping from
radians to those units is documented in the robot's sources (docs of the design card), so the
file gives radians only.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from drake_ferl.cli import (
    UsageError,
    check_writable_outputs,
    describe,
    require_at_least,
    run_main,
    write_csv,
)
from drake_ferl.config_io import atomic_write_bytes

AGREEMENT = 1e-5  # onnxruntime against the safe policy files, per action
CHECK_OBSERVATIONS = 250  # control steps of a rollout whose observations check the export


def export_policy(run_dir: Path, onnx_path: Path):
    """Write ``run_dir``'s policy to ``onnx_path`` (atomically); returns it opened."""
    from drake_ferl.onnx_policy import OnnxPolicy, policy_graph, policy_metadata
    from drake_ferl.policy_io import load_policy
    from drake_ferl.robot import load_robot

    loaded = load_policy(run_dir)
    scenario = loaded.scenario
    robot = load_robot(scenario.sim.sdf_path)
    metadata = policy_metadata(
        scenario, span=robot.span(scenario.control.span_fraction), lower=robot.lower,
        upper=robot.upper, joint_names=list(robot.joint_names),
        include_phase=loaded.include_phase, source=str(run_dir))
    metadata["symmetric_policy"] = json.dumps(loaded.mirror is not None)
    model = policy_graph(loaded.actor, loaded.normalizer, metadata, loaded.mirror)
    atomic_write_bytes(onnx_path, model.SerializeToString())
    return OnnxPolicy.load(onnx_path, loaded.num_observations, loaded.actor.num_actions), loaded


def rollout_observations(policy, scenario, include_phase: bool, steps: int,
                         seed: int) -> np.ndarray:
    """The raw observations of ``steps`` control steps of ``policy`` closed loop."""
    from drake_ferl.diagram import build_closed_loop
    from drake_ferl.rollout import Rollout

    ferl = build_closed_loop(scenario, policy, include_phase=include_phase, include_pusher=False)
    rollout = Rollout(ferl)
    rollout.reset(np.random.default_rng(seed))
    period = scenario.sim.control_period
    rows = []
    for k in range(steps):
        rollout.simulator.AdvanceTo(k * period)
        rows.append(ferl.observation_port.Eval(rollout.context).copy())
    return np.array(rows)


def commanded_angles(policy, scenario, include_phase: bool, seconds: float,
                     seed: int) -> dict[str, np.ndarray]:
    """``time`` and each joint's q_cmd [rad] at every control step of a closed-loop run."""
    from drake_ferl.diagram import build_closed_loop
    from drake_ferl.rollout import Rollout

    ferl = build_closed_loop(scenario, policy, include_phase=include_phase, include_pusher=False)
    rollout = Rollout(ferl)
    rollout.reset(np.random.default_rng(seed))
    adder_context = ferl.adder.GetMyContextFromRoot(rollout.context)
    period = scenario.sim.control_period
    n = ferl.robot.num_joints
    times, rows = [], []
    for k in range(int(round(seconds / period)) + 1):
        rollout.simulator.AdvanceTo(k * period)
        times.append(k * period)
        rows.append(ferl.adder.desired_state_port.Eval(adder_context)[:n].copy())
    q = np.array(rows)
    return {"time": np.array(times),
            **{f"{name}_rad": q[:, i] for i, name in enumerate(ferl.robot.joint_names)}}


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m drake_ferl.export", description=describe(__doc__))
    p.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run or shipped policy folder")
    p.add_argument("--onnx", type=Path, required=True, metavar="FILE.onnx")
    p.add_argument("--angles", type=Path, metavar="FILE.csv",
                   help="also write q_cmd [rad] at 50 Hz of a closed-loop run of the ONNX file")
    p.add_argument("--seconds", type=float, default=10.0,
                   help="with --angles: how long the run is (default 10 s)")
    p.add_argument("--seed", type=int, default=1000,
                   help="initial-state noise seed of the runs (default 1000)")
    return p


def _export(args: argparse.Namespace) -> int:
    import math

    if not (math.isfinite(args.seconds) and args.seconds > 0):
        raise UsageError(f"--seconds must be a positive number, got {args.seconds}")
    require_at_least(args.seed, 0, "--seed")
    check_writable_outputs(args.onnx, args.angles)
    exported, loaded = export_policy(args.run_dir, args.onnx)
    observations = rollout_observations(loaded.act, loaded.scenario, loaded.include_phase,
                                        CHECK_OBSERVATIONS, args.seed)
    expected = np.array([loaded.act(o) for o in observations])
    worst = float(np.max(np.abs(exported(observations) - expected)))
    if worst > AGREEMENT:
        args.onnx.unlink()
        raise RuntimeError(f"the ONNX policy differs from the run's by {worst:.2e} > "
                           f"{AGREEMENT:g}; nothing written")
    print(f"wrote {args.onnx} ({args.onnx.stat().st_size / 1e6:.2f} MB); onnxruntime agrees "
          f"with the policy files to {worst:.1e} on {len(observations)} observations of a "
          f"rollout")
    if args.angles is not None:
        columns = commanded_angles(exported, exported.scenario(), exported.include_phase,
                                   args.seconds, args.seed)
        write_csv(args.angles, columns)
        print(f"wrote {args.angles} ({len(columns['time'])} rows of q_cmd [rad] at "
              f"{1 / exported.scenario().sim.control_period:g} Hz)")
    return 0


def main(argv: list[str] | None = None) -> int:
    return run_main(_export, _parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
