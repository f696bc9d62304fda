"""The reference gait: continuity, left/right symmetry, phase structure and bad parameters."""

from __future__ import annotations

import numpy as np
import pytest

from drake_ferl.config import GaitConfig
from drake_ferl.config_io import ConfigError
from drake_ferl.gait import SinusoidalGait, cruise_progress

ROLL_JOINTS = [0, 4]  # hip roll and foot roll within one leg


@pytest.fixture(scope="module", params=[None, 0.15], ids=["cubic_swing", "cruise_swing"])
def gait(robot, request):
    """The default gait, with the paper's cubic swing and with the cruise-swing variant."""
    return SinusoidalGait(GaitConfig(swing_ramp=request.param), robot)


def _finite_velocity(paths, dt):
    return {side: np.diff(getattr(paths, side), axis=0) / dt for side in ("left", "right")}


def test_foot_paths_are_continuous_in_position_and_velocity(gait):
    dt = 1e-4
    t = np.arange(0.0, 3 * gait.config.period, dt)
    paths = gait.foot_paths(t)
    velocity = _finite_velocity(paths, dt)
    for side in ("left", "right"):
        step = np.abs(np.diff(getattr(paths, side), axis=0)).max()
        assert step < 1e-4, f"{side} foot jumps by {step} m in {dt} s"
        # A velocity jump would show as a change of order 0.1 m/s between two samples.
        dv = np.abs(np.diff(velocity[side], axis=0)).max()
        assert dv < 5e-3, f"{side} foot velocity jumps by {dv} m/s"
    assert np.abs(np.diff(paths.sway)).max() < 1e-4


def test_velocity_is_continuous_at_every_phase_boundary(gait):
    c = gait.config
    half = c.period / 2
    double = c.double_support_ratio * half
    boundaries = [k * half + offset for k in range(2, 6) for offset in (0.0, double)]
    eps = 1e-6
    for tb in boundaries:
        before = gait.foot_paths([tb - 2 * eps, tb - eps])
        after = gait.foot_paths([tb + eps, tb + 2 * eps])
        for side in ("left", "right"):
            v_before = (getattr(before, side)[1] - getattr(before, side)[0]) / eps
            v_after = (getattr(after, side)[1] - getattr(after, side)[0]) / eps
            assert np.allclose(v_before, v_after, atol=1e-3), (tb, side, v_before, v_after)


def test_left_and_right_are_mirror_images_half_a_period_apart(gait):
    c = gait.config
    t = gait.sample_cycle(97)
    now, later = gait.foot_paths(t), gait.foot_paths(t + c.period / 2)
    mirror = np.array([1.0, -1.0, 1.0])
    assert np.allclose(later.left, now.right * mirror, atol=1e-12)
    assert np.allclose(later.right, now.left * mirror, atol=1e-12)
    assert np.allclose(later.sway, -now.sway, atol=1e-12)
    q_now, q_later = gait.joint_reference(t), gait.joint_reference(t + c.period / 2)
    sign = np.ones(5)
    sign[ROLL_JOINTS] = -1.0  # roll axes are +x on both legs, so mirrored rolls flip sign
    assert np.allclose(q_later[:, :5], q_now[:, 5:] * sign, atol=1e-9)
    assert np.allclose(q_later[:, 5:], q_now[:, :5] * sign, atol=1e-9)


def test_four_phase_structure(gait):
    """Double support, then one foot swings while the stance foot moves back at the nominal
    speed (so it stands still in the world), then the mirror image."""
    c = gait.config
    dt = 1e-4
    start = gait.sample_cycle(1)[0]
    t = start + np.arange(0.0, c.period, dt)
    paths = gait.foot_paths(t)
    half = c.period / 2
    double = c.double_support_ratio * half
    tau = t - start
    phase1 = tau < double
    phase2 = (tau > double) & (tau < half)
    phase3 = (tau > half) & (tau < half + double)
    phase4 = tau > half + double
    assert not paths.left_swing[phase1 | phase2 | phase3].any()
    assert not paths.right_swing[phase1 | phase3 | phase4].any()
    assert paths.right_swing[phase2].mean() > 0.99 and paths.left_swing[phase4].mean() > 0.99
    # The trunk sways over the left foot in the first half cycle and over the right foot in the
    # second, peaking a quarter cycle plus sway_phase (as a fraction of 2 pi) after touchdown.
    assert paths.sway.max() == pytest.approx(c.sway_amplitude, rel=1e-3)
    assert paths.sway.min() == pytest.approx(-c.sway_amplitude, rel=1e-3)
    peak = tau[np.argmax(paths.sway)]
    assert peak == pytest.approx((0.25 + c.sway_phase / (2 * np.pi)) * c.period, abs=2e-3)
    assert tau[np.argmin(paths.sway)] == pytest.approx(peak + half, abs=2e-3)
    # The stance foot moves backward at the nominal speed: stationary in the world.
    vx_left = np.diff(paths.left[:, 0]) / dt
    stance = ~paths.left_swing[:-1] & ~paths.left_swing[1:]
    assert np.allclose(vx_left[stance], -c.nominal_speed, atol=1e-6)
    # The swing foot lifts by the step height at mid-swing.
    lift = paths.right[:, 2] - paths.left[:, 2]
    assert lift[phase2].max() == pytest.approx(c.step_height, rel=1e-4)


def test_joint_rates_match_the_references(gait):
    # Away from the phase boundaries, where the acceleration (not the velocity) may jump.
    t = gait.sample_cycle(50) + 0.003
    q, qd = gait.reference_and_rates(t)
    h = 1e-6
    numeric = (gait.joint_reference(t + h) - gait.joint_reference(t - h)) / (2 * h)
    assert np.allclose(qd, numeric, atol=1e-4)
    assert np.allclose(q, gait.joint_reference(t))


def test_references_stay_inside_the_joint_limits(gait, robot):
    q = gait.joint_reference(np.linspace(0, 3 * gait.config.period, 600))
    assert (q >= robot.lower).all() and (q <= robot.upper).all()


def test_start_is_standing_with_feet_side_by_side(gait):
    paths = gait.foot_paths(0.0)
    assert paths.left[0, 0] == pytest.approx(gait.config.stance_x)
    assert paths.right[0, 0] == pytest.approx(gait.config.stance_x)
    assert paths.sway[0] == 0.0


@pytest.mark.parametrize("ramp", [0.1, 0.25, 0.5])
def test_cruise_progress_rises_cruises_and_lands_at_rest(ramp):
    s = np.linspace(0.0, 1.0, 20001)
    x = cruise_progress(s, ramp)
    v = np.gradient(x, s)
    assert x[0] == 0.0 and x[-1] == pytest.approx(1.0, abs=1e-12)
    assert v[0] == pytest.approx(0.0, abs=1e-3) and v[-1] == pytest.approx(0.0, abs=1e-3)
    assert v.max() == pytest.approx(1.0 / (1.0 - ramp), rel=1e-4)  # cruise speed
    assert np.abs(np.diff(v)).max() < 1e-3  # no velocity jump at the ramps' ends
    if ramp == 0.5:  # two half-cosine ramps that meet: the cycloid
        assert np.allclose(x, s - np.sin(2 * np.pi * s) / (2 * np.pi), atol=1e-12)


@pytest.mark.parametrize("ramp", [0.1, 0.3])
def test_the_cruise_swing_foot_lands_and_lifts_at_rest_and_cruises(robot, ramp):
    """In the world, the swing foot (trunk-frame x plus the trunk's nominal advance) starts
    and ends at rest where the cubic swing does, and peaks at 1 / (1 - ramp) times its mean
    speed over the swing, against the cubic swing's 1.5."""
    c = GaitConfig(swing_ramp=ramp, ramp_time=0.0)
    cubic = SinusoidalGait(GaitConfig(ramp_time=0.0), robot).nominal_paths
    cruise = SinusoidalGait(c, robot).nominal_paths
    single, lift_off = c.single_support_time, c.stance_time  # left: touchdown at t = 0
    dt = 1e-5
    t = lift_off + np.arange(0.0, single + dt / 2, dt)
    x, x_cubic = cruise(t).left[:, 0] + c.nominal_speed * t, cubic(t).left[:, 0] + c.nominal_speed * t
    assert x[0] == pytest.approx(x_cubic[0], abs=1e-12)
    assert x[-1] == pytest.approx(x_cubic[-1], abs=1e-12)
    speed = np.gradient(x, dt)
    stride = x[-1] - x[0]
    assert stride == pytest.approx(c.nominal_speed * c.period, rel=1e-9)  # one cycle's travel
    mean = stride / single
    assert speed[0] == pytest.approx(0.0, abs=1e-3 * mean)
    assert speed[-1] == pytest.approx(0.0, abs=1e-3 * mean)
    assert speed.max() == pytest.approx(mean / (1.0 - ramp), rel=1e-3)
    assert np.gradient(x_cubic, dt).max() == pytest.approx(1.5 * mean, rel=1e-3)


@pytest.mark.parametrize(("change", "message"), [
    ({"swing_ramp": 0.0}, "gait.swing_ramp must be null or in \\(0, 0.5\\], got 0.0"),
    ({"swing_ramp": 0.6}, "got 0.6"),
    ({"step_length": 0.3}, "step_length=0.3"),
    ({"stance_height": 0.3}, "out of reach"),
    ({"period": 0.0}, "gait.period must be > 0"),
    ({"period": -1.0}, "gait.period must be > 0"),
    ({"double_support_ratio": 1.0}, "double_support_ratio"),
    ({"swing_space": "spline"}, "unknown gait.swing_space 'spline' \\(known: cartesian, joint\\)"),
])
def test_bad_gait_parameters_are_named(robot, change, message):
    with pytest.raises(ConfigError, match=message):
        SinusoidalGait(GaitConfig(**change), robot)


@pytest.mark.parametrize("ramp", [None, 0.2], ids=["hermite", "cruise"])
def test_the_joint_space_swing_is_level_continuous_and_meets_the_apex(robot, ramp):
    """gait.swing_space joint, by the leg's forward kinematics (``leg_fk``, itself checked
    against Drake's): the stance leg is the paper's; the swing leg's joints and rates are
    continuous at lift-off and touchdown; the foot stays level; at mid-swing the ankle is
    where the Cartesian path has it (midway, step_height up)."""
    from drake_ferl.kinematics import leg_fk

    paper = SinusoidalGait(GaitConfig(ramp_time=0.0), robot)
    config = GaitConfig(ramp_time=0.0, swing_space="joint", swing_ramp=ramp)
    joint = SinusoidalGait(config, robot)
    cartesian = SinusoidalGait(GaitConfig(ramp_time=0.0, swing_ramp=ramp), robot)
    left, leg = robot.leg_slice("left"), robot.legs["left"]
    lift_off, single = config.stance_time, config.single_support_time  # left touches down at 0
    stance = np.linspace(0.0, lift_off - 1e-3, 50)
    np.testing.assert_array_equal(joint.joint_reference(stance)[:, left],
                                  paper.joint_reference(stance)[:, left])
    eps = 1e-7
    for edge in (lift_off, lift_off + single):
        q, v = joint.reference_and_rates(np.array([edge - eps, edge + eps]))
        np.testing.assert_allclose(q[0, left], q[1, left], atol=1e-5)
        np.testing.assert_allclose(v[0, left], v[1, left], atol=1e-3 * np.abs(v).max())
    swing = lift_off + np.linspace(0.0, single, 101)
    ankle, foot = leg_fk(joint.joint_reference(swing)[:, left], leg)
    np.testing.assert_allclose(foot, np.broadcast_to(np.eye(3), foot.shape), atol=1e-9)
    ends = cartesian.foot_paths(np.array([lift_off, lift_off + single])).left
    apex = ends.mean(axis=0) + np.array([0.0, 0.0, config.step_height])
    np.testing.assert_allclose(ankle[50], apex, atol=1e-9)
    assert ankle[:, 2].max() >= apex[2] - 1e-9  # it lifts the foot at least as high


def test_the_joint_space_swing_is_refused_with_a_stairs_plan(robot):
    from drake_ferl.config import SimConfig, StairsPlanConfig
    from drake_ferl.stairs_plan import StairsPlan

    plan = StairsPlan(GaitConfig(), SimConfig(terrain="stairs"), StairsPlanConfig(enabled=True))
    with pytest.raises(ConfigError, match="swing_space joint .* control.stairs_plan"):
        SinusoidalGait(GaitConfig(swing_space="joint"), robot, heights=plan)
