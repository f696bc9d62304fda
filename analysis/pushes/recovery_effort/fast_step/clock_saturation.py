"""How much a capture-step clock setting alone saturates the servos, walking undisturbed: one
policy folder played with the clock's timing gain, speed-up cap and deadband replaced, 10 s
alone from each seed (gait_quality's walk), printing the saturated share and the cadence.

    python analysis/pushes/recovery_effort/fast_step/clock_saturation.py POLICY GAIN MAX DEADBAND [SEED ...]

The gait's own cadence is 2 / period swings per second (2.9 for the 0.69 s default gait).
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

from drake_ferl.gait_quality import GaitQualityConfig, walk_alone
from drake_ferl.policy_io import load_policy


def main() -> None:
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    policy, gain, speedup, deadband = Path(sys.argv[1]), *map(float, sys.argv[2:5])
    seeds = [int(s) for s in sys.argv[5:]] or [2000, 2001, 2002]
    loaded = load_policy(policy)
    control = loaded.scenario.control
    clock = dataclasses.replace(control.capture_step, timing_gain=gain, max_speedup=speedup,
                                timing_deadband=deadband)
    scenario = dataclasses.replace(loaded.scenario,
                                   control=dataclasses.replace(control, capture_step=clock))
    print(f"{policy}: timing_gain {gain:g}, max_speedup {speedup:g}, deadband {deadband:g} m/s "
          f"(trained at {control.capture_step.timing_gain:g}, "
          f"{control.capture_step.max_speedup:g}, {control.capture_step.timing_deadband:g})")
    for seed in seeds:
        _, metrics = walk_alone(scenario, loaded.act, loaded.include_phase,
                                GaitQualityConfig.seconds, seed)
        saturated = metrics.get("torque_saturated_fraction")
        print(f"  seed {seed}: saturated "
              + ("(fell)" if saturated is None else f"{saturated:.2%}")
              + f", {metrics.get('swings_per_second', float('nan')):.2f} swings/s")


if __name__ == "__main__":
    main()
