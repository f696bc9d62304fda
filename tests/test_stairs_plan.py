"""The stairs plan (a variant of the reference): foot heights from the flight's geometry,
checked against the terrain's own heights and by hand; on flat ground it is the paper's gait."""

from __future__ import annotations

import numpy as np
import pytest

from drake_ferl.config import GaitConfig, SimConfig, StairsConfig, StairsPlanConfig
from drake_ferl.config_io import ConfigError
from drake_ferl.gait import SinusoidalGait
from drake_ferl.stairs_plan import StairsPlan
from drake_ferl.terrain import ground_height

STAIRS = SimConfig(terrain="stairs", stairs=StairsConfig(rise=0.015, run=0.14, start_x=0.25))


def test_the_planned_trunk_walks_at_the_ratio_of_the_nominal_speed():
    gait = GaitConfig()
    plan = StairsPlan(gait, STAIRS, StairsPlanConfig(speed_ratio=0.8))
    ramp = gait.ramp_time
    # through the ramp the trunk covers half of what it would at full speed (the integral of
    # smoothstep over [0, 1] is 1/2), then 0.8 V per second
    assert plan.trunk_x(ramp) == pytest.approx(0.8 * gait.nominal_speed * ramp / 2)
    assert plan.trunk_x(ramp + 2.0) - plan.trunk_x(ramp) == pytest.approx(
        0.8 * gait.nominal_speed * 2.0)
    assert plan.trunk_x(-1.0) == 0.0


def test_footholds_take_the_height_of_the_tread_under_them():
    gait = GaitConfig()
    plan = StairsPlan(gait, STAIRS)
    single = (1 - gait.double_support_ratio) * gait.period / 2
    reach = 0.5 * gait.nominal_speed * (gait.period - single)
    for touchdown in np.arange(1, 40) * gait.period / 2:
        x = plan.trunk_x(touchdown) + gait.stance_x + reach  # after the ramp: the whole reach
        assert plan.foothold_height(touchdown) == pytest.approx(ground_height(x, STAIRS))


def test_standing_feet_keep_their_tread_and_the_trunk_plan_is_their_mean():
    gait = GaitConfig()
    plan = StairsPlan(gait, STAIRS)
    t = np.linspace(0.0, 12.0, 2401)
    left, right = plan.foot_heights(t)
    assert left.min() == 0.0 and left.max() == pytest.approx(5 * 0.015)  # climbs all 5 steps
    # heights only change while that foot swings (its single-support window), and smoothly
    paths = SinusoidalGait(gait, _robot()).swing_progress(t)
    for heights, progress in ((left, paths[0]), (right, paths[1])):
        change = np.abs(np.diff(heights)) > 1e-12
        swinging = (progress[:-1] >= 0) | (progress[1:] >= 0)  # in or at an end of a swing
        assert np.all(swinging[change])
        assert np.abs(np.diff(heights)).max() < 0.015 / 10  # no jump: a riser spread over a swing
    d_left, d_right = plan.ankle_offsets(t)
    np.testing.assert_allclose(d_left, -d_right)
    np.testing.assert_allclose(d_left, left - 0.5 * (left + right))


def test_on_flat_ground_the_plan_changes_nothing(robot):
    gait = GaitConfig()
    plain = SinusoidalGait(gait, robot)
    planned = SinusoidalGait(gait, robot, heights=StairsPlan(gait, SimConfig()))
    t = np.linspace(0.0, 3.0, 301)
    np.testing.assert_array_equal(planned.joint_reference(t), plain.joint_reference(t))
    assert planned.periodic_from() == plain.periodic_from()


def test_on_the_stairs_the_leg_on_the_higher_tread_is_shorter(robot):
    """Between treads, the ankle of the higher foot sits higher under the trunk by the
    riser (kinematics.leg_fk of the reference's joint angles, itself checked against
    Drake's FK of the SDF)."""
    from drake_ferl.kinematics import leg_fk

    gait = GaitConfig()
    plan = StairsPlan(gait, STAIRS)
    planned = SinusoidalGait(gait, robot, heights=plan)
    t = np.linspace(3.0, 10.0, 701)
    left_h, right_h = plan.foot_heights(t)
    q = planned.joint_reference(t)
    differ = np.abs(left_h - right_h) > 0.014
    assert differ.any()
    for k in np.flatnonzero(differ)[::25]:
        z_left = leg_fk(q[k, :5], robot.legs["left"])[0][2]
        z_right = leg_fk(q[k, 5:], robot.legs["right"])[0][2]
        plain_left = leg_fk(SinusoidalGait(gait, robot).joint_reference(t[k])[:5],
                            robot.legs["left"])[0][2]
        plain_right = leg_fk(SinusoidalGait(gait, robot).joint_reference(t[k])[5:],
                             robot.legs["right"])[0][2]
        assert (z_left - plain_left) - (z_right - plain_right) == pytest.approx(
            left_h[k] - right_h[k], abs=1e-9)


def test_bad_ratio():
    with pytest.raises(ConfigError, match="speed_ratio"):
        StairsPlanConfig(speed_ratio=0.0)


def _robot():
    from drake_ferl.robot import load_robot

    return load_robot()


@pytest.mark.parametrize("soft", [False, True])
def test_a_rising_foot_lands_at_the_speed_of_its_edge_lift(soft):
    """The edge lift's bump 1 - (2s - 1)^4 sets a rising foot down at 8 edge_lift / T_single
    (by hand: its slope at s = 1 is -8); squared (``soft_landing``), at no speed."""
    gait = GaitConfig()
    lift = 0.01
    plan = StairsPlan(gait, STAIRS, StairsPlanConfig(edge_lift=lift, soft_landing=soft))
    single = gait.single_support_time
    eps = 1e-7
    speeds = []  # the left foot's (it touches down at whole periods), just before touchdown
    for k in range(1, int(12.0 / gait.period)):
        touchdown = k * gait.period
        if plan.foothold_height(touchdown) > plan.foothold_height(touchdown - gait.period):
            z = plan.foot_heights(np.array([touchdown - 2 * eps, touchdown - eps]))[0]
            speeds.append((z[1] - z[0]) / eps)
    assert speeds, "no rising swing in 12 s"
    expected = 0.0 if soft else -8.0 * lift / single
    np.testing.assert_allclose(speeds, expected, atol=0.02 * 8.0 * lift / single)
