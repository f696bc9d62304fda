"""The sinusoidal four-phase reference gait of the paper's section II-C (pure numpy).

The gait is described by the two ankle targets in the trunk frame T (x forward, y left,
z up) as functions of time. One cycle of ``period`` seconds has four phases:

1. double support: both feet down, the trunk sways over the left (support) foot;
2. left single support: the rear right foot lifts and swings forward while the left foot
   moves backward under the trunk; the trunk sways back toward the middle;
3. and 4.: the mirror image, with the right foot as the support.

The swing foot returns forward on a cubic Hermite curve (or, with ``gait.swing_ramp``, a
variant, on a cruise profile: ``cruise_progress``) and lifts on a full cosine bump, so the
foot paths are continuous in position and velocity at every phase boundary. The lateral trunk
sway is a sinusoid of the cycle's frequency, which peaks at the end of each double support.
At the start, step length and sway grow smoothly from zero over ``ramp_time`` so the robot
can start from standing with its feet side by side.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from drake_ferl.config import GaitConfig
from drake_ferl.config_io import ConfigError
from drake_ferl.kinematics import leg_ik
from drake_ferl.robot import RobotModel

if TYPE_CHECKING:
    from drake_ferl.stairs_plan import StairsPlan
    from drake_ferl.zmp_plan import ZmpTrunkPlan

_RATE_STEP = 1e-5  # s, central-difference step for the joint rates


def smoothstep(x: np.ndarray) -> np.ndarray:
    """C1 ramp from 0 (x <= 0) to 1 (x >= 1)."""
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def cruise_progress(s: np.ndarray, ramp: float) -> np.ndarray:
    """Share of the swing's world-frame travel done at swing progress ``s`` in [0, 1]: the
    integral of a velocity that rises from 0 on a half-cosine over the first ``ramp`` of the
    swing, cruises at 1 / (1 - ramp), and falls back to 0 over the last ``ramp``. At ramp
    0.5 it is the cycloid s - sin(2 pi s) / (2 pi)."""
    s = np.clip(s, 0.0, 1.0)
    peak = 1.0 / (1.0 - ramp)

    def rising(x: np.ndarray) -> np.ndarray:  # travel over the first ramp, x <= ramp
        return peak * (0.5 * x - ramp / (2.0 * np.pi) * np.sin(np.pi * x / ramp))

    cruise = peak * (0.5 * ramp + (s - ramp))
    return np.where(s < ramp, rising(s), np.where(s > 1.0 - ramp, 1.0 - rising(1.0 - s), cruise))


def _hermite(s, start, slope_start, end, slope_end):
    """The cubic Hermite from ``start`` to ``end`` with end slopes d/ds given, at ``s`` in
    [0, 1] (arrays broadcast): the swing's curve, in the trunk frame or in joint space."""
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * start + h10 * slope_start + h01 * end + h11 * slope_end


def _joint_blend(s: np.ndarray, start: np.ndarray, end: np.ndarray, slope_start: np.ndarray,
                 slope_end: np.ndarray, ramp: float | None) -> np.ndarray:
    """Joints at swing progress ``s`` (K, 1) from ``start`` to ``end`` (K, J) with the end
    slopes d/ds given: a cubic Hermite (``ramp`` None), or with a ramp r a part linear in s
    that carries the end slopes plus the rest of the travel on ``cruise_progress(s, r)``,
    whose slope is zero at both ends; the second peaks lower, at -m + (D + m) / (1 - r) per
    swing for end slopes -m and travel D, against the Hermite's -m / 2 + 3 D / 2."""
    if ramp is None:
        return _hermite(s, start, slope_start, end, slope_end)
    carried = slope_start * s + 0.5 * (slope_end - slope_start) * s**2
    rest = end - start - (0.5 * (slope_start + slope_end))
    return start + carried + rest * cruise_progress(s, ramp)


@dataclasses.dataclass(frozen=True)
class FootPaths:
    """Ankle targets of both legs in the trunk frame, and the trunk sway, at given times."""

    time: np.ndarray  # (N,)
    left: np.ndarray  # (N, 3)
    right: np.ndarray  # (N, 3)
    sway: np.ndarray  # (N,) lateral trunk offset over the feet (+ = trunk to the left)
    left_swing: np.ndarray  # (N,) bool, left foot in the air (lifting phase)
    right_swing: np.ndarray  # (N,) bool


class SinusoidalGait:
    """Ankle targets and joint references q_ref(t), qdot_ref(t) of the reference gait."""

    def __init__(self, config: GaitConfig, robot: RobotModel, validate: bool = True,
                 heights: StairsPlan | None = None) -> None:
        """``validate=False`` skips the reach and joint-limit refusal, for the feasibility
        pass, which reports those as verdicts with margins instead. ``heights``: a
        ``stairs_plan.StairsPlan`` that raises each ankle target by its foot's planned
        height above the trunk plan's (None: the paper's level feet)."""
        self.config = config
        self.robot = robot
        self.heights = heights
        if config.trunk_plan == "zmp" and heights is not None:
            raise ConfigError("gait.trunk_plan zmp plans flat ground only; it cannot be combined "
                              "with control.stairs_plan")
        if config.swing_space == "joint" and heights is not None:
            raise ConfigError("gait.swing_space joint lifts the swing foot over flat ground "
                              "only; it cannot be combined with control.stairs_plan")
        if validate:
            self._validate()

    # --- foot paths -------------------------------------------------------------------------
    def envelope(self, t: np.ndarray) -> np.ndarray:
        """Start-up ramp in [0, 1] that scales step length and sway."""
        ramp = self.config.ramp_time
        if ramp <= 0:
            return np.ones_like(t)
        return smoothstep(t / ramp)

    def foot_paths(self, t: ArrayLike) -> FootPaths:
        """Ankle targets (trunk frame) at times ``t`` (s; scalar or array)."""
        c = self.config
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if c.trunk_plan == "zmp":
            shift = self.zmp_plan.trunk_shift(t)
        else:
            sway = c.sway_amplitude * self.envelope(t) * np.sin(
                2.0 * np.pi * t / c.period - c.sway_phase)
            shift = np.stack([np.zeros_like(t), sway], axis=-1)
        return self._paths(t, shift)

    def nominal_paths(self, t: ArrayLike) -> FootPaths:
        """The ankle targets with the trunk advancing steadily and never swaying."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return self._paths(t, np.zeros((len(t), 2)))

    @functools.cached_property
    def zmp_plan(self) -> ZmpTrunkPlan:
        """The ``trunk_plan: zmp`` variant's planned trunk motion (planned on first use)."""
        from drake_ferl.zmp_plan import multibody_corrected_plan

        return multibody_corrected_plan(self)

    def _paths(self, t: np.ndarray, shift: np.ndarray) -> FootPaths:
        """Ankle targets with the trunk moved by ``shift`` (N, 2): x forward of the steady
        advance, y to the left (the sway); the ankles move the other way in the trunk frame."""
        c = self.config
        half = 0.5 * c.period
        single = c.single_support_time
        e = self.envelope(t)
        # Left touches down at t = 0 (mod period), right half a period later; each swings
        # during the single support of the other leg, just before its own touchdown.
        left_x, left_lift, left_swing = self._one_foot(t, 0.0, single)
        right_x, right_lift, right_swing = self._one_foot(t, half, single)
        z = -(c.stance_height - self.robot.legs["left"].sole_drop)
        left_x = c.stance_x + e * left_x - shift[:, 0]
        right_x = c.stance_x + e * right_x - shift[:, 0]
        if self.heights is not None:
            left_rise, right_rise = self.heights.ankle_offsets(t)
            left_lift, right_lift = left_lift + left_rise, right_lift + right_rise
            if self.heights.footholds:
                left_shift, right_shift = self.heights.fore_aft_offsets(t)
                left_x, right_x = left_x + left_shift, right_x + right_shift
        sway = shift[:, 1]
        left = np.stack([left_x, c.stance_width - sway, z + left_lift], axis=-1)
        right = np.stack([right_x, -c.stance_width - sway, z + right_lift], axis=-1)
        return FootPaths(t, left, right, sway, left_swing, right_swing)

    def _one_foot(self, t: np.ndarray, touchdown: float, single: float
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Fore-aft offset (before the ramp), lift and swing flag of one foot.

        On the ground the foot moves backward under the trunk at the nominal speed V, so the
        trunk advances steadily ("alternating linear movement", section II-C). In the air it
        returns forward along a cubic Hermite curve whose end slopes match -V, so position
        and velocity stay continuous at lift-off and touchdown; with ``gait.swing_ramp`` its
        world-frame travel follows ``cruise_progress`` instead (the same ends and end slopes).
        """
        c = self.config
        speed = c.nominal_speed
        stance_time = c.stance_time
        reach = c.touchdown_reach  # foot x at touchdown (front) is +reach
        u = np.mod(t - touchdown, c.period)  # time since this foot's last touchdown
        swing = u >= stance_time
        s = np.clip((u - stance_time) / single, 0.0, 1.0)
        slope = -speed * single  # dx/ds at both ends of the swing
        if c.swing_ramp is None:
            swing_x = _hermite(s, -reach, slope, reach, slope)
        else:  # world travel 2 reach + V single, less the trunk's advance V single s
            swing_x = (-reach + (2.0 * reach - slope) * cruise_progress(s, c.swing_ramp)
                       + slope * s)
        stance_x = reach - speed * u
        x = np.where(swing, swing_x, stance_x)
        lift = np.where(swing, c.step_height * 0.5 * (1.0 - np.cos(2.0 * np.pi * s)), 0.0)
        return x, lift, swing & (lift > 0)

    def swing_progress(self, t: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Per foot (left, right): how far through its swing it is at ``t``, in [0, 1], or
        -1 while it stands (the swing of ``_one_foot``: the single support of the other leg)."""
        c = self.config
        single, stance_time = c.single_support_time, c.stance_time
        left, right = (np.where(u >= stance_time, (u - stance_time) / single, -1.0)
                       for u in self._since_touchdown(t))
        return left, right

    def stance_elapsed(self, t: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Per foot (left, right): the time (s) since its touchdown at ``t`` while it stands,
        or -1 while it swings (the stance of ``swing_progress``)."""
        stance_time = self.config.stance_time
        left, right = (np.where(u < stance_time, u, -1.0) for u in self._since_touchdown(t))
        return left, right

    def _since_touchdown(self, t: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Per foot, the time since its last planned touchdown: the left foot's at whole
        cycles, the right foot's half a cycle later."""
        period = self.config.period
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.mod(t, period), np.mod(t - 0.5 * period, period)

    # --- joint references -------------------------------------------------------------------
    def joint_reference(self, t: ArrayLike) -> np.ndarray:
        """q_ref at times ``t``: (10,) for a scalar time, (N, 10) for an array (SDF order)."""
        times = np.atleast_1d(np.asarray(t, dtype=float))
        q = self.joints_of(self.foot_paths(times))
        if self.config.swing_space == "joint":
            self._swing_in_joint_space(times, q)
        return q[0] if np.ndim(t) == 0 else q

    def _swing_in_joint_space(self, t: np.ndarray, q: np.ndarray) -> None:
        """``gait.swing_space: joint``: replace each swinging leg's joints in ``q`` (in place)
        by a cubic Hermite from its lift-off pose to its touchdown pose, whose end slopes are
        the stance's joint rates there (one-sided differences on the stance side), so q_ref
        and its rates stay continuous, plus the lift: a cosine bump of the joint change that
        puts the ankle at mid-swing where the Cartesian path has it (midway, ``step_height``
        up). Every pose is the IK's, foot level, and so is every blend of them."""
        c = self.config
        single, h = c.single_support_time, _RATE_STEP
        for side, progress in zip(("left", "right"), self.swing_progress(t), strict=True):
            swinging = progress >= 0.0
            if not swinging.any():
                continue
            s = progress[swinging][:, None]
            lift_off = t[swinging] - s[:, 0] * single
            ends = self.foot_paths(np.concatenate([lift_off - h, lift_off, lift_off + single,
                                                   lift_off + single + h]))
            leg = self.robot.legs[side]
            targets = getattr(ends, side)
            before, start, end, after = np.split(leg_ik(targets, leg), 4)
            slope_start, slope_end = (start - before) * (single / h), (after - end) * (single / h)
            blend = _joint_blend(s, start, end, slope_start, slope_end, c.swing_ramp)
            _, first, last, _ = np.split(targets, 4)
            apex = 0.5 * (first + last) + np.array([0.0, 0.0, c.step_height])
            lift = leg_ik(apex, leg) - _joint_blend(np.full_like(s, 0.5), start, end,
                                                    slope_start, slope_end, c.swing_ramp)
            bump = 0.5 * (1.0 - np.cos(2.0 * np.pi * s))
            q[swinging, self.robot.leg_slice(side)] = blend + bump * lift

    def joints_of(self, paths: FootPaths) -> np.ndarray:
        """(N, 10) joint angles (SDF order) that put the ankles on ``paths`` (the leg IK)."""
        return np.concatenate([leg_ik(paths.left, self.robot.legs["left"]),
                               leg_ik(paths.right, self.robot.legs["right"])], axis=-1)

    def joint_rates(self, t: ArrayLike) -> np.ndarray:
        """qdot_ref at times ``t`` by a central difference of the (smooth) references."""
        return self.reference_and_rates(t)[1]

    def reference_and_rates(self, t: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(q_ref, qdot_ref) at times ``t``, from one batched IK evaluation."""
        t = np.asarray(t, dtype=float)
        h = _RATE_STEP
        q = self.joint_reference(np.concatenate([np.ravel(t) - h, np.ravel(t), np.ravel(t) + h]))
        before, now, after = np.split(q, 3)
        rates = (after - before) / (2 * h)
        return now.reshape(*np.shape(t), -1), rates.reshape(*np.shape(t), -1)

    def periodic_from(self) -> float:
        """Time from which the gait repeats exactly every period (the end of the ramp, or with
        the ZMP trunk plan the start of its repeated cycle; never, with a stairs plan on the
        stairs)."""
        if self.heights is not None and self.heights.sim.terrain == "stairs":
            return math.inf
        if self.config.trunk_plan == "zmp":
            return self.zmp_plan.periodic_from
        return self.config.ramp_time

    def cycle_start(self, cycle: int = 2) -> float:
        """Start (s) of the ``cycle``-th whole cycle after the start-up ramp (1: the first)."""
        start = np.ceil(self.config.ramp_time / self.config.period) + cycle - 1
        return float(max(start, 0) * self.config.period)

    def sample_cycle(self, samples_per_cycle: int = 400, cycle: int = 2) -> np.ndarray:
        """Times covering one whole cycle after the start-up ramp (for checks and plots)."""
        return (self.cycle_start(cycle)
                + np.arange(samples_per_cycle) * self.config.period / samples_per_cycle)

    # --- validation -------------------------------------------------------------------------
    def _validate(self) -> None:
        """Reject gaits the legs cannot follow, naming the parameter most likely at fault."""
        t = self.sample_cycle(200)
        c = self.config
        try:
            q = self.joint_reference(t)
        except ValueError as error:
            raise ConfigError(
                f"gait unreachable (step_length={c.step_length} m, step_height={c.step_height} m,"
                f" stance_height={c.stance_height} m, stance_width={c.stance_width} m, "
                f"sway_amplitude={c.sway_amplitude} m): {error}") from None
        lower, upper = self.robot.lower, self.robot.upper
        for i, name in enumerate(self.robot.joint_names):
            lo, hi = q[:, i].min(), q[:, i].max()
            if lo < lower[i] - 1e-9 or hi > upper[i] + 1e-9:
                raise ConfigError(
                    f"gait (step_length={c.step_length} m, stance_height={c.stance_height} m) "
                    f"drives {name} to [{lo:.3f}, {hi:.3f}] rad, outside its limits "
                    f"[{lower[i]:.3f}, {upper[i]:.3f}] rad")

