"""The ZMP trunk plan (gait.trunk_plan: zmp): its ZMP against Drake's centre of mass of the
posed robot, the stance feet, the repetition, and where it refuses."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from helpers import EXACT_CYCLE_GAIT

from drake_ferl.config import GaitConfig, SimConfig, StairsPlanConfig
from drake_ferl.config_io import ConfigError, load_config
from drake_ferl.gait import SinusoidalGait
from drake_ferl.gait_posing import stance_soles, trunk_positions
from drake_ferl.whole_body import whole_body_model
from drake_ferl.zmp_plan import left_support_share


@pytest.fixture(scope="module")
def zmp_gait(robot):
    return SinusoidalGait(GaitConfig(trunk_plan="zmp"), robot)


def test_left_support_share_by_hand():
    # period 1 s, double support 0.1 s: left touches down at 0, 1, ...; right at 0.5, 1.5, ...
    t = np.array([0.0, 0.05, 0.1, 0.3, 0.5, 0.55, 0.6, 0.9, 1.0, 1.05, 1.2])
    expected = [0.5, 0.75, 1.0, 1.0, 1.0, 0.5, 0.0, 0.0, 0.0, 0.5, 1.0]
    np.testing.assert_allclose(left_support_share(t, 1.0, 0.1), expected, atol=1e-12)


def _zmp_error(gait, plan, robot, dt=0.002) -> np.ndarray:
    """(N, 2) the cart-table ZMP of ``gait`` posed over the plan's repeated cycle (Drake's
    centre of mass of every pose, twice differentiated) less where the plan wants it: on the
    support sole's centre, moved forward by the steady offset that the plan leaves out."""
    t = plan.periodic_from + np.arange(0.0, gait.config.period, dt)
    paths = gait.foot_paths(t)
    p_WT, _ = trunk_positions(paths, stance_soles(paths), robot.legs["left"].sole_drop)
    model = whole_body_model(robot.sdf_path)
    com = []
    for p, q in zip(p_WT, gait.joints_of(paths), strict=True):
        model.set_state(p, q)
        com.append(model.com()[:2])
    com = np.array(com)
    zmp = com - plan.com_height / robot.gravity * np.gradient(
        np.gradient(com, dt, axis=0), dt, axis=0)
    soles = np.stack([p_WT[:, :2] + paths.left[:, :2] + robot.legs["left"].p_F_sole_center[:2],
                      p_WT[:, :2] + paths.right[:, :2] + robot.legs["right"].p_F_sole_center[:2]],
                     axis=1)
    share = left_support_share(t, gait.config.period, gait.config.double_support_time)
    desired = share[:, None] * soles[:, 0] + (1 - share[:, None]) * soles[:, 1]
    desired[:, 0] -= plan.mean_forward_offset
    return (zmp - desired)[5:-5]  # np.gradient's one-sided ends left out


def test_the_planned_zmp_follows_the_support_sole(zmp_gait, robot):
    """Measured on the posed robot, not on the plan's pendulum: the legs' own motion, the
    Fourier series and the pendulum's approximations all show. The paper's sinusoid, judged
    against the same target, misses it three times as far (the check has teeth)."""
    plan = zmp_gait.zmp_plan
    error = np.abs(_zmp_error(zmp_gait, plan, robot))
    sinusoid = np.abs(_zmp_error(SinusoidalGait(GaitConfig(), robot), plan, robot))
    for axis, name in enumerate(("fore-aft", "lateral")):
        assert error[:, axis].mean() < 4e-3, f"{name} ZMP error {1000 * error[:, axis].mean():.1f} mm"
        assert error[:, axis].max() < 20e-3, f"{name} ZMP error {1000 * error[:, axis].max():.1f} mm"
        assert sinusoid[:, axis].mean() > 2.5 * error[:, axis].mean()


def test_the_stance_feet_stay_still_and_the_plan_repeats(zmp_gait, robot):
    c = zmp_gait.config
    # after the start-up ramp (whose growing steps slip with or without the plan)
    t = np.arange(c.ramp_time, zmp_gait.zmp_plan.periodic_from + 4 * c.period, 0.005)
    paths = zmp_gait.foot_paths(t)
    _, slip = trunk_positions(paths, stance_soles(paths), robot.legs["left"].sole_drop)
    assert slip < 1e-6, f"stance feet disagree by {slip} m"
    late = t[t > zmp_gait.periodic_from() + 1e-6]
    np.testing.assert_allclose(zmp_gait.joint_reference(late),
                               zmp_gait.joint_reference(late + 7 * c.period), atol=1e-9)
    assert zmp_gait.zmp_plan.cycle_mismatch < 1e-4  # the pendulum has converged
    # Smooth where the start hands over to the repeated cycle and where the cycle repeats:
    # the trunk's acceleration (what the ZMP feels) changes by < 0.1 m/s^2 over 0.2 ms.
    h = 1e-4
    for edge in (zmp_gait.periodic_from() - c.period, zmp_gait.periodic_from(),
                 zmp_gait.periodic_from() + c.period):
        shift = zmp_gait.zmp_plan.trunk_shift(edge + h * np.arange(-2, 3))
        acceleration = np.diff(shift, 2, axis=0) / h**2
        assert np.abs(np.diff(acceleration, axis=0)).max() < 0.1, edge


def test_the_feasibility_pass_accepts_the_default_gait_with_the_zmp_plan(robot):
    from drake_ferl.feasibility import check_gait

    report = check_gait(GaitConfig(trunk_plan="zmp"))
    assert report.feasible, report.failed
    assert report.checks["balance"].worst_margin > 2.0  # mm inside the sole


def test_bad_trunk_plans_are_refused(robot):
    with pytest.raises(ConfigError, match="trunk_plan 'zig'"):
        GaitConfig(trunk_plan="zig")
    from drake_ferl.stairs_plan import StairsPlan

    sim = SimConfig(terrain="stairs")
    plan = StairsPlan(GaitConfig(), sim, StairsPlanConfig(enabled=True))
    with pytest.raises(ConfigError, match="flat ground only"):
        SinusoidalGait(dataclasses.replace(GaitConfig(), trunk_plan="zmp"), robot, heights=plan)


def test_a_zmp_bias_is_periodic_and_linear_between_its_samples_by_hand():
    from drake_ferl.zmp_plan import ZmpBias

    bias = ZmpBias(2.0, np.array([0.0, 0.5]), np.array([[0.0, 0.0], [1.0, -2.0]]))
    t = np.array([0.0, 0.5, 1.0, 1.5, 2.0, -0.5, 4.5])  # phases 0, .25, .5, .75, 0, .75, .25
    expected = [[0, 0], [0.5, -1], [1, -2], [0.5, -1], [0, 0], [0.5, -1], [0.5, -1]]
    np.testing.assert_allclose(bias.at(t), expected, atol=1e-12)


# The fastest feasible joint-swing gait of the speed search (0.21 m/s nominal), which the
# point-mass plan balances with 0.4 mm to spare.
FAST_ZMP_GAIT = (Path(__file__).resolve().parents[1] / "analysis" / "gait_walk_0.3" / "joint_swing"
                 / "best.yaml")


def test_multibody_corrections_move_the_whole_body_zmp_further_into_the_sole(robot):
    """Judged by the feasibility pass's own inverse dynamics of the posed robot, which the
    plan's pendulum does not see: the corrected plan balances with millimetres more margin
    (measured: 0.4 mm, then 7.5 mm after one correction and 8.4 mm after two, at 200
    samples); a correction of the wrong sign would lose margin instead."""
    from drake_ferl.feasibility import check_gait

    def margin(corrections: int) -> float:
        gait = dataclasses.replace(load_config(GaitConfig, FAST_ZMP_GAIT),
                                   zmp_corrections=corrections)
        return check_gait(gait, robot, 200).checks["balance"].worst_margin

    plain, corrected = margin(0), margin(2)
    assert corrected > plain + 5.0, (plain, corrected)


def test_zmp_corrections_need_a_zmp_plan_and_a_count():
    with pytest.raises(ConfigError, match="zmp_corrections \\(2\\).*trunk_plan zmp"):
        GaitConfig(zmp_corrections=2)
    with pytest.raises(ConfigError, match="zmp_corrections must be >= 0, got -1"):
        GaitConfig(trunk_plan="zmp", zmp_corrections=-1)


def test_the_periodic_cart_table_solve_by_hand():
    """One harmonic by hand (the periodic second difference of cos(2 pi k i / N) is the cosine
    times -(2 sin(pi k / N) / h)^2), and a random right-hand side against a dense solve of the
    circulant system, with the nominal centre of mass's acceleration on the right."""
    from drake_ferl.zmp_plan import periodic_cart_table_offset

    n, step, zg, k = 64, 0.01, 0.02, 3
    i = np.arange(n)
    wave = np.cos(2 * np.pi * k * i / n)
    rhs = np.stack([0.01 * wave, -0.02 * wave], axis=-1)
    offset = periodic_cart_table_offset(step, rhs, np.zeros((n, 2)), np.zeros((n, 2)), zg)
    np.testing.assert_allclose(offset, rhs / (1 + zg * (2 * np.sin(np.pi * k / n) / step) ** 2),
                               atol=1e-12)
    rng = np.random.default_rng(0)
    zmp, com, acc = rng.normal(size=(3, n, 2))
    second = (np.roll(np.eye(n), 1, axis=1) - 2 * np.eye(n) + np.roll(np.eye(n), -1, axis=1))
    dense = np.linalg.solve(np.eye(n) - zg * second / step**2, zmp - com + zg * acc)
    np.testing.assert_allclose(periodic_cart_table_offset(step, zmp, com, acc, zg), dense,
                               atol=1e-10)


def test_the_exact_cycle_balances_a_gait_without_double_support(robot):
    """The feasibility pass's whole-body ZMP, which neither plan's pendulum sees: with ten
    harmonics the desired ZMP's jump from sole to sole is smeared, and the ZMP leaves the sole
    before each touchdown (measured: -24 mm, 15 of 200 samples outside); the exact cycle keeps
    it inside (+7.5 mm) and every nominal check passes."""
    from drake_ferl.feasibility import check_gait

    exact = load_config(GaitConfig, EXACT_CYCLE_GAIT)
    assert exact.zmp_cycle == "exact" and exact.double_support_ratio == 0
    report = check_gait(exact, robot, 200)
    assert report.feasible, report.failed
    assert report.checks["balance"].worst_margin > 3.0
    smooth = check_gait(dataclasses.replace(exact, zmp_cycle="harmonics"), robot, 200)
    assert smooth.checks["balance"].worst_margin < -10.0


def test_the_exact_cycle_repeats_and_steps_its_acceleration_only_at_touchdown(robot):
    """Periodic in the gait's period; the trunk's acceleration steps at each touchdown and is
    smooth between. Over 0.4 ms (the spline's knots are 0.5 ms apart) it changes by 1.07 m/s^2
    at the touchdown, 0.002 a quarter period later; the ten harmonics change by 0.02 there."""
    gait = SinusoidalGait(load_config(GaitConfig, EXACT_CYCLE_GAIT), robot)
    plan, period = gait.zmp_plan, gait.config.period
    t = plan.periodic_from + np.linspace(0.0, period, 50, endpoint=False)
    np.testing.assert_allclose(plan.trunk_shift(t), plan.trunk_shift(t + 3 * period), atol=1e-9)
    h = 1e-4

    def acceleration_change(at: float) -> float:
        shift = plan.trunk_shift(at + h * np.arange(-2, 3))
        return float(np.abs(np.diff(np.diff(shift, 2, axis=0) / h**2, axis=0)).max())

    touchdown = plan.periodic_from + 0.5 * period  # the right foot's
    assert acceleration_change(touchdown) > 0.5
    assert acceleration_change(touchdown + 0.25 * period) < 0.1


def test_bad_zmp_cycles_are_refused():
    with pytest.raises(ConfigError, match="unknown gait.zmp_cycle 'fourier'"):
        GaitConfig(trunk_plan="zmp", zmp_cycle="fourier")
    with pytest.raises(ConfigError, match="zmp_cycle 'exact' shapes a ZMP plan"):
        GaitConfig(zmp_cycle="exact")


def test_planning_does_not_warn_of_the_unused_tail(robot, caplog):
    """ZmpPlanner warns once per plan that the desired ZMP does not end at rest; the plan's
    tail cycles are never used, so that warning is filtered out, and nothing else is."""
    import logging

    with caplog.at_level(logging.WARNING, logger="drake"):
        # this gait's plan ends mid-stride, where ZmpPlanner warns (checked without the filter)
        plan = SinusoidalGait(dataclasses.replace(load_config(GaitConfig, EXACT_CYCLE_GAIT),
                                                  zmp_corrections=0), robot).zmp_plan
        logging.getLogger("drake").warning("another warning")
    messages = [r.getMessage() for r in caplog.records]
    assert not any("stationary condition" in m for m in messages)
    assert "another warning" in messages and plan.period > 0
