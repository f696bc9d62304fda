"""Why a reference played alone (w = 0) walks slower than its plan: the trunk's advance over
each planned stance, split into what the stance leg swept and what the stance foot slid.

For every stance of the plan (a foot's swing progress < 0) after ``--settle`` seconds, the
recorded trace gives, by the leg's forward kinematics (``kinematics.leg_fk``):
- the commanded sweep: how far the ankle moves back in the trunk frame under q_ref (the
  reference, capture-step offsets included);
- the leg's sweep: the same under the simulated joints q;
- the trunk's advance in the world, and the stance ankle's slide in the world (the trunk's
  pose from the trace, the ankle from q);
- the trunk's pitch change over the stance;
- how early the foot touched down: the first sample, from a tenth of a cycle before the
  planned stance on, at which a sole corner (the corners of ``LegGeometry.sole_size``, by
  the same kinematics) is within ``--contact-height`` of the ground.
In a flat, rigid, upright walk all four distances are equal, and the walk's speed is the
commanded sweep per stance time. The means name where a slow walk loses its speed: short
commands (the capture step), servo tracking, the trunk's rotation, or slip.

    python analysis/gait_walk_0.3/exact_cycle/footholds.py GAIT.yaml [--capture-step FILE.yaml]
        [--seconds S] [--seed N] [--settle S]
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from drake_ferl.config import CaptureStepConfig, GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.diagram import build_diagram
from drake_ferl.kinematics import leg_fk
from drake_ferl.randomization import DomainRandomizer, EpisodeDomain
from drake_ferl.robot import SIDES
from drake_ferl.rollout import Rollout
from drake_ferl.walk_alone import walking_scenario


def trunk_rotations(trace: dict[str, np.ndarray]) -> np.ndarray:
    """R_WT (N, 3, 3) from the trace's trunk quaternion (w, x, y, z)."""
    w, x, y, z = (trace[k] for k in ("base_qw", "base_qx", "base_qy", "base_qz"))
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def stance_windows(progress: np.ndarray, first: int) -> list[tuple[int, int]]:
    """(start, end) sample indices of each complete planned stance (progress < 0) from
    sample ``first`` on."""
    standing = progress < 0
    edges = np.flatnonzero(np.diff(standing.astype(int))) + 1
    starts = [i for i in edges if standing[i] and i >= first]
    return [(a, next(b for b in edges if b > a) - 1) for a in starts
            if any(b > a for b in edges)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("gait", type=Path)
    parser.add_argument("--capture-step", type=Path, help="control.capture_step fields")
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--settle", type=float, default=3.0, help="stances before this are skipped")
    parser.add_argument("--contact-height", type=float, default=0.001, help="m")
    parser.add_argument("--time-step", type=float, help="sim.time_step, s (default: Scenario's)")
    parser.add_argument("--mu-scale", type=float, default=1.0,
                        help="the ground's friction coefficients times this (the randomization's "
                             "ground_friction_scale, drawn as exactly this)")
    args = parser.parse_args()
    capture = (load_config(CaptureStepConfig, args.capture_step) if args.capture_step
               else None)
    base = walking_scenario(capture)  # the walking check's scenario, capture step enabled
    sim = base.sim if args.time_step is None else dataclasses.replace(base.sim,
                                                                        time_step=args.time_step)
    scenario = dataclasses.replace(base, gait=load_config(GaitConfig, args.gait), sim=sim,
                                   control=dataclasses.replace(base.control, weight=0.0))
    capture = scenario.control.capture_step
    if capture.timing_gain > 0 or capture.reverse_gain > 0:
        parser.error("the stance windows are read off the plan's clock: the capture step's "
                     "timing (timing_gain, reverse_gain) must be off")
    ferl = build_diagram(scenario, action_source="zero", include_pusher=False)
    rollout = Rollout(ferl)
    rollout.reset(np.random.default_rng(args.seed))
    if args.mu_scale != 1.0:
        domain = dataclasses.replace(EpisodeDomain.nominal(ferl.robot.num_joints),
                                     ground_friction_scale=args.mu_scale)
        DomainRandomizer(ferl).apply(rollout.context, domain)
    run = rollout.run(args.seconds, record=True, stop_on_fall=True)
    trace, t = run.trace, run.trace["time"]
    gait = scenario.gait
    print(f"{args.gait}{' with ' + str(args.capture_step) if args.capture_step else ''}, seed "
          f"{args.seed}: " + (f"fell at {run.fall_time:.2f} s" if run.fell
                              else f"up {args.seconds:g} s"))
    print(f"  plan: step {gait.step_length * 1000:.1f} mm every {gait.period / 2:.3f} s = "
          f"{gait.step_length / (gait.period / 2):.3f} m/s")
    R_WT = trunk_rotations(trace)
    p_WT = np.stack([trace[k] for k in ("base_x", "base_y", "base_z")], -1)
    pitch = np.degrees(np.arcsin(np.clip(-R_WT[:, 2, 0], -1, 1)))
    progress = ferl.gait.swing_progress(t)
    rows = []
    for f, side in enumerate(SIDES):
        leg = ferl.robot.legs[side]
        names = [n for n in ferl.robot.joint_names[ferl.robot.leg_slice(side)]]
        commanded = leg_fk(np.stack([trace[f"ref_{n}"] for n in names], -1), leg)[0]
        simulated, R_T_foot = leg_fk(np.stack([trace[f"q_{n}"] for n in names], -1), leg)
        world = p_WT + np.einsum("nij,nj->ni", R_WT, simulated)
        half = np.array(leg.sole_size) / 2
        corners = np.array([leg.p_F_sole_center + [sx * half[0], sy * half[1], 0.0]
                            for sx in (-1, 1) for sy in (-1, 1)])  # (4, 3) in the foot frame
        lowest = (world[:, 2, None] + np.einsum("nij,njk,ck->nci", R_WT, R_T_foot,
                                                corners)[:, :, 2]).min(axis=1)
        early = int(round(0.1 * gait.period / (t[1] - t[0])))
        for a, b in stance_windows(progress[f], int(np.searchsorted(t, args.settle))):
            down = np.flatnonzero(lowest[max(0, a - early):b] < args.contact_height)
            lead = t[a] - t[max(0, a - early) + down[0]] if len(down) else np.nan
            rows.append((t[a], side, commanded[a, 0] - commanded[b, 0],
                         simulated[a, 0] - simulated[b, 0], p_WT[b, 0] - p_WT[a, 0],
                         world[b, 0] - world[a, 0], pitch[b] - pitch[a], lead, t[b] - t[a]))
    rows.sort(key=lambda r: r[0])
    if not rows:
        print("  no complete stance after the settling time")
        return
    print("  stance from   foot   commanded  leg swept  trunk advanced  ankle slid (mm)  pitch "
          "change  touched down early")
    for start, side, cmd, leg_sweep, advance, slide, dpitch, lead, _ in rows:
        print(f"  {start:8.3f} s  {side:5s}  {cmd * 1000:7.1f}  {leg_sweep * 1000:9.1f}  "
              f"{advance * 1000:12.1f}  {slide * 1000:+10.1f}  {dpitch:+12.1f} deg  {lead:+8.3f} s")
    cmd, leg_sweep, advance, slide, dpitch, lead, duration = np.nanmean([r[2:] for r in rows],
                                                                        axis=0)
    span = t >= args.settle
    print(f"  means over {len(rows)} stances of {duration:.3f} s: commanded {cmd * 1000:.1f} mm, "
          f"leg swept {leg_sweep * 1000:.1f}, trunk advanced {advance * 1000:.1f}, ankle slid "
          f"{slide * 1000:+.1f} mm; pitch change {dpitch:+.2f} deg; touched down {lead:.3f} s "
          f"before the plan")
    print(f"  walked {np.polyfit(t[span], p_WT[span, 0], 1)[0]:.3f} m/s after {args.settle:g} s; "
          f"commanded sweep per stance time {cmd / duration:.3f} m/s")


if __name__ == "__main__":
    main()
