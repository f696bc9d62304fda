"""The ``gait.trunk_plan: zmp`` variant: a trunk motion planned by Drake's ``ZmpPlanner`` so
that the cart-table ZMP follows the support sole (issue 18; beyond the paper).

The paper's gait sways the trunk on a sinusoid and advances it steadily. A sinusoid puts the
cart-table ZMP on a sinusoid too, while balance wants it to rest on the support sole for the
whole single support and to cross between the soles in double support; at speed the gap
grows until no sinusoid keeps the ZMP inside the sole (the fast gaits of the screen failed
the balance check 97 % of the time, analysis/gait_walk_0.3/). This plan keeps the gait's
footsteps, swing paths and timing, and moves the trunk instead:

1. the gait without sway gives the ankles in the trunk frame; a level trunk that keeps every
   stance ankle still (``gait_posing.trunk_positions``) gives the nominal trunk path and the
   footholds in the world;
2. the desired ZMP rests on the support sole's centre during single support and moves
   linearly from the old support sole to the new one in each double support (from the
   midpoint of both soles at the start);
3. ``pydrake.planning.ZmpPlanner`` (a linear inverted pendulum at the stance's centre-of-mass
   height, the closed-form LQR preview of Tedrake et al., Humanoids 2015) plans the
   centre-of-mass path from rest;
4. the trunk is moved by the plan's difference from the nominal path: both ankles shift by
   minus that difference in the trunk frame, so the stance feet stay where they were.

The gait repeats after its start-up ramp, and so does the plan's difference (the pendulum
converges within a cycle): it is taken from the plan for one cycle starting at
``periodic_from`` and repeated from there, so the reference is still a function of time,
defined for ever, and the reference system's table still repeats.

With ``gait.zmp_corrections`` (``multibody_corrected_plan``) the point-mass plan is corrected
by the whole-body ZMP: the legs' momentum moves the real ZMP by centimetres around each
touchdown, and each pass moves the desired ZMP the other way by the gap measured on the
last plan's cycle, so that the whole-body ZMP, not the point mass's, follows the sole. A gait
with no double support gains nothing from it: its desired ZMP jumps from sole to sole, and
the plan's own point-mass ZMP misses the sole there by centimetres (its offset is a smooth
series, and the jump asks for a step in the centre of mass's acceleration).

With ``gait.zmp_cycle: exact`` (a variant) the repeated cycle is not the preview plan's
harmonics but the periodic solution of the cart-table equation, o - (z/g) o'' = p - c +
(z/g) c'' for the offset o, the desired ZMP p and the nominal centre of mass c, solved exactly
on a fine grid of the cycle (a circulant system, by FFT). Where the desired ZMP jumps (no double
support) its acceleration steps at the touchdown itself, so the ZMP leaves one sole for the
next at that instant; ten harmonics spread the step over tens of milliseconds, and the ZMP
misses the sole by centimetres before each touchdown. The start-up keeps the preview plan,
blended into the exact cycle as into the harmonics.

Assumptions: the whole robot is one point mass at the centre of mass of the zero pose (the
legs are 40 % of the mass, so the feasibility pass's whole-body ZMP is the check that
counts), at a constant height, on flat ground.
"""

from __future__ import annotations

import dataclasses
import logging
from typing import TYPE_CHECKING

import numpy as np
from scipy.interpolate import CubicSpline

from drake_ferl.gait_posing import pose_cycle, stance_soles, trunk_positions
from drake_ferl.whole_body import whole_body_model

if TYPE_CHECKING:
    from drake_ferl.gait import SinusoidalGait

KNOT_SECONDS = 0.005  # s, spacing of the desired-ZMP knots and of the plan's samples
# ZmpPlanner's cost weights: Qy on the ZMP's error (m^2), R on the centre-of-mass
# acceleration ((m/s^2)^2). Drake's default R (0.1) lets the ZMP miss the sole by centimetres
# on this 0.2 m tall robot; 1e-4 keeps it within a millimetre or so of the target.
ZMP_WEIGHT = 1.0
ACCELERATION_WEIGHT = 1e-4
TAIL_CYCLES = 3  # cycles planned past the repeated one, so the plan's end does not reach it
# Plans: the first with the zero pose's centre of mass fixed in the trunk, each next one with
# the centre of mass that the last plan's leg motion gives (the swing leg moves it by mm).
COM_ITERATIONS = 3
HARMONICS = 10  # of the gait cycle kept in the repeated cycle's offset
EXACT_SUBDIVISIONS = 10  # fine-grid points per knot of the exact cycle (0.5 ms; even, so
# that the touchdown half a period in falls on a point)
CORRECTION_SAMPLES = 200  # per cycle, where a multibody correction measures the ZMP's gap


def _not_the_tail_warning(record: logging.LogRecord) -> bool:
    """False for ZmpPlanner's warning that the desired ZMP does not end at rest: every plan
    ends on its tail cycles (``TAIL_CYCLES``), which are planned and not used, so the warning
    said nothing and came once per plan."""
    return "does not end in a stationary condition" not in record.getMessage()


class ZmpTrunkPlan:
    """The trunk's planned offset (x forward, y left, in m) from the gait's steady advance."""

    def __init__(self, gait: SinusoidalGait, zmp_bias: ZmpBias | None = None) -> None:
        """``zmp_bias``: moved off the desired ZMP (the sole's) at each phase of the cycle,
        grown in with the gait's start-up ramp (None: the sole's ZMP as it is)."""
        from pydrake.planning import ZmpPlanner
        from pydrake.trajectories import PiecewisePolynomial

        drake_log = logging.getLogger("drake")
        if _not_the_tail_warning not in drake_log.filters:
            drake_log.addFilter(_not_the_tail_warning)
        c, robot = gait.config, gait.robot
        self.period = c.period
        self.periodic_from = gait.cycle_start()
        # Knots a whole number to the cycle, so that the repeated cycle starts and ends on one.
        knot = c.period / max(1, round(c.period / KNOT_SECONDS))
        count = round((self.periodic_from + (1 + TAIL_CYCLES) * c.period) / knot)
        t = np.arange(count + 1) * knot
        paths = gait.nominal_paths(t)
        stance = stance_soles(paths)
        sole_drop = robot.legs["left"].sole_drop
        p_WT, _ = trunk_positions(paths, stance, sole_drop)
        soles = np.stack([p_WT[:, :2] + paths.left[:, :2] + robot.legs["left"].p_F_sole_center[:2],
                          p_WT[:, :2] + paths.right[:, :2]
                          + robot.legs["right"].p_F_sole_center[:2]], axis=1)  # (N, 2, 2)
        share = left_support_share(t, c.period, c.double_support_time)
        zmp = share[:, None] * soles[:, 0] + (1.0 - share[:, None]) * soles[:, 1]
        if zmp_bias is not None:
            zmp -= gait.envelope(t)[:, None] * zmp_bias.at(t)
        first = round(self.periodic_from / knot)
        cycle = np.zeros(len(t), dtype=bool)
        cycle[first:first + round(c.period / knot) + 1] = True
        model = whole_body_model(robot.sdf_path)
        com_T = np.tile(robot.com_in_trunk, (len(t), 1))  # the zero pose's, at first
        zmp_d = PiecewisePolynomial.FirstOrderHold(t, zmp.T)
        for _ in range(COM_ITERATIONS):
            height = c.stance_height + float(com_T[:, 2].mean())
            nominal_com = p_WT[:, :2] + com_T[:, :2]
            planner = ZmpPlanner()
            planner.Plan(zmp_d, np.concatenate([nominal_com[0], np.zeros(2)]), height,
                         robot.gravity, ZMP_WEIGHT * np.eye(2), ACCELERATION_WEIGHT * np.eye(2))
            offset = planner.get_nominal_com().vector_values(t).T - nominal_com
            # The steady fore-aft offset (the centre of mass over the sole centres, which lie
            # behind the ankles) is left out, so that stance_x keeps its meaning; the pendulum
            # is linear, so the ZMP then rests that far ahead of the sole centre.
            mean_forward = float(offset[cycle][:-1, 0].mean())
            offset[:, 0] -= mean_forward
            com_T = _com_in_trunk(model, gait.joints_of(gait._paths(t, offset)))
        self.com_height = height
        self.mean_forward_offset = mean_forward
        self.cycle_mismatch = float(np.abs(offset[cycle][-1] - offset[cycle][0]).max())
        # The repeated cycle: a Fourier series of its first HARMONICS harmonics, smooth and
        # periodic by construction. The offset's curvature jumps at each touchdown with the
        # swing leg's (the swing curve's), and splines through it rang there by 2 m/s^2,
        # 40 mm of ZMP. The start: a spline through the samples up to the end of the cycle,
        # handed over to the series with a C2 blend over the cycle before ``periodic_from``.
        samples = offset[cycle][:-1]
        kept = min(HARMONICS, len(samples) // 2 - 1)  # below the Nyquist term
        self._coefficients = np.fft.rfft(samples, axis=0)[:kept + 1] / len(samples)
        self._exact_cycle = None
        if c.zmp_cycle == "exact":
            fine = t[first] + np.arange(EXACT_SUBDIVISIONS * round(c.period / knot) + 1) * (
                knot / EXACT_SUBDIVISIONS)
            soles_fine = np.stack([np.stack([np.interp(fine, t, soles[:, foot, axis])
                                             for axis in range(2)], axis=-1)
                                   for foot in range(2)], axis=1)
            share = left_support_share(fine, c.period, c.double_support_time)
            zmp_fine = share[:, None] * soles_fine[:, 0] + (1.0 - share[:, None]) * soles_fine[:, 1]
            if zmp_bias is not None:
                zmp_fine -= zmp_bias.at(fine)
            com = CubicSpline(t, nominal_com, axis=0)
            exact = periodic_cart_table_offset(fine[1] - fine[0], zmp_fine[:-1], com(fine[:-1]),
                                               com(fine[:-1], 2), height / robot.gravity)
            exact[:, 0] -= exact[:, 0].mean()  # as above: stance_x keeps its meaning
            self._exact_cycle = CubicSpline(fine - fine[0], np.vstack([exact, exact[:1]]),
                                            axis=0, bc_type="periodic")
        early = t <= self.periodic_from + c.period + 1e-9
        self._early = CubicSpline(t[early], offset[early], axis=0)

    def trunk_shift(self, t: np.ndarray) -> np.ndarray:
        """(N, 2) planned trunk offset at times ``t`` (s; >= 0) from the steady advance."""
        t = np.asarray(t, dtype=float)
        out = self._series(t)
        blend = _smootherstep((t - (self.periodic_from - self.period)) / self.period)
        starting = blend < 1.0
        early = self._early(np.maximum(t[starting], 0.0))
        out[starting] = early + blend[starting, None] * (out[starting] - early)
        return out

    def _series(self, t: np.ndarray) -> np.ndarray:
        """The repeated cycle's offset at ``t``: the harmonics, or the exact cycle."""
        if self._exact_cycle is not None:
            return self._exact_cycle(np.mod(t - self.periodic_from, self.period))
        angle = 2.0 * np.pi * (t - self.periodic_from) / self.period
        k = np.arange(len(self._coefficients))
        waves = np.exp(1j * np.multiply.outer(angle, k))  # (N, K)
        weights = np.where(k == 0, 1.0, 2.0)  # the real series of a real signal's rfft
        return np.real(waves @ (weights[:, None] * self._coefficients))


@dataclasses.dataclass(frozen=True)
class ZmpBias:
    """A periodic shift (m, x forward and y left) of the desired ZMP, sampled over one cycle."""

    period: float  # s
    phase: np.ndarray  # (M,) sample phases in [0, 1), increasing
    shift: np.ndarray  # (M, 2)

    def at(self, t: np.ndarray) -> np.ndarray:
        """(N, 2) the shift at gait times ``t`` (s), linear between the samples, periodic."""
        phase = np.mod(np.asarray(t, dtype=float) / self.period, 1.0)
        return np.stack([np.interp(phase, self.phase, self.shift[:, k], period=1.0)
                         for k in range(2)], axis=-1)


def multibody_zmp_gap(gait: SinusoidalGait, samples: int = CORRECTION_SAMPLES) -> ZmpBias:
    """How far the whole-body ZMP lies from the point-mass (cart-table) one over a cycle of
    ``gait`` as it is planned now, posed as the feasibility pass poses it; zero where there is
    no ZMP (the ground would have to pull). Legs out of reach raise ValueError."""
    t = gait.sample_cycle(samples)
    q, _ = gait.reference_and_rates(t)
    posed = pose_cycle(gait, t, q, stance_soles(gait.foot_paths(t)),
                       whole_body_model(gait.robot.sdf_path))
    gap = np.nan_to_num(posed.zmp - posed.zmp_cart_table)
    phase = np.mod(t / gait.config.period, 1.0)
    order = np.argsort(phase)
    return ZmpBias(gait.config.period, phase[order], gap[order])


def multibody_corrected_plan(gait: SinusoidalGait) -> ZmpTrunkPlan:
    """The gait's ZMP plan after ``gait.config.zmp_corrections`` multibody corrections."""
    plan = ZmpTrunkPlan(gait)
    for _ in range(gait.config.zmp_corrections):
        gait.__dict__["zmp_plan"] = plan  # the cycle to measure: the gait with this plan
        # A fixed point: the next plan absorbs the gap of the last (summing the gaps, which
        # would be right if the gap did not move with the plan, overshot within two passes).
        plan = ZmpTrunkPlan(gait, multibody_zmp_gap(gait))
    gait.__dict__.pop("zmp_plan", None)
    return plan


def periodic_cart_table_offset(step: float, zmp: np.ndarray, com: np.ndarray,
                               com_acceleration: np.ndarray, height_over_g: float) -> np.ndarray:
    """The periodic offset o (N, 2) of the centre of mass from its nominal path ``com`` whose
    cart-table ZMP, (c + o) - (z/g)(c + o)'', is ``zmp`` at each of N points ``step`` s apart
    over one cycle (o'' by the periodic central difference): the circulant system solved
    exactly by FFT. ``zmp - com`` must be periodic over the N points (both advance by the
    cycle's travel)."""
    n = len(zmp)
    rhs = zmp - com + height_over_g * com_acceleration
    k = np.arange(n // 2 + 1)
    # the eigenvalues of 1 - (z/g) D2, D2 the periodic second difference
    eigen = 1.0 + height_over_g * (2.0 * np.sin(np.pi * k / n) / step) ** 2
    return np.fft.irfft(np.fft.rfft(rhs, axis=0) / eigen[:, None], n=n, axis=0)


def _smootherstep(x: np.ndarray) -> np.ndarray:
    """C2 ramp from 0 (x <= 0) to 1 (x >= 1)."""
    x = np.clip(x, 0.0, 1.0)
    return x * x * x * (x * (6.0 * x - 15.0) + 10.0)


def _com_in_trunk(model, q: np.ndarray) -> np.ndarray:
    """(N, 3) the whole robot's centre of mass in the trunk frame at each joint pose of ``q``."""
    out = np.empty((len(q), 3))
    for i, qi in enumerate(q):
        model.set_state(np.zeros(3), qi)
        out[i] = model.com()
    return out


def left_support_share(t: np.ndarray, period: float, double_support: float) -> np.ndarray:
    """How much of the desired ZMP sits on the left sole at ``t``, in [0, 1].

    The left foot touches down at 0 (mod ``period``), the right half a period later; each
    double support (``double_support`` s after a touchdown) hands the ZMP over linearly from
    the old support sole to the new one, and the single support that follows keeps it there.
    The first double support starts from the midpoint of both soles (standing still).
    """
    half = 0.5 * period
    step = np.floor(t / half + 1e-12).astype(int)
    since = t - step * half
    to_left = step % 2 == 0  # a left touchdown began this half cycle
    handover = np.clip(since / double_support, 0.0, 1.0) if double_support > 0 else np.ones_like(t)
    start = np.where(step == 0, 0.5, 0.0)  # the share that the handover starts from
    gained = start + (1.0 - start) * handover
    return np.where(to_left, gained, 1.0 - gained)
