"""The stairs plan: the reference gait's foot heights follow the flight's known geometry, as a
function of time (still feedforward; ``control.stairs_plan``, off by default).

The paper's reference keeps both ankles at the same height under the trunk. On a flight, the
foot that lands a riser higher then has to lift and tilt the trunk. This plan instead
- places each foothold where the plan expects the trunk to be at that touchdown (the trunk
  advancing at ``speed_ratio`` times the gait's nominal speed, through its start-up ramp)
  plus the foot's own touchdown offset, and gives it the height of the tread under it;
- moves a swinging foot's height from its last tread to its next one (smoothstep of the
  swing's progress), under the gait's own lift bump;
- holds the trunk at the mean of the two feet's heights above them, so each leg shortens or
  lengthens by half the difference (in the trunk frame the ankle targets move by
  ``foot height - trunk plan``).

On flat ground every height is 0 and the gait is the paper's.
"""

from __future__ import annotations

import numpy as np

from drake_ferl.config import GaitConfig, SimConfig
from drake_ferl.gait import smoothstep
from drake_ferl.terrain import ground_height


class StairsPlan:
    """Planned support height of each foot (world z of its sole) at any time."""

    def __init__(self, gait: GaitConfig, sim: SimConfig, speed_ratio: float = 1.0) -> None:
        if speed_ratio <= 0:
            raise ValueError(f"speed_ratio must be > 0, got {speed_ratio}")
        self.gait = gait
        self.sim = sim
        self.speed_ratio = speed_ratio

    def trunk_x(self, t: np.ndarray) -> np.ndarray:
        """Planned world x of the trunk: the integral of speed_ratio * V * ramp(t) from 0."""
        c = self.gait
        speed = self.speed_ratio * c.nominal_speed
        t = np.asarray(t, dtype=float)
        ramp = c.ramp_time
        if ramp <= 0:
            return speed * np.maximum(t, 0.0)
        s = np.clip(t / ramp, 0.0, 1.0)
        during = ramp * (s**3 - 0.5 * s**4)  # the integral of smoothstep(t / ramp)
        return speed * (during + np.maximum(t - ramp, 0.0))

    def foothold_height(self, touchdown: np.ndarray) -> np.ndarray:
        """World height of the tread under the foothold of a touchdown at time ``touchdown``
        (before t = 0 the feet stand where they start, at x = stance_x)."""
        c = self.gait
        touchdown = np.asarray(touchdown, dtype=float)
        single = (1.0 - c.double_support_ratio) * 0.5 * c.period
        reach = 0.5 * c.nominal_speed * (c.period - single)  # as SinusoidalGait._one_foot
        ramp = smoothstep(touchdown / c.ramp_time) if c.ramp_time > 0 else np.ones_like(touchdown)
        x = self.trunk_x(touchdown) + c.stance_x + np.where(touchdown > 0, ramp * reach, 0.0)
        return np.asarray(ground_height(x, self.sim), dtype=float)

    def foot_heights(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) planned sole heights at times ``t``."""
        c = self.gait
        t = np.atleast_1d(np.asarray(t, dtype=float))
        single = (1.0 - c.double_support_ratio) * 0.5 * c.period
        stance_time = c.period - single
        heights = []
        for first in (0.0, 0.5 * c.period):  # left touches down at 0, right half a cycle later
            last = first + np.floor((t - first) / c.period) * c.period  # latest touchdown
            u = t - last
            before = self.foothold_height(last)
            after = self.foothold_height(last + c.period)
            blend = smoothstep(np.clip((u - stance_time) / single, 0.0, 1.0))
            heights.append(before + blend * (after - before))
        return heights[0], heights[1]

    def ankle_offsets(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) change of each ankle target's height in the trunk frame: the foot's
        planned height minus the trunk plan's (the mean of the two)."""
        left, right = self.foot_heights(t)
        trunk = 0.5 * (left + right)
        return left - trunk, right - trunk
