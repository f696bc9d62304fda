"""Capture-point stepping: the reference lands each swing foot where the trunk's measured
velocity says it should (a variant beyond the paper, ``control.capture_step``).

The linear inverted pendulum (``push_bounds``) moves its capture point xi = x + v / omega by
e / omega when the trunk's horizontal velocity differs from the gait's own by e. A foot that
lands that much further along e puts the support back under the capture point: the classic
capture-point (Raibert-style) foothold rule. Here

- e is the trunk's measured horizontal velocity in its heading frame minus the velocity the
  same reference has, at the same moment of its cycle, when nothing disturbs it
  (``PeriodicVelocity``, fitted to a simulation of the reference alone). The kinematic plan
  is no nominal: walking alone, the trunk's sideways velocity differs from the plan's by up
  to +-0.19 m/s, which made every step a "recovery" step and the gait fall;
- each foot's landing offset is ``gain * e / omega``, fore-aft within +-``max_forward`` and
  sideways outward only, within ``max_sideways`` (a foot never steps across the other);
  backward within ``max_backward`` when it is set;
- over a swing, the foot's offset blends (smoothstep of the swing's progress) from the offset
  it stood on to the latest target, so the reference stays continuous at lift-off; at
  touchdown the target of the last swing sample is kept for the whole stance;
- with ``reverse_gain`` the gait's clock can run backward (``clock_rate``): a swing played
  backward keeps the target it had, so it returns over the same path and lands where it
  lifted off, on the offset it stood on; a swing entered from its end has that stance offset
  as its target, so no offset jumps either way;
- with ``roll_lift_gain`` each swing ankle's target is raised for the trunk's measured roll
  (``roll_lift``): to the height of the target rotated back about the trunk's x axis.
  Without it, a trunk that rolls toward the swing side brings the foot down on its outer
  edge a sixth of a swing early, and the unloaded stance foot is swept back along the
  ground, a sixth of the stride lost (analysis/gait_walk_0.3/exact_cycle/footholds.txt).

Everything here is numpy; ``systems.capture_reference`` is the Drake system around it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from drake_ferl.config import CaptureStepConfig
from drake_ferl.gait import SinusoidalGait, smoothstep
from drake_ferl.kinematics import leg_ik

_RATE_STEP = 1e-5  # s, central difference for the nominal velocity and the joint rates
MEMORY_SIZE = 10  # old offsets (2 x 2), last swing targets (2 x 2), last swing progress (2)
LEFT, RIGHT = 0, 1
ROLL_LIFT_RISE = 0.3  # share of the swing over which the roll lift grows from 0 to full


def to_heading_frame(v_world_xy: np.ndarray, yaw: float) -> np.ndarray:
    """A horizontal world vector expressed in the frame turned by ``yaw`` about z."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([c * v_world_xy[0] + s * v_world_xy[1], -s * v_world_xy[0] + c * v_world_xy[1]])


@dataclasses.dataclass(frozen=True)
class PeriodicVelocity:
    """A horizontal velocity that repeats every gait cycle: a Fourier series in the cycle's
    phase, scaled by the gait's start-up ramp."""

    period: float  # s
    coefficients: np.ndarray  # (1 + 2 * harmonics, 2): constant, then cos k, sin k per k
    gait: SinusoidalGait

    def __call__(self, t: float) -> np.ndarray:
        features = _fourier_features(np.atleast_1d(t), self.period, self.harmonics)
        return self.gait.envelope(np.atleast_1d(t))[0] * (features @ self.coefficients)[0]

    @property
    def harmonics(self) -> int:
        return (len(self.coefficients) - 1) // 2


def _fourier_features(times: np.ndarray, period: float, harmonics: int) -> np.ndarray:
    angle = 2.0 * np.pi * np.asarray(times)[:, None] / period
    k = np.arange(1, harmonics + 1)[None, :]
    return np.concatenate([np.ones((len(times), 1)), np.cos(k * angle), np.sin(k * angle)],
                          axis=1)


def fit_periodic_velocity(times: np.ndarray, velocities: np.ndarray, gait: SinusoidalGait,
                          harmonics: int = 6) -> PeriodicVelocity:
    """Least-squares Fourier fit of velocities (N, 2) sampled at ``times`` (after the ramp)."""
    period = gait.config.period
    features = _fourier_features(times, period, harmonics)
    coefficients, *_ = np.linalg.lstsq(features, np.asarray(velocities), rcond=None)
    return PeriodicVelocity(period, coefficients, gait)


def planned_trunk_velocity(gait: SinusoidalGait, cycles: int = 2,
                           step: float = 0.001) -> PeriodicVelocity:
    """The trunk's horizontal velocity over the cycle of ``gait`` as planned: a level trunk
    that keeps every stance ankle still (``gait_posing.trunk_positions``, as the feasibility
    pass poses the gait), differentiated over ``cycles`` whole cycles after the start-up and
    fitted like a walked one. The plan heads along the world's x, so this is its heading frame."""
    from drake_ferl.gait_posing import stance_soles, trunk_positions

    period = gait.config.period
    start = gait.periodic_from() + period
    times = start + np.arange(round(cycles * period / step) + 1) * step
    paths = gait.foot_paths(times)
    p_WT, _ = trunk_positions(paths, stance_soles(paths), gait.robot.legs["left"].sole_drop)
    velocity = np.diff(p_WT[:, :2], axis=0) / step  # at the midpoints
    return fit_periodic_velocity(0.5 * (times[1:] + times[:-1]), velocity, gait)


class CaptureStepper:
    """The capture-step reference of one gait: foothold offsets and joint references."""

    def __init__(self, gait: SinusoidalGait, config: CaptureStepConfig, omega: float,
                 nominal: PeriodicVelocity) -> None:
        """``nominal``: the trunk's velocity (heading frame) when nothing disturbs the gait."""
        if omega <= 0:
            raise ValueError(f"omega must be > 0 1/s, got {omega}")
        self.gait = gait
        self.config = config
        self.omega = omega
        self.nominal_trunk_velocity = nominal

    def clock_rate(self, error_xy: np.ndarray) -> float:
        """How fast the gait's clock runs against real time for a trunk velocity error:
        1 + min(timing_gain max(|e| - timing_deadband, 0), max_speedup) (1 without timing).
        With ``reverse_gain``, a backward error e_x < -timing_deadband slows it instead, to
        1 - min(reverse_gain (-e_x - timing_deadband), max_reverse), below 0 playing the
        gait backward: the stance leg then sweeps forward under a trunk that moves back, and
        the swing foot steps back."""
        c = self.config
        backward = -float(error_xy[0]) - c.timing_deadband
        if c.reverse_gain > 0 and backward > 0:
            return 1.0 - min(c.reverse_gain * backward, c.max_reverse)
        excess = max(float(np.linalg.norm(error_xy)) - c.timing_deadband, 0.0)
        return 1.0 + min(c.timing_gain * excess, c.max_speedup)

    def targets(self, error_xy: np.ndarray) -> np.ndarray:
        """(2, 2): each foot's landing offset [dx, dy] for a trunk velocity error ``error_xy``."""
        c = self.config
        raw = c.gain * np.asarray(error_xy, dtype=float) / self.omega
        dx = np.clip(raw[0], -c.backward_bound, c.max_forward)
        return np.array([[dx, np.clip(raw[1], 0.0, c.max_sideways)],     # left: outward is +y
                         [dx, np.clip(raw[1], -c.max_sideways, 0.0)]])   # right: outward is -y

    # --- the per-step update ----------------------------------------------------------------
    def update(self, t: float, error_xy: np.ndarray, memory: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One control step at time ``t`` with trunk velocity error ``error_xy``.

        ``memory`` (``MEMORY_SIZE``) is the feet's state from the step before (zeros at the
        start). Returns (old offsets (2, 2), targets (2, 2), the new memory); a swinging foot's
        offset blends between the two, a standing foot's is its old offset."""
        old = memory[0:4].reshape(2, 2).copy()
        last = memory[4:8].reshape(2, 2).copy()
        before = memory[8:10]  # each foot's swing progress at the step before, < 0 standing
        targets = self.targets(error_xy)
        progress = np.array([p[0] for p in self.gait.swing_progress(t)])
        for foot in (LEFT, RIGHT):
            if progress[foot] >= 0:
                played_backward = (progress[foot] < before[foot] if before[foot] >= 0
                                   else progress[foot] > 0.5)  # entered from its end
                if played_backward:
                    targets[foot] = last[foot]
                else:
                    last[foot] = targets[foot]
            else:
                if before[foot] >= 0:  # touched down
                    if before[foot] > 0.5:  # at the swing's end: stand on its last target
                        old[foot] = last[foot]
                    last[foot] = old[foot]  # (at its start, played back: where it stood)
                targets[foot] = old[foot]
        memory = np.concatenate([old.ravel(), last.ravel(),
                                 np.where(progress >= 0, progress, -1.0)])
        return old, targets, memory

    def ankle_targets(self, times: np.ndarray, swing_at: np.ndarray, old: np.ndarray,
                      targets: np.ndarray, roll: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Ankle targets (trunk frame) of both feet at ``times``, with each foot's offset blended
        by its swing progress if it swings at the step's time (``swing_at``), else its old one;
        then, with ``roll_lift_gain``, their heights corrected for the trunk's ``roll`` (rad)."""
        paths = self.gait.foot_paths(times)
        feet = [paths.left.copy(), paths.right.copy()]
        progress = self.gait.swing_progress(times)
        for foot in (LEFT, RIGHT):
            if swing_at[foot]:
                blend = smoothstep(np.clip(progress[foot], 0.0, 1.0))[:, None]
                offset = (1.0 - blend) * old[foot] + blend * targets[foot]
            else:
                offset = np.broadcast_to(old[foot], (len(times), 2))
            feet[foot][:, :2] += offset
        if self.config.roll_lift_gain > 0:
            feet = self.roll_lift(times, feet, roll)
        return feet[LEFT], feet[RIGHT]

    def roll_lift_weights(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per foot, how much of the roll lift it gets at ``times``: growing (smoothstep) over
        the swing's first ``ROLL_LIFT_RISE``, full to the touchdown, then fading (smoothstep)
        over the stance's first ``roll_lift_hold`` seconds, so the target never jumps."""
        hold = self.config.roll_lift_hold
        progress, elapsed = self.gait.swing_progress(times), self.gait.stance_elapsed(times)
        left, right = (np.where(p >= 0, smoothstep(np.clip(p / ROLL_LIFT_RISE, 0.0, 1.0)),
                                1.0 - smoothstep(np.clip(e / hold, 0.0, 1.0)))
                       for p, e in zip(progress, elapsed, strict=True))
        return left, right

    def roll_lift(self, times: np.ndarray, feet: list[np.ndarray], roll: float
                  ) -> list[np.ndarray]:
        """``feet`` (ankle targets (N, 3) in the trunk frame) with each height raised toward
        that of the target rotated back about the trunk's x axis by ``roll_lift_gain * roll``
        (Rx(a)^T p: z' = cos(a) z - sin(a) y), by the foot's ``roll_lift_weights``. Only the
        height changes (the rotation's sideways part would move the foothold), and only up:
        a trunk rolled away from a foot already holds it higher. Both choices were measured
        against their alternatives (analysis/gait_walk_0.3/exact_cycle/roll_lift/)."""
        a = self.config.roll_lift_gain * roll
        lifted = []
        for p, weight in zip(feet, self.roll_lift_weights(times), strict=True):
            p = p.copy()
            raised = np.maximum(np.cos(a) * p[:, 2] - np.sin(a) * p[:, 1] - p[:, 2], 0.0)
            p[:, 2] += weight * raised
            lifted.append(p)
        return lifted

    def reference_and_rates(self, t: float, old: np.ndarray, targets: np.ndarray,
                            roll: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(q_ref, qdot_ref) at ``t`` with the step's offsets and, with ``roll_lift_gain``,
        the trunk's measured ``roll`` (rad, held over the rate's difference). An unreachable
        target has its offsets and roll halved (up to three times, then dropped) so the leg
        IK always has an answer."""
        h = _RATE_STEP
        times = np.array([t - h, t, t + h])
        swing_at = np.array([p[0] >= 0 for p in self.gait.swing_progress(t)])
        robot = self.gait.robot
        for scale in (1.0, 0.5, 0.25, 0.125, 0.0):
            left, right = self.ankle_targets(times, swing_at, scale * old, scale * targets,
                                             scale * roll)
            try:
                q = np.concatenate([leg_ik(left, robot.legs["left"]),
                                    leg_ik(right, robot.legs["right"])], axis=-1)
                break
            except ValueError:
                if scale == 0.0:
                    raise
        return q[1], (q[2] - q[0]) / (2 * h)
