"""Why the exact-cycle gaits fall alone: base.yaml (0.27 m/s nominal) played alone (w = 0)
for 10 s from seeds 0-2, changed one thing at a time; prints each rollout's fall time.

    python analysis/gait_walk_0.3/exact_cycle/walk_probes.py

The changes: longer start-up ramps, higher lifts, the harmonics cycle, a wider stance; and two
probes of the servo (kp 20 N m/rad, kd 0.18 N m s/rad, sdf/khr3hv.sdf), applied by wrapping
``SinusoidalGait.joint_reference`` here (no option of the package does this):
- compliance: the command leads the reference by tau / kp, with tau the feasibility pass's
  inverse-dynamics torques over the posed cycle, so that a PD servo on the reference would give
  the torque the motion needs (scale +1, and -1 as a control);
- lead: the command plays the reference this many seconds ahead (the servo's lag).
"""

from __future__ import annotations

import dataclasses
import logging
from pathlib import Path

import numpy as np

from drake_ferl.config import GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.gait import SinusoidalGait
from drake_ferl.gait_posing import pose_cycle, stance_soles
from drake_ferl.walk_alone import rollout_reference
from drake_ferl.whole_body import whole_body_model

BASE = Path(__file__).with_name("base.yaml")
KP = 20.0  # N m/rad, every servo's (sdf/khr3hv.sdf)
_PLAIN_REFERENCE = SinusoidalGait.joint_reference
_PLAIN_VALIDATE = SinusoidalGait._validate
PROBE = {"compliance": 0.0, "lead": 0.0}


def _probed_reference(gait: SinusoidalGait, t):
    if getattr(gait, "_posing", False):
        return _PLAIN_REFERENCE(gait, t)
    q = _PLAIN_REFERENCE(gait, np.asarray(t, dtype=float) + PROBE["lead"])
    if PROBE["compliance"] == 0.0:
        return q
    if not hasattr(gait, "_compliance"):
        gait._posing = True
        times = gait.sample_cycle(400)
        joints, _ = gait.reference_and_rates(times)
        posed = pose_cycle(gait, times, joints, stance_soles(gait.foot_paths(times)),
                           whole_body_model(gait.robot.sdf_path))
        gait._posing = False
        gait._compliance = (times[0], posed.torque / KP)
    start, offset = gait._compliance
    times = np.atleast_1d(np.asarray(t, dtype=float))
    phase = np.mod(times - start, gait.config.period) / gait.config.period
    grid = np.arange(len(offset)) / len(offset)
    shift = np.stack([np.interp(phase, grid, offset[:, j], period=1.0)
                      for j in range(offset.shape[1])], axis=-1)
    shift *= PROBE["compliance"] * gait.envelope(times)[:, None]
    return q + (shift[0] if np.ndim(t) == 0 else shift)


def _validate_plainly(gait: SinusoidalGait) -> None:
    gait._posing = True
    try:
        _PLAIN_VALIDATE(gait)
    finally:
        gait._posing = False


def main() -> None:
    logging.getLogger("drake").addFilter(lambda r: "stationary condition" not in r.getMessage())
    SinusoidalGait.joint_reference = _probed_reference
    SinusoidalGait._validate = _validate_plainly
    base = load_config(GaitConfig, BASE)
    cases = [("as it is", {}, {}), ("ramp 1.5 s", {"ramp_time": 1.5}, {}),
             ("ramp 3 s", {"ramp_time": 3.0}, {}), ("lift 16 mm", {"step_height": 0.016}, {}),
             ("lift 22 mm", {"step_height": 0.022}, {}), ("lift 30 mm", {"step_height": 0.03}, {}),
             ("harmonics cycle", {"zmp_cycle": "harmonics"}, {}),
             ("stance width 17.7 mm", {"stance_width": 0.0177}, {}),
             ("compliance +1", {}, {"compliance": 1.0}), ("compliance -1", {}, {"compliance": -1.0}),
             ("lead 10 ms", {}, {"lead": 0.01}), ("lead 20 ms", {}, {"lead": 0.02}),
             ("compliance +1, lead 15 ms", {}, {"compliance": 1.0, "lead": 0.015})]
    for name, gait_changes, probe in cases:
        PROBE.update({"compliance": 0.0, "lead": 0.0, **probe})
        rollouts = rollout_reference(dataclasses.replace(base, **gait_changes), 10.0, (0, 1, 2))
        falls = ", ".join("up 10 s" if r.fall_time is None else f"{r.fall_time:.2f} s"
                          for r in rollouts)
        print(f"{name}: {falls}", flush=True)


if __name__ == "__main__":
    main()
