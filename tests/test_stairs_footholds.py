"""The stairs plan's foothold variant and the riser geometry of the stairs probe, checked
against the terrain's own heights, by hand, and against the paper's gait on flat ground."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from drake_ferl.config import GaitConfig, SimConfig, StairsConfig, StairsPlanConfig
from drake_ferl.config_io import ConfigError, load_config
from drake_ferl.gait import SinusoidalGait
from drake_ferl.stairs_plan import StairsPlan
from drake_ferl.stairs_probe import edge_clearance, foothold
from drake_ferl.terrain import ground_height, riser_edges, stairs_sdf, tread_of

STAIRS = SimConfig(terrain="stairs", stairs=StairsConfig(rise=0.015, run=0.14, start_x=0.25))
GAIT_STAIRS = "drake_ferl/configs/gait_stairs.yaml"
REFERENCE_PLAN = "drake_ferl/configs/stairs_reference_plan.yaml"
FOOTHOLDS = StairsPlanConfig(enabled=True, speed_ratio=0.92, x_offset=-0.03, footholds=True,
                             edge_margin=0.02, rise_fraction=0.5, edge_lift=0.008)


@pytest.mark.parametrize("direction", ["up", "down"])
def test_riser_edges_and_treads_agree_with_the_generated_stairs_sdf(direction):
    """The flight's geometry against the boxes that the plant gets (stairs_sdf's poses and
    sizes): the height under x is the highest box top whose span holds x."""
    import re

    sim = dataclasses.replace(STAIRS, stairs=dataclasses.replace(STAIRS.stairs,
                                                                 direction=direction))
    s = sim.stairs
    np.testing.assert_allclose(riser_edges(s), [0.25, 0.39, 0.53, 0.67, 0.81])
    boxes = re.findall(r'<collision name="step_\d+">\s*<pose>([\d.e-]+) 0 ([\d.e-]+) 0 0 0</pose>'
                       r'\s*<geometry><box><size>([\d.e-]+) [\d.e-]+ ([\d.e-]+)</size>',
                       stairs_sdf(s))
    assert len(boxes) == s.count
    spans = [(float(cx) - float(length) / 2, float(cx) + float(length) / 2,
              float(cz) + float(height) / 2) for cx, cz, length, height in boxes]
    x = np.linspace(-0.1, 1.3, 1401)
    x = x[np.min(np.abs(x[:, None] - riser_edges(s)[None, :]), axis=1) > 1e-6]  # not on an edge
    expected = [max([top for lo, hi, top in spans if lo <= xi <= hi], default=0.0) for xi in x]
    np.testing.assert_allclose(ground_height(x, sim), expected, atol=1e-9)
    treads = tread_of(x, s)
    np.testing.assert_allclose((treads if direction == "up" else s.count - treads) * s.rise,
                               expected, atol=1e-9)
    assert expected[0] == pytest.approx(0.0 if direction == "up" else s.top_height)


def test_foothold_classification_by_hand():
    s = STAIRS.stairs
    on = foothold(0.27, 0.365, s)  # heel 20 mm past riser 1, toe 25 mm before riser 2
    assert (on.heel_tread, on.toe_tread, on.straddles) == (1, 1, False)
    assert on.to_next_riser == pytest.approx(0.025) and on.from_last_edge == pytest.approx(0.02)
    across = foothold(0.2, 0.295, s)
    assert across.straddles and (across.heel_tread, across.toe_tread) == (0, 1)
    with pytest.raises(ValueError):
        foothold(0.3, 0.2, s)


def test_edge_clearance_of_a_hand_computed_swing():
    """A 0.1 m sole moving from heel 0.10 to 0.28 m while its lowest point descends linearly
    from 30 to 10 mm: it overlaps the first edge (0.25 m) for heel x in [0.15, 0.25], where the
    lowest point is lowest at heel 0.25: 30 - 20 * 0.15 / 0.18 = 13.33 mm, so -1.67 mm over a
    15 mm riser; its toe (0.38 m at most) never reaches the second edge (0.39 m)."""
    heel = np.linspace(0.10, 0.28, 1801)
    z = 0.030 - 0.020 * (heel - 0.10) / 0.18
    out = edge_clearance(heel, heel + 0.1, z, STAIRS.stairs)
    assert set(out) == {0}
    assert out[0] == pytest.approx(0.030 - 0.020 * 0.15 / 0.18 - 0.015, abs=1e-6)


@pytest.mark.parametrize("which", ["least shift", "cadence of the stairs reference"])
def test_every_planned_foothold_lies_on_one_tread(robot, which):
    gait = load_config(GaitConfig, GAIT_STAIRS)
    config = FOOTHOLDS if which == "least shift" else load_config(StairsPlanConfig, REFERENCE_PLAN)
    plan = StairsPlan.from_config(gait, STAIRS, config)
    rear, front = plan.sole
    leg = robot.legs["left"]
    assert front - rear == pytest.approx(leg.sole_size[0])  # the SDF's sole, not a copy
    m = config.edge_margin
    for i in range(1, 80):
        t = i * plan.half
        heel = float(plan.natural_ankle_x(t) + plan.shift(i)) + rear
        toe = heel + (front - rear)
        # the terrain under the heel and under the toe (each a margin inward) is one tread
        assert ground_height(heel - m + 1e-9, STAIRS) == ground_height(toe + m - 1e-9, STAIRS)
        assert plan.foothold_height(t) == pytest.approx(ground_height(0.5 * (heel + toe), STAIRS))
    assert plan.foothold_height(79 * plan.half) == pytest.approx(STAIRS.stairs.top_height)


def test_a_foot_lands_where_its_shift_says_whatever_the_trunk_does(robot):
    """World x of the ankle at a touchdown = trunk (plan + its shift) + its trunk-frame x
    = the natural foothold + its own shift (the trunk's part cancels), however the trunk's
    shift moves; with transfer 0 the trunk's shift is the mean of the feet's."""
    gait = load_config(GaitConfig, GAIT_STAIRS)
    plan = StairsPlan.from_config(gait, STAIRS, FOOTHOLDS)
    t = np.linspace(0.0, 15.0, 3001)
    np.testing.assert_allclose(plan.trunk_shift(t), 0.5 * np.add(*plan.foot_shifts(t)),
                               atol=1e-12)
    plan = StairsPlan.from_config(gait, STAIRS, dataclasses.replace(FOOTHOLDS, transfer=0.7))
    ref = SinusoidalGait(gait, robot, heights=plan)
    for i in range(4, 30):
        t = i * plan.half
        side = "left" if i % 2 == 0 else "right"
        foot = getattr(ref.foot_paths(t), side)[0]
        trunk = plan.trunk_x(t) + plan.trunk_shift(t)[0]
        assert float(trunk + foot[0]) == pytest.approx(
            float(plan.natural_ankle_x(t) + plan.shift(i)), abs=1e-9)


def test_on_flat_ground_the_foothold_plan_is_the_papers_gait(robot):
    gait = load_config(GaitConfig, GAIT_STAIRS)
    plain = SinusoidalGait(gait, robot)
    t = np.linspace(0.0, 6.0, 601)
    for config in (FOOTHOLDS, load_config(StairsPlanConfig, REFERENCE_PLAN)):
        planned = SinusoidalGait(gait, robot, heights=StairsPlan.from_config(gait, SimConfig(),
                                                                             config))
        np.testing.assert_array_equal(planned.joint_reference(t), plain.joint_reference(t))


def test_a_rising_swing_is_at_its_new_height_early_and_lifted_extra():
    gait = load_config(GaitConfig, GAIT_STAIRS)
    plan = StairsPlan.from_config(gait, STAIRS, FOOTHOLDS)
    single = (1 - gait.double_support_ratio) * plan.half
    rises = [i for i in range(2, 60) if plan.foothold_height(i * plan.half)
             > plan.foothold_height((i - 2) * plan.half)]
    assert rises
    i = rises[0]
    start = i * plan.half - single  # the swing of touchdown i starts here
    side = i % 2  # 0 left, 1 right
    before = float(plan.foothold_height((i - 2) * plan.half))
    after = float(plan.foothold_height(i * plan.half))
    halfway = plan.foot_heights(start + 0.5 * single)[side][0]
    # rise_fraction 0.5: the new height is reached half-way, plus the whole extra lift there
    assert halfway == pytest.approx(after + FOOTHOLDS.edge_lift)
    at_80 = plan.foot_heights(start + 0.8 * single)[side][0]
    assert at_80 == pytest.approx(after + FOOTHOLDS.edge_lift * (1 - 0.6**4))
    assert plan.foot_heights(i * plan.half)[side][0] == pytest.approx(after)
    assert after - before == pytest.approx(STAIRS.stairs.rise)


def test_trunk_share_sets_the_trunk_plan_between_the_feet():
    gait = GaitConfig()
    t = np.linspace(0.0, 12.0, 1201)
    for share in (0.0, 0.5, 1.0):
        plan = StairsPlan(gait, STAIRS, StairsPlanConfig(trunk_share=share))
        left, right = plan.foot_heights(t)
        d_left, _ = plan.ankle_offsets(t)
        trunk = left - d_left
        expected = np.minimum(left, right) + share * np.abs(left - right)
        np.testing.assert_allclose(trunk, expected)


def test_bad_settings_are_refused():
    with pytest.raises(ConfigError, match="rise_fraction"):
        StairsPlanConfig(rise_fraction=0.0)
    with pytest.raises(ConfigError, match="trunk_share"):
        StairsPlanConfig(trunk_share=1.5)
    with pytest.raises(ConfigError, match="edge_lift"):
        StairsPlanConfig(edge_lift=-0.01)
    with pytest.raises(ValueError, match="sole"):
        StairsPlan(GaitConfig(), STAIRS, StairsPlanConfig(footholds=True))
    assert math.isfinite(StairsPlan(GaitConfig(), STAIRS, StairsPlanConfig(footholds=True),
                                    sole=(-0.07, 0.03)).shift(10))


def test_the_probe_simulates_what_evaluate_does():
    """The probe steps the same diagram 5 ms at a time (evaluate: 20 ms), so its fall is the
    same fall, found up to one control period earlier; and on the 15 mm flight the default
    gait's feet land straddling riser 1 (the diagnosis), which the terrain's heights confirm."""
    import dataclasses

    from drake_ferl.config import EnvConfig, Scenario
    from drake_ferl.config_io import with_overrides
    from drake_ferl.evaluate import evaluate_episodes
    from drake_ferl.stairs_probe import probe_episode

    base = Scenario()
    scenario = dataclasses.replace(base, sim=STAIRS,
                                   control=with_overrides(base.control, weight=0.0))
    probed = probe_episode(scenario, 7000, 6.0)
    evaluated = evaluate_episodes(scenario, EnvConfig(task="stairs", episode_seconds=6.0),
                                  episodes=1, seed=7000)["episodes"][0]
    assert evaluated["fell"] and probed["fall"] is not None
    assert evaluated["survival_time"] - 0.02 < probed["fall"]["time"] <= evaluated["survival_time"]
    touchdowns = [td for f in probed["feet"].values() for td in f["touchdowns"]]
    straddling = [td for td in touchdowns if td["straddles"]]
    assert straddling
    for td in straddling:
        assert ground_height(td["heel_x"], STAIRS) != ground_height(td["toe_x"], STAIRS)


def test_the_cadence_lands_n_touchdowns_per_tread_and_the_trunk_crouches_on_the_flight():
    gait = load_config(GaitConfig, GAIT_STAIRS)
    config = load_config(StairsPlanConfig, REFERENCE_PLAN)
    plan = StairsPlan.from_config(gait, STAIRS, config)
    heights = plan.foothold_height(np.arange(1, 60) * plan.half)
    for k in range(1, STAIRS.stairs.count):  # each inner tread holds exactly per_tread touchdowns
        assert np.sum(np.isclose(heights, k * STAIRS.stairs.rise)) == config.per_tread
    # the crouch: none before the flight starts, all of it one period later, none on flat ground
    start = plan.flight_start
    assert plan.crouch(start - 0.1)[0] == 0.0
    assert plan.crouch(start + gait.period)[0] == pytest.approx(config.flight_crouch)
    flat = StairsPlan.from_config(gait, SimConfig(), config)
    assert not np.isfinite(flat.flight_start) and flat.crouch(20.0)[0] == 0.0


def test_the_trunk_spline_passes_through_the_same_knots_and_keeps_moving(robot):
    """With trunk_spline the trunk's shift meets the smoothstep version at every knot (midway
    at each touchdown, ``transfer`` of the way over the stance foot after the double
    support), is C1, and at a long step's touchdown still moves (the smoothstep stops); feet
    still land where their own shifts say."""
    gait = load_config(GaitConfig, "drake_ferl/configs/stairs_reference_gait.yaml")
    config = load_config(StairsPlanConfig, REFERENCE_PLAN)
    spline = StairsPlan.from_config(gait, STAIRS, config)
    steps = StairsPlan.from_config(gait, STAIRS, dataclasses.replace(config, trunk_spline=False))
    double = gait.double_support_ratio * spline.half
    knots = np.concatenate([np.arange(1, 40) * spline.half, np.arange(1, 40) * spline.half
                            + double])
    np.testing.assert_allclose(spline.trunk_shift(knots), steps.trunk_shift(knots), atol=1e-12)
    def largest_velocity_change(samples: int) -> float:
        t = np.linspace(0.5, 20.0, samples)
        return float(np.abs(np.diff(np.diff(spline.trunk_shift(t)) / np.diff(t))).max())

    # C1: the largest change of velocity between samples halves with the step (a jump would not)
    assert largest_velocity_change(78001) / largest_velocity_change(39001) < 0.6
    big = [i for i in range(2, 40) if spline.shift(i) - spline.shift(i - 1) > 0.05]
    assert big
    for i in big:
        h = 1e-4
        moving = (spline.trunk_shift(i * spline.half + h) - spline.trunk_shift(i * spline.half - h))
        stopped = (steps.trunk_shift(i * spline.half + h) - steps.trunk_shift(i * spline.half - h))
        assert abs(moving[0]) > 10 * abs(stopped[0])
    ref = SinusoidalGait(gait, robot, heights=spline)
    for i in range(4, 30):
        t_i = i * spline.half
        foot = getattr(ref.foot_paths(t_i), "left" if i % 2 == 0 else "right")[0]
        world = spline.trunk_x(t_i) + spline.trunk_shift(t_i)[0] + foot[0]
        assert float(world) == pytest.approx(
            float(spline.natural_ankle_x(t_i) + spline.shift(i)), abs=1e-9)
