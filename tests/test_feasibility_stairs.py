"""The feasibility pass on the stairs: its sole positions against Drake's FK of the SDF, its
ground forces against Newton's law with Drake's mass, its verdicts on what we know the gaits
do, and the command line's refusals."""

from __future__ import annotations

import numpy as np
import pytest

from drake_ferl import feasibility
from drake_ferl.config import GaitConfig, SimConfig, StairsConfig, StairsPlanConfig
from drake_ferl.config_io import load_config
from drake_ferl.feasibility_stairs import check_stairs, flight_motion, flight_torques
from drake_ferl.robot import SIDES
from drake_ferl.whole_body import whole_body_model

STAIRS = SimConfig(terrain="stairs", stairs=StairsConfig(rise=0.015))
GAIT_STAIRS = load_config(GaitConfig, "drake_ferl/configs/gait_stairs.yaml")
FOOTHOLDS = StairsPlanConfig(enabled=True, speed_ratio=0.92, x_offset=-0.03, footholds=True,
                             edge_margin=0.02, rise_fraction=0.5, edge_lift=0.008)


@pytest.fixture(scope="module")
def model():
    return whole_body_model()


@pytest.fixture(scope="module")
def motion(robot):
    return flight_motion(GAIT_STAIRS, FOOTHOLDS, STAIRS, robot)


def test_sole_positions_match_drakes_kinematics_of_the_sdf(motion, model):
    """Drake poses the plant (level trunk at p_WT, joints q) and gives the contact spheres'
    lowest points; the motion's sole outline must hold them (x within the sphere radius, the
    same lowest z)."""
    r = model.sole_radius
    for i in np.linspace(10, len(motion.time) - 10, 12).astype(int):
        model.set_state(motion.p_WT[i], motion.q[i])
        for k, side in enumerate(SIDES):
            points, _ = model.sole_points_world(side)
            assert points[:, 0].min() - r == pytest.approx(motion.sole_lo[i, k], abs=1e-9)
            assert points[:, 0].max() + r == pytest.approx(motion.sole_hi[i, k], abs=1e-9)
            assert points[:, 2].min() == pytest.approx(motion.sole_z[i, k], abs=1e-9)


def test_ground_forces_obey_newton_for_drakes_centre_of_mass(motion, model):
    """Sum of the ground's vertical forces = m (g + a_z) of the robot's centre of mass (Newton),
    with the mass and the CoM from Drake and a_z its second difference along the motion: over
    a stretch of the flight where one foot is a riser higher."""
    from drake_ferl.gait_posing import contact_wrenches, evaluate_poses

    torque, window = flight_torques(motion, model)
    assert window.sum() > 100 and np.isfinite(torque[window]).all()
    start = int(np.flatnonzero(window)[0])
    sl = slice(start, start + 300)
    dt = motion.time[1] - motion.time[0]
    q = motion.q
    qdot = np.gradient(q, dt, axis=0)
    qddot = np.gradient(qdot, dt, axis=0)
    v = np.gradient(motion.p_WT, dt, axis=0)
    a = np.gradient(v, dt, axis=0)
    posed = evaluate_poses(model, motion.p_WT[sl], v[sl], a[sl], q[sl], qdot[sl], qddot[sl])
    wrench, _ = contact_wrenches(posed.tau_id, posed.jacobian, motion.stance[sl], model)
    a_com = np.gradient(np.gradient(posed.com[:, 2], dt), dt)
    newton = model.mass * (-model.gravity[2] + a_com)
    np.testing.assert_allclose(wrench[5:-5, :, 5].sum(axis=1), newton[5:-5], rtol=0.02)


def test_the_papers_level_feet_fail_at_the_first_riser(model):
    checks = check_stairs(GaitConfig(), StairsPlanConfig(), STAIRS, model)
    assert checks["stairs_reach"].feasible
    clear = checks["edge_clearance"]
    # level feet: the sole that crosses riser 1 is below its top (a stub), by up to the rise
    assert not clear.feasible and clear.extra["lowest_clearance_mm"] < 0
    assert not checks["footholds"].feasible and checks["footholds"].extra["straddling"] > 0


def test_the_foothold_plan_puts_every_sole_on_a_tread(model, motion):
    checks = check_stairs(GAIT_STAIRS, FOOTHOLDS, STAIRS, model)
    assert checks["footholds"].feasible and checks["footholds"].extra["straddling"] == 0
    assert checks["footholds"].worst_margin > 0
    assert checks["stairs_effort"].evaluated


def test_the_flights_joint_rates_are_the_flat_cycles_on_level_feet(model, robot):
    """Without the stairs plan the feet never leave the flat gait's paths, so the flight's
    peak rates after the start-up ramp are the flat cycle's (``joint_rates``), sampled apart."""
    from drake_ferl.feasibility import check_gait
    from drake_ferl.feasibility_stairs import StairsJointRates

    gait = GaitConfig()
    flat = check_gait(gait, robot, 400, model=model).checks["joint_rates"]
    flight = StairsJointRates().run(flight_motion(gait, StairsPlanConfig(), STAIRS, robot), robot)
    assert flight.extra["peak"] == pytest.approx(flat.extra["peak"], rel=0.01)
    assert flight.feasible == flat.feasible


def test_the_stairs_reference_climbs_faster_than_the_servo_can():
    """The shipped stairs reference (the soft-landing plan) passes the flat cycle's rates but
    commands the knees at twice the servo's 7.48 rad/s on the flight: it fails here."""
    from drake_ferl.config_io import with_overrides
    from drake_ferl.feasibility_stairs import StairsJointRates
    from drake_ferl.robot import load_robot

    robot = load_robot()
    gait = load_config(GaitConfig, "drake_ferl/configs/stairs_reference_gait.yaml")
    plan = with_overrides(load_config(StairsPlanConfig, "drake_ferl/configs/stairs_soft_plan.yaml"),
                          enabled=True)
    check = StairsJointRates().run(flight_motion(gait, plan, SimConfig(terrain="stairs"), robot),
                                   robot)
    assert not check.feasible and check.extra["peak"] > 2 * 7.48 * 0.95
    assert "knee" in check.extra["worst_joint"]


def test_command_line_refuses_stairs_options_without_the_stairs(capsys):
    assert feasibility.main(["--rise", "0.01", "--walk-seconds", "0"]) == 2
    assert "--task stairs" in capsys.readouterr().err
    assert feasibility.main(["--task", "stairs", "--rise", "-0.01", "--walk-seconds", "0"]) == 2
    assert "rise" in capsys.readouterr().err
    assert feasibility.main(["--task", "stairs", "--clearance", "-1", "--walk-seconds", "0"]) == 2
