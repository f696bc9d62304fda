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

The foothold variant (issue 19; ``footholds``, ``x_offset``, ``rise_fraction``, all off by
default) answers what the plan above got wrong on the 15 mm flight
(analysis/stairs_reference/README.md): the feet of the time-based gait land every ~40 mm
whatever the treads are, so nearly every touchdown at the flight straddled a riser edge, and
the plan's trunk ran 40-100 mm ahead of the real one, so it raised feet that were still
below the riser. With it,
- the plan's trunk is the measured one (``speed_ratio`` and ``x_offset`` calibrated on flat
  ground), so the plan knows where each foot will land;
- each touchdown is shifted fore and aft (``shift``) just enough that the whole sole lies on
  one tread, ``edge_margin`` clear of both edges, keeping the previous shift when it still
  fits; the trunk moves with the shifts (between touchdowns it blends from one to the next),
  so a constant shift changes nothing and only the step lengths change;
- a rising swing reaches its new tread's height within the first ``rise_fraction`` of the
  swing, so the gait's lift bump is on top of the new height when the sole crosses the edge,
  plus ``edge_lift`` (flat-topped, until late in the swing);
- ``per_tread`` n: instead of the least shifts, a fixed cadence of n touchdowns per tread
  spread over its free part; a sole cannot step 25-115 mm and stay on the treads, so every
  n-th stride is a long one (~128 mm for n = 3);
- the trunk's shift: midway between the feet at a touchdown, ``transfer`` of the way over the
  new stance foot by the end of the double support, and (``trunk_spline``) through those
  knots on a C1 spline that keeps moving through touchdown; ``flight_crouch`` lowers it on
  the flight, for the long steps' reach.
On flat ground no touchdown needs a shift and every height is 0: the paper's gait again.
"""

from __future__ import annotations

import math

import numpy as np

from drake_ferl.config import GaitConfig, SimConfig, StairsPlanConfig
from drake_ferl.gait import smoothstep
from drake_ferl.terrain import ground_height, riser_edges

HORIZON = 120.0  # s of touchdowns whose shifts are planned (episodes last 25 s)


class StairsPlan:
    """Planned support height (world z of its sole) and fore-aft shift of each foot at any
    time."""

    def __init__(self, gait: GaitConfig, sim: SimConfig, config: StairsPlanConfig | None = None,
                 sole: tuple[float, float] | None = None) -> None:
        """``config``: the plan's settings (``control.stairs_plan``; its ``enabled`` is not
        read here); ``sole``: the fore-aft extent (rear, front) of the sole's outline from the
        ankle point, in m (``from_config`` reads it from the SDF); needed with ``footholds``."""
        config = config or StairsPlanConfig()
        if config.footholds and (sole is None or sole[1] <= sole[0]):
            raise ValueError(f"footholds need the sole's extent (rear < front), got {sole}")
        self.gait = gait
        self.sim = sim
        self.config = config
        self.sole = sole
        self.half = 0.5 * gait.period
        self.footholds = config.footholds and sim.terrain == "stairs"
        count = int(math.ceil(HORIZON / self.half))
        self._shifts = self._plan_shifts(count) if self.footholds else np.zeros(count + 1)
        self._spline = self._trunk_spline(count) if config.trunk_spline and self.footholds \
            else None
        self.flight_start = self._flight_start(count)

    @classmethod
    def from_config(cls, gait: GaitConfig, sim: SimConfig, config: StairsPlanConfig
                    ) -> StairsPlan:
        """The plan that ``control.stairs_plan`` describes, with the sole read from the SDF."""
        sole = None
        if config.footholds:
            from drake_ferl.robot import load_robot

            leg = load_robot(sim.sdf_path).legs["left"]
            centre, half_length = float(leg.p_F_sole_center[0]), 0.5 * leg.sole_size[0]
            sole = (centre - half_length, centre + half_length)
        return cls(gait, sim, config, sole)

    # --- where the trunk and the feet go --------------------------------------------------
    def trunk_x(self, t: np.ndarray) -> np.ndarray:
        """Planned world x of the trunk before the foothold shifts: the integral of
        speed_ratio * V * ramp(t) from 0, plus ``x_offset`` (grown in over the ramp)."""
        c = self.gait
        speed = self.config.speed_ratio * c.nominal_speed
        t = np.asarray(t, dtype=float)
        ramp = c.ramp_time
        if ramp <= 0:
            return speed * np.maximum(t, 0.0) + self.config.x_offset * (t > 0)
        s = np.clip(t / ramp, 0.0, 1.0)
        during = ramp * (s**3 - 0.5 * s**4)  # the integral of smoothstep(t / ramp)
        return speed * (during + np.maximum(t - ramp, 0.0)) + self.config.x_offset * smoothstep(s)

    def natural_ankle_x(self, touchdown: np.ndarray) -> np.ndarray:
        """World x of the ankle at a touchdown at time ``touchdown``, unshifted (before t = 0
        the feet stand where they start, at x = stance_x)."""
        c = self.gait
        touchdown = np.asarray(touchdown, dtype=float)
        reach = c.touchdown_reach
        ramp = smoothstep(touchdown / c.ramp_time) if c.ramp_time > 0 else np.ones_like(touchdown)
        start = touchdown > 0
        return np.where(start, self.trunk_x(touchdown) + c.stance_x + ramp * reach, c.stance_x)

    def shift(self, index: np.ndarray) -> np.ndarray:
        """Fore-aft shift (m) of touchdown ``index`` (touchdown i at t = i * period / 2; even:
        left, odd: right; none at i <= 0, the standing start)."""
        index = np.asarray(index)
        return np.where(index > 0, self._shifts[np.clip(index, 0, len(self._shifts) - 1)], 0.0)

    def _plan_shifts(self, count: int) -> np.ndarray:
        """Shift of touchdowns 0..count: the smallest that puts the sole on one tread, or
        (``per_tread``) the one of a fixed cadence of n touchdowns per tread."""
        rear, front = self.sole
        heels = np.array([float(self.natural_ankle_x(i * self.half)) + rear
                          for i in range(count + 1)])
        if self.config.per_tread:
            return self._cadence_shifts(heels, front - rear)
        free = self._free_heel_intervals(front - rear)
        shifts = np.zeros(count + 1)
        for i in range(1, count + 1):
            shifts[i] = _nearest_in(heels[i], free) - heels[i]
        return shifts

    def _cadence_shifts(self, heels: np.ndarray, length: float) -> np.ndarray:
        """Shifts of a fixed cadence: the free part of tread k (width w = run - sole - 2
        margins; tread 0's is the w just before the first riser) starts at a_0 + k run, and
        its n touchdowns land at a_k + j w / (n - 1). The cadence starts with the natural
        touchdown nearest a_0 (unshifted before it); past the landing's first n the last shift
        is kept."""
        st, m, n = self.sim.stairs, self.config.edge_margin, self.config.per_tread
        width = st.run - length - 2 * m
        if width < 0:
            raise ValueError(f"a sole of {length} m with margins {m} m does not fit a tread of "
                             f"{st.run} m")
        a0 = st.start_x - m - length - width
        shifts = np.zeros(len(heels))
        first = int(np.argmin(np.abs(heels[1:] - a0))) + 1
        for i in range(first, len(heels)):
            k, j = divmod(i - first, n)
            if k > st.count:
                shifts[i] = shifts[i - 1]
                continue
            shifts[i] = a0 + k * st.run + j * width / (n - 1) - heels[i]
        return shifts

    def _free_heel_intervals(self, length: float) -> list[tuple[float, float]]:
        """Heel x at which a sole of ``length`` lies on one tread, ``edge_margin`` clear of
        its edges."""
        st, m = self.sim.stairs, self.config.edge_margin
        edges = riser_edges(st)
        out = [(-math.inf, float(edges[0]) - m - length)]
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            if hi - lo >= length + 2 * m:
                out.append((float(lo) + m, float(hi) - m - length))
        out.append((float(edges[-1]) + m, math.inf))
        return out

    def _flight_start(self, count: int) -> float:
        """Time of the first touchdown that the flight changes (shifted, or on a raised
        tread), less one period; infinite when none does (flat ground)."""
        times = np.arange(1, count + 1) * self.half
        changed = (np.abs(self._shifts[1:]) > 0) | (self.foothold_height(times) > 0)
        if not changed.any():
            return np.inf
        return float(times[np.argmax(changed)] - self.gait.period)

    def crouch(self, t: np.ndarray) -> np.ndarray:
        """How much lower the trunk goes on the flight at ``t`` (``flight_crouch``, grown in
        over one period from ``flight_start``)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if not np.isfinite(self.flight_start):
            return np.zeros_like(t)
        return self.config.flight_crouch * smoothstep((t - self.flight_start) / self.gait.period)

    def foothold_height(self, touchdown: np.ndarray) -> np.ndarray:
        """World height of the tread under the foothold of a touchdown at time ``touchdown``
        (with footholds: under the shifted sole's middle)."""
        touchdown = np.asarray(touchdown, dtype=float)
        x = self.natural_ankle_x(touchdown)
        if self.footholds:
            index = np.rint(touchdown / self.half).astype(int)
            x = x + self.shift(index) + 0.5 * (self.sole[0] + self.sole[1])
        return np.asarray(ground_height(x, self.sim), dtype=float)

    def _feet(self, t: np.ndarray):
        """Per foot (left, right): (index of its last touchdown, time since it, swing
        progress in [0, 1])."""
        c = self.gait
        single, stance_time = c.single_support_time, c.stance_time
        out = []
        for parity in (0, 1):  # left touches down at 0, right half a cycle later
            first = parity * self.half
            last = first + np.floor((t - first) / c.period) * c.period  # latest touchdown
            u = t - last
            out.append((np.rint(last / self.half).astype(int), u,
                        np.clip((u - stance_time) / single, 0.0, 1.0), stance_time, single))
        return out

    def foot_heights(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) planned sole heights at times ``t``."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        heights = []
        for index, u, s, stance_time, single in self._feet(t):
            last = index * self.half
            before = self.foothold_height(last)
            after = self.foothold_height(last + self.gait.period)
            blend = smoothstep(np.clip((u - stance_time) / (self.config.rise_fraction * single),
                                       0.0, 1.0))
            bump = 1.0 - (2.0 * s - 1.0) ** 4
            if self.config.soft_landing:
                bump = bump * bump
            extra = self.config.edge_lift * (after > before) * bump
            heights.append(before + blend * (after - before) + extra)
        return heights[0], heights[1]

    def trunk_height(self, t: np.ndarray) -> np.ndarray:
        """The trunk plan's height change at ``t``: the lower foot's planned height plus
        ``trunk_share`` of the difference to the higher (0.5: the mean of the two), less the
        flight's crouch."""
        return self._trunk_height(t, *self.foot_heights(t))

    def _trunk_height(self, t: np.ndarray, left: np.ndarray, right: np.ndarray) -> np.ndarray:
        low = np.minimum(left, right)
        return low + self.config.trunk_share * (np.maximum(left, right) - low) - self.crouch(t)

    def ankle_offsets(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) change of each ankle target's height in the trunk frame: the foot's
        planned height minus the trunk plan's (``trunk_height``)."""
        left, right = self.foot_heights(t)
        trunk = self._trunk_height(t, left, right)
        return left - trunk, right - trunk

    def foot_shifts(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) fore-aft shift of each foot at ``t``: its last touchdown's, blended
        to its next one's over its swing after the first ``shift_delay`` of it (smoothstep, as
        the gait's own swing)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        d = self.config.shift_delay
        out = []
        for index, _, s, _, _ in self._feet(t):
            blend = smoothstep((s - d) / (1.0 - d))
            out.append(self.shift(index) + blend * (self.shift(index + 2) - self.shift(index)))
        return out[0], out[1]

    def trunk_shift(self, t: np.ndarray) -> np.ndarray:
        """How far the shifts move the trunk at ``t``. At touchdown i it is midway between the
        two feet's shifts, m_i = (s_(i-1) + s_i) / 2; through the double support that follows
        it moves ``transfer`` of the way to s_i (over the new stance foot), and through the
        single support on to m_(i+1) (smoothstep each). With transfer 0 it is the mean of the
        feet's shifts at every moment."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if self._spline is not None:
            return self._spline(np.clip(t, 0.0, self._spline.x[-1]))
        c = self.gait
        double = c.double_support_time
        i = np.floor(t / self.half).astype(int)
        u = t - i * self.half
        here, before, after = self.shift(i), self.shift(i - 1), self.shift(i + 1)
        mid, next_mid = 0.5 * (before + here), 0.5 * (here + after)
        over = mid + self.config.transfer * (here - mid)
        in_double = u < double
        through = smoothstep(u / double) if double > 0 else np.ones_like(u)
        single = smoothstep((u - double) / (self.half - double))
        return np.where(in_double, mid + through * (over - mid),
                        over + single * (next_mid - over))

    def _trunk_spline(self, count: int):
        """The trunk's shift as a shape-preserving C1 spline (scipy's PCHIP) through the same
        knots as ``trunk_shift``: m_i at touchdown i, m_i + transfer (s_i - m_i) at the end
        of the double support that follows."""
        from scipy.interpolate import PchipInterpolator

        double = self.gait.double_support_time
        i = np.arange(count)
        here, before = self.shift(i), self.shift(i - 1)
        mid = 0.5 * (before + here)
        over = mid + self.config.transfer * (here - mid)
        times = np.stack([i * self.half, i * self.half + double], axis=1).ravel()
        values = np.stack([mid, over], axis=1).ravel()
        keep = np.concatenate([[True], np.diff(times) > 1e-12])
        return PchipInterpolator(times[keep], values[keep])

    def fore_aft_offsets(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) change of each ankle target's x in the trunk frame: the foot's shift
        minus the trunk's (where a foot lands depends only on its own shift, not on the
        trunk's)."""
        left, right = self.foot_shifts(t)
        trunk = self.trunk_shift(t)
        return left - trunk, right - trunk


def _nearest_in(x: float, intervals: list[tuple[float, float]]) -> float:
    """The point of the union of closed ``intervals`` nearest to ``x``."""
    best, gap = x, math.inf
    for lo, hi in intervals:
        y = min(max(x, lo), hi)
        if abs(y - x) < gap:
            best, gap = y, abs(y - x)
    return best
