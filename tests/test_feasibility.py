"""The feasibility pass: it catches what it claims to catch, against independent truths.

Independent truths used here: a static pose's ZMP is its CoM's ground projection and its
normal forces add up to m g; the multibody ZMP equals the one from the rate of change of
Drake's centroidal momentum; Drake's forward dynamics, driven by the torques and ground
wrenches the check found, reproduces the posed accelerations; the reach margin agrees with
the IK's own refusals.
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from helpers import EXACT_CYCLE

from drake_ferl import feasibility
from drake_ferl.config import GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.feasibility import check_gait
from drake_ferl.feasibility_checks import CHECKS
from drake_ferl.gait import SinusoidalGait
from drake_ferl.gait_posing import reach_margin
from drake_ferl.kinematics import leg_fk, leg_ik
from drake_ferl.robot import SIDES
from drake_ferl.whole_body import solve_contact_wrenches, whole_body_model
from drake_ferl.zmp import cart_table_zmp, center_of_pressure, convex_hull, signed_distance

FAST_GAIT = "drake_ferl/configs/gait_fast.yaml"
HAND_GAIT = "drake_ferl/configs/gait_hand.yaml"  # the hand-set gait, the defaults before session 3
HAND = load_config(GaitConfig, HAND_GAIT)
# The hand-set gait slowed down, with its sway peaking in the middle of each single support: it
# passes every nominal check (measured margins: balance 6.6 mm, joint rates 1.9 rad/s, torque
# 0.91 N m) but falls when played alone (at 5 s).
SLOW = {**dataclasses.asdict(HAND), "period": 1.6, "sway_phase": math.pi / 4,
        "sway_amplitude": 0.035, "step_height": 0.02}


@pytest.fixture(scope="module")
def model():
    return whole_body_model()


@pytest.fixture(scope="module")
def default_report(model):
    return check_gait(GaitConfig(), model=model)


@pytest.fixture(scope="module")
def hand_report(model):
    return check_gait(HAND, model=model)


@pytest.fixture(scope="module")
def slow_report(model):
    return check_gait(GaitConfig(**SLOW), model=model)


def _outside_switches(stance: np.ndarray, width: int = 3) -> np.ndarray:
    """Samples at least ``width`` samples away from a lift-off or touchdown (where the
    reference's accelerations jump and two finite-difference stencils disagree)."""
    near = np.zeros(len(stance), dtype=bool)
    for shift in range(-width, width + 1):
        near |= np.any(np.roll(stance, shift, axis=0) != stance, axis=1)
    return ~near


# --- verdicts on known gaits -----------------------------------------------------------------

def test_the_default_gait_passes_every_nominal_check(default_report):
    """The issue's requirement: the default reference is feasible, with margin to spare on
    every check (measured: reach 21.6 mm, limits 0.49 rad, rates 0.58 rad/s, balance 2.5 mm,
    torque 0.91 N m, normal force 6.9 N)."""
    assert default_report.feasible, default_report.summary()
    for check in default_report.checks.values():
        assert check.evaluated and check.worst_margin > 0, check
    assert default_report.checks["balance"].worst_margin > 1.0  # mm
    assert default_report.checks["joint_rates"].extra["peak"] < 7.48


def test_hand_set_gait_verdicts(hand_report):
    """The hand-set gait passes reach, joint limits, torque and contact, and fails two
    checks for reasons that hold for any model of this reference: the swing knee's reference
    rate is about twice the servo's no-load speed, and the sway (peak at the end of double
    support) brings the trunk back to the mid-plane while on one foot, so the ZMP leaves the
    stance sole toward the swing foot at the end of each single support."""
    default_report = hand_report
    checks = default_report.checks
    for name in ("reach", "kinematics", "effort", "contact"):
        assert checks[name].feasible, checks[name]
    rates = checks["joint_rates"]
    assert not rates.feasible and "knee_pitch" in rates.where
    assert rates.extra["peak"] == pytest.approx(14.57, abs=0.05)
    balance = checks["balance"]
    assert not balance.feasible and "single support" in balance.where
    assert -30 < balance.worst_margin < -15  # mm
    assert balance.worst_phase == pytest.approx(0.5, abs=0.01) or balance.worst_phase > 0.98
    assert not default_report.feasible
    assert default_report.failed == ["joint_rates", "balance"]


def test_a_slow_gait_with_centred_sway_passes_every_check(slow_report):
    assert slow_report.feasible, slow_report.summary()
    for check in slow_report.checks.values():
        assert check.evaluated and check.worst_margin > 0, check


def test_fast_gait_is_reported_in_full(model):
    """gait_fast.yaml (it walks alone in the simulator) is evaluated on every check; its
    torques come closer to the servo limit than the hand-set gait's."""
    report = check_gait(load_config(GaitConfig, FAST_GAIT), model=model)
    print(report.summary())
    assert all(c.evaluated for c in report.checks.values())
    default = check_gait(HAND, model=model)
    assert report.checks["effort"].worst_margin < default.checks["effort"].worst_margin
    assert report.checks["joint_rates"].extra["peak"] > default.checks["joint_rates"].extra["peak"]


def test_a_step_longer_than_the_legs_is_caught_not_raised(model, robot):
    config = GaitConfig(step_length=0.12)
    with pytest.raises(ValueError):  # the gait itself refuses it (ConfigError is a ValueError)
        SinusoidalGait(config, robot)
    report = check_gait(config, model=model)
    reach = report.checks["reach"]
    assert not reach.feasible and reach.worst_margin < 0
    assert reach.extra["unreachable_samples"] > 0
    assert not report.checks["kinematics"].feasible
    for name in ("joint_rates", "balance", "effort", "contact"):
        assert not report.checks[name].evaluated and not report.checks[name].feasible
    assert not report.feasible


def test_a_too_short_period_exceeds_the_servo_rates_and_torques(model):
    report = check_gait(dataclasses.replace(HAND, period=0.4), model=model)
    assert report.checks["reach"].feasible and report.checks["kinematics"].feasible
    assert not report.checks["joint_rates"].feasible
    effort = report.checks["effort"]
    assert not effort.feasible and effort.extra["peak"] > 1.373


def test_a_too_large_sway_puts_the_zmp_outside_the_outer_edge(model):
    report = check_gait(GaitConfig(**{**SLOW, "sway_amplitude": 0.08}), model=model)
    balance = report.checks["balance"]
    assert report.checks["reach"].feasible and report.checks["kinematics"].feasible
    assert not balance.feasible and "single support" in balance.where
    tr = report.trace
    i = int(np.nanargmin(tr.balance_margin))
    (k,) = np.flatnonzero(tr.stance[i])
    sole_y = tr.sole_points[i, k, :, 1]
    outer = sole_y.max() if SIDES[k] == "left" else sole_y.min()
    assert abs(tr.zmp[i, 1]) > abs(outer)  # beyond the stance sole's outer side


def test_no_sway_leaves_the_zmp_between_the_feet(model):
    report = check_gait(GaitConfig(**{**SLOW, "sway_amplitude": 0.0}), model=model)
    balance = report.checks["balance"]
    assert not balance.feasible
    i = int(np.nanargmin(report.trace.balance_margin))
    assert abs(report.trace.zmp[i, 1]) < 0.01  # near the mid-plane, inside of both soles


def test_standing_still_passes(model):
    report = check_gait(GaitConfig(step_length=0.0, step_height=0.0, sway_amplitude=0.0), model=model)
    assert report.feasible
    assert report.trace.stance.all()


def test_no_double_support_and_odd_sample_counts_do_not_break_the_posing(model):
    for samples in (400, 401):
        report = check_gait(GaitConfig(double_support_ratio=0.0), model=model, samples=samples)
        assert all(c.evaluated for c in report.checks.values())
        assert report.trace.stance.any(axis=1).all()


# --- independent truths ----------------------------------------------------------------------

def _static_pose(model, robot) -> None:
    """The gait's first posture (feet side by side, both down), at rest, trunk level."""
    q = SinusoidalGait(GaitConfig(), robot).joint_reference(0.0)
    leg = robot.legs["left"]
    p_T_ankle, _ = leg_fk(q[robot.leg_slice("left")], leg)
    model.set_state(np.array([0.0, 0.0, leg.sole_drop - p_T_ankle[2]]), q)


def test_static_double_support_zmp_is_the_com_projection_and_forces_carry_the_weight(model, robot):
    _static_pose(model, robot)
    vdot = np.zeros(model.num_velocities)
    tau = model.inverse_dynamics(vdot)
    jac = np.stack([model.sole_jacobian(s) for s in SIDES])[None]
    F, u = solve_contact_wrenches(tau[None], jac, model.v_base, model.v_joints)
    centers = np.array([model.sole_points_world(s)[1] for s in SIDES])
    assert np.allclose(centers[:, 2], 0.0, atol=1e-12)  # both soles on the ground
    zmp, normal = center_of_pressure(centers, F[0])
    assert model.mass == pytest.approx(1.460, abs=5e-4)
    assert model.mass == pytest.approx(robot.total_mass, rel=1e-12)
    assert normal == pytest.approx(model.mass * 9.81, rel=1e-9)
    assert np.allclose(F[0, :, 3:5].sum(axis=0), 0.0, atol=1e-9)  # no net horizontal force
    assert np.allclose(zmp, model.com()[:2], atol=1e-9)
    assert (F[0, :, 5] > 0).all()
    assert np.abs(u).max() < robot.effort_limit.min()
    # Cart-table at rest: the same point.
    assert np.allclose(cart_table_zmp(model.com(), np.zeros(3)), model.com()[:2])


def test_static_single_support_torques_hold_the_weight(model, robot):
    """On one foot at rest the stance ankle-roll torque is the weight times the lateral
    distance of the CoM from that joint's axis (the whole robot above the foot-roll joint
    but the foot itself, which rests on the ground)."""
    _static_pose(model, robot)
    tau = model.inverse_dynamics(np.zeros(model.num_velocities))
    jac = model.sole_jacobian("left")[None, None]
    F, u = solve_contact_wrenches(tau[None], jac, model.v_base, model.v_joints)
    assert F[0, 0, 5] == pytest.approx(model.mass * 9.81, rel=1e-9)
    plant, context = model.plant, model.context
    foot = plant.GetBodyByName(model.soles["left"].body_name, model.model)
    joint = plant.GetJointByName("left_foot_roll", model.model)
    p_W_axis = plant.CalcPointsPositions(context, joint.frame_on_child(), np.zeros((3, 1)),
                                         plant.world_frame())[:, 0]
    bodies = [plant.get_body(b) for b in plant.GetBodyIndices(model.model) if b != foot.index()]
    m_above = sum(b.get_mass(context) for b in bodies)
    p_com_above = sum(b.get_mass(context) * plant.EvalBodyPoseInWorld(context, b).multiply(
        b.CalcCenterOfMassInBodyFrame(context)) for b in bodies) / m_above
    # Torque the foot-roll joint must exert on the foot side about +x: the weight above acts
    # at p_com_above; the reaction moment is (p_com - p_axis) x (-m g z) in x.
    expected = -(p_com_above[1] - p_W_axis[1]) * m_above * 9.81
    j = robot.joint_names.index("left_foot_roll")
    assert abs(expected) > 0.05  # the CoM is well inside of the left ankle axis
    assert u[0, j] == pytest.approx(expected, rel=1e-6)


def test_multibody_zmp_matches_the_rate_of_change_of_centroidal_momentum(model):
    """Newton-Euler on the whole robot: ground wrench = d/dt(momentum) - gravity. The
    centroidal momentum comes from Drake (CalcSpatialMomentumInWorldAboutPoint at the CoM)
    and is differentiated over the same grid; away from lift-off and touchdown the two ZMPs
    agree to a small fraction of a millimetre."""
    report = check_gait(GaitConfig(), model=model)
    tr, n, dt = report.trace, report.samples, report.config.period / report.samples
    L, P = np.zeros((n, 3)), np.zeros((n, 3))
    for i in range(n):
        model.set_state(tr.p_WT[i], tr.q[i], tr.v[i, model.v_base[3:]], tr.v[i, model.v_joints])
        h = model.plant.CalcSpatialMomentumInWorldAboutPoint(model.context, [model.model], tr.com[i])
        L[i], P[i] = h.rotational(), h.translational()
    L_dot = (np.roll(L, -1, axis=0) - np.roll(L, 1, axis=0)) / (2 * dt)
    P_dot = (np.roll(P, -1, axis=0) - np.roll(P, 1, axis=0)) / (2 * dt)
    g = model.mass * model.gravity
    M_O = L_dot + np.cross(tr.com, P_dot) - np.cross(tr.com, g)
    F = P_dot - g
    zmp = np.stack([-M_O[:, 1] / F[:, 2], M_O[:, 0] / F[:, 2]], axis=1)
    away = _outside_switches(tr.stance)
    assert np.abs(zmp - tr.zmp)[away].max() < 1e-4  # m
    assert np.abs(F[:, 2] - tr.normal_force.sum(axis=1))[away].max() < 0.01  # N


def test_forward_dynamics_reproduces_the_motion_from_the_torques_and_wrenches(model):
    """Drake's forward dynamics (articulated bodies, gravity as a force element), driven by
    the joint torques and the ground wrenches the check solved for, gives back the posed
    accelerations: the sign conventions and the gravity term are right."""
    from pydrake.multibody.math import SpatialForce
    from pydrake.multibody.plant import ExternallyAppliedSpatialForce, MultibodyPlant

    from drake_ferl.robot import add_robot

    report = check_gait(GaitConfig(), model=model)
    tr = report.trace
    plant = MultibodyPlant(time_step=0.0)
    instance = add_robot(plant, model.robot.sdf_path)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    for i in (5, 120, 200, 330):  # double support, left single, double, right single
        model.set_state(tr.p_WT[i], tr.q[i])
        plant.SetPositions(context, model.plant.GetPositions(model.context))
        plant.SetVelocities(context, tr.v[i])
        plant.get_actuation_input_port().FixValue(context, tr.torque[i])
        forces = []
        for k, side in enumerate(SIDES):
            applied = ExternallyAppliedSpatialForce()
            applied.body_index = plant.GetBodyByName(model.soles[side].body_name, instance).index()
            applied.p_BoBq_B = model.soles[side].p_F_center
            applied.F_Bq_W = SpatialForce(tr.wrench[i, k, :3], tr.wrench[i, k, 3:])
            forces.append(applied)
        plant.get_applied_spatial_force_input_port().FixValue(context, forces)
        vdot = plant.EvalTimeDerivatives(context).CopyToVector()[plant.num_positions():]
        assert np.allclose(vdot, tr.vdot[i], atol=1e-8 * max(1.0, np.abs(tr.vdot[i]).max())), i


def test_posed_stance_soles_stay_flat_and_still_while_the_trunk_advances(default_report, robot):
    tr, c = default_report.trace, default_report.config
    for k in range(2):
        on = tr.stance[:, k]
        assert np.abs(tr.sole_points[on, k, :, 2]).max() < 1e-12
        still = on[1:] & on[:-1]
        moved = np.abs(np.diff(tr.sole_points[:, k], axis=0))[still].max()
        assert moved < 1e-12
    assert default_report.checks["balance"].extra["stance_slip_mm"] < 1e-9
    dt = c.period / default_report.samples
    advance = tr.p_WT[-1, 0] - tr.p_WT[0, 0] + c.nominal_speed * dt
    assert advance == pytest.approx(2 * c.step_length, rel=1e-9)
    # Sideways the trunk follows the commanded sway (the stance feet are fixed in the world).
    sway = SinusoidalGait(c, robot).foot_paths(tr.gait_time).sway
    assert np.allclose(tr.p_WT[:, 1] - tr.p_WT[0, 1], sway - sway[0], atol=1e-12)
    assert np.allclose(tr.p_WT[:, 2], tr.p_WT[0, 2], atol=1e-12)  # and keeps its height


def test_reach_margin_agrees_with_the_ik(robot, rng):
    for side in SIDES:
        leg = robot.legs[side]
        targets = leg.p_T_hip + rng.uniform([-0.13, -0.06, -0.25], [0.13, 0.06, -0.02], (2000, 3))
        margin = reach_margin(targets, leg)
        for p, m in zip(targets, margin, strict=True):
            if abs(m) < 1e-9:
                continue
            try:
                leg_ik(p, leg)
                accepted = True
            except ValueError:
                accepted = False
            assert accepted == (m > 0), (p, m)


def test_support_polygon_geometry():
    square = convex_hull(np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5], [0.5, 0.0]]))
    assert len(square) == 4
    assert signed_distance([0.5, 0.5], square) == pytest.approx(0.5)
    assert signed_distance([0.9, 0.5], square) == pytest.approx(0.1)
    assert signed_distance([1.3, 0.5], square) == pytest.approx(-0.3)
    assert signed_distance([2.0, 2.0], square) == pytest.approx(-math.sqrt(2))  # to the corner
    # Two equal vertical point forces: the centre of pressure is midway.
    wrench = np.array([[0, 0, 0, 0, 0, 5.0], [0, 0, 0, 0, 0, 5.0]])
    cop, fz = center_of_pressure(np.array([[0, 0, 0], [0.2, 0.1, 0]]), wrench)
    assert np.allclose(cop, [0.1, 0.05]) and fz == pytest.approx(10.0)


def test_sole_contacts_come_from_the_sdf(model, robot):
    for side in SIDES:
        sole, leg = model.soles[side], robot.legs[side]
        extent = np.ptp(sole.p_F_points[:, :2], axis=0) + 2 * sole.radius
        assert np.allclose(extent, leg.sole_size)  # the 95 x 55 mm outline
        assert np.allclose(sole.p_F_points[:, 2], -leg.sole_drop)
    report = check_gait(GaitConfig(), model=model, support="outline")
    contacts = check_gait(GaitConfig(), model=model, support="contacts")
    # The outline is 3 mm larger on every side; the worst ZMP sits near one edge.
    delta = report.checks["balance"].worst_margin - contacts.checks["balance"].worst_margin
    assert delta == pytest.approx(1e3 * model.sole_radius, abs=0.5)


def test_bad_arguments_raise(model):
    for kwargs in ({"samples": 10}, {"zmp_model": "lipm"}, {"support": "box"}):
        with pytest.raises(ValueError, match=next(iter(kwargs))):
            check_gait(GaitConfig(), model=model, **kwargs)


# --- the command line ------------------------------------------------------------------------

def _write_gait(path, fields: dict) -> str:
    import yaml

    path.write_text(yaml.safe_dump(fields))
    return str(path)


def test_cli_exit_0_json_and_plots_for_a_feasible_gait(tmp_path):
    gait = _write_gait(tmp_path / "slow.yaml", SLOW)
    out = tmp_path / "report.json"
    assert feasibility.main(["--gait", gait, "--json", str(out), "--plots", str(tmp_path / "p"),
                             "--samples", "200", "--walk-seconds", "0"]) == 0
    data = json.loads(out.read_text())
    assert data["feasible"] is True and data["failed"] == []
    assert "walks_alone" not in data  # --walk-seconds 0 skips the simulated check
    for name in CHECKS:
        assert {"feasible", "worst_margin", "worst_time", "worst_phase", "unit"} <= set(data[name])
        assert data[name]["feasible"] is True
    assert data["balance"]["unit"] == "mm"
    assert data["gait"]["period"] == 1.6
    for name in ("zmp.png", "torque.png", "kinematics.png"):
        assert (tmp_path / "p" / name).stat().st_size > 10_000


def test_cli_exit_0_for_the_default_gait_with_the_walk_check(tmp_path, capsys):
    out = tmp_path / "report.json"
    assert feasibility.main(["--json", str(out), "--samples", "200", "--walk-seconds", "6",
                             "--walk-seeds", "2"]) == 0
    assert "overall: FEASIBLE" in capsys.readouterr().out
    data = json.loads(out.read_text())
    assert data["feasible"] is True and data["walks_alone"]["survived"] == 2


def test_cli_exit_1_for_the_hand_set_gait(tmp_path, capsys):
    out = tmp_path / "report.json"
    assert feasibility.main(["--gait", HAND_GAIT, "--json", str(out), "--samples", "200",
                             "--walk-seconds", "0"]) == 1
    text = capsys.readouterr().out
    assert "joint_rates  FAIL" in text and "INFEASIBLE" in text
    data = json.loads(out.read_text())
    assert data["feasible"] is False and data["joint_rates"]["feasible"] is False
    assert isinstance(data["balance"]["worst_time"], float)


def test_cli_exit_1_for_an_unreachable_gait_with_null_margins(tmp_path):
    out = tmp_path / "report.json"
    gait = _write_gait(tmp_path / "long.yaml", {"step_length": 0.12})
    assert feasibility.main(["--gait", gait, "--json", str(out), "--plots", str(tmp_path),
                             "--walk-seconds", "0"]) == 1
    data = json.loads(out.read_text())
    assert data["reach"]["feasible"] is False and data["effort"]["worst_margin"] is None
    assert (tmp_path / "kinematics.png").exists()


@pytest.mark.parametrize(("yaml_text", "message"), [
    ("step_lenght: 0.05\n", "unknown config field step_lenght"),
    ("period: fast\n", "config field period must be a number, got 'fast'"),
    ("period: 0\n", "gait.period must be > 0 s"),
    ("period: [0.8\n", "not valid YAML"),
    # the ZMP trunk plan poses the robot, and cannot out of reach: an error, not a traceback
    ("trunk_plan: zmp\nstep_length: 0.0785\nperiod: 0.523\nstance_height: 0.207\n",
     "out of reach of the left leg"),
])
def test_cli_bad_gait_file_exits_2_naming_the_field(tmp_path, yaml_text, message, capsys):
    gait = tmp_path / "gait.yaml"
    gait.write_text(yaml_text)
    assert feasibility.main(["--gait", str(gait)]) == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize(("argv", "message"), [
    (["--samples", "5"], "--samples must be >= 40, got 5"),
    (["--gait", "/nonexistent/gait.yaml"], "does not exist"),
    (["--sdf", "/nonexistent/robot.sdf"], "robot SDF /nonexistent/robot.sdf does not exist"),
    (["--walk-seconds", "-1"], "--walk-seconds must be >= 0 and --walk-seeds >= 1, got -1.0"),
    (["--walk-seeds", "0"], "--walk-seeds >= 1, got 10.0 and 0"),
])
def test_cli_bad_arguments_exit_2(argv, message, capsys):
    assert feasibility.main(argv) == 2
    assert message in capsys.readouterr().err


def test_a_gait_on_the_edge_of_reach_is_reported_not_raised(model, monkeypatch):
    # every sample reachable, but the rates' finite differences step just outside the reach
    def unreachable_beside_the_samples(self, t):
        raise ValueError("ankle target out of reach")

    monkeypatch.setattr(SinusoidalGait, "reference_and_rates", unreachable_beside_the_samples)
    report = check_gait(GaitConfig(), model=model)
    assert not report.feasible and not report.checks["reach"].feasible
    assert not report.checks["balance"].evaluated and "edge of reach" in report.checks["balance"].where


# --- walks_alone: the reference played alone in the simulator ---------------------------------

def test_walk_check_passes_a_gait_that_walks_and_fails_one_that_falls():
    """Ground truth from the simulator itself: the hand-set gait walks alone (10/10 over 25 s,
    gait_hand.yaml's comment), and the same gait with a 35 mm sway rocks over within 2 s."""
    from drake_ferl.walk_alone import WalksAlone

    walks = WalksAlone().run(HAND, seconds=4.0, seeds=(0,))
    assert walks.feasible and walks.extra["survived"] == 1
    assert 0 < walks.worst_margin < math.radians(45)  # some tilt, far from the threshold
    assert walks.extra["mean_distance_x"] > 0.2  # it went forward
    falls = WalksAlone().run(dataclasses.replace(HAND, sway_amplitude=0.035),
                             seconds=4.0, seeds=(0,))
    assert not falls.feasible and falls.extra["survived"] == 0
    assert falls.worst_time < 4.0 and "fell at" in falls.where


def test_cli_walk_check_joins_the_verdict_and_the_json(tmp_path, capsys):
    gait = _write_gait(tmp_path / "sway.yaml", {**dataclasses.asdict(HAND), "sway_amplitude": 0.035})
    out = tmp_path / "report.json"
    assert feasibility.main(["--gait", gait, "--samples", "80", "--walk-seconds", "3",
                             "--walk-seeds", "2", "--json", str(out)]) == 1
    data = json.loads(out.read_text())
    assert data["walks_alone"]["feasible"] is False and "walks_alone" in data["failed"]
    assert data["walks_alone"]["seeds"] == [0, 1] and data["walks_alone"]["rollouts"] == 2
    assert "walks_alone  FAIL" in capsys.readouterr().out


def test_cli_walk_check_on_the_capture_step_reference(tmp_path, capsys):
    """The 0.27 m/s exact-cycle gait passes every nominal check and falls alone within 3 s
    (its README); with the capture-step feedback of capture_step.yaml the walking check
    passes, and the JSON records the feedback it was played with."""
    gait, capture = str(EXACT_CYCLE / "base.yaml"), str(EXACT_CYCLE / "capture_step.yaml")
    argv = ["--gait", gait, "--samples", "80", "--walk-seconds", "4", "--walk-seeds", "1"]
    assert feasibility.main(argv) == 1
    assert "walks_alone  FAIL" in capsys.readouterr().out
    out = tmp_path / "report.json"
    assert feasibility.main([*argv, "--capture-step", capture, "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["walks_alone"]["feasible"] is True
    assert data["walks_alone"]["capture_step"]["nominal_velocity"] == "plan"
    assert data["walks_alone"]["capture_step"]["enabled"] is True
    assert feasibility.main(["--gait", gait, "--walk-seconds", "0", "--capture-step",
                             capture]) == 2
    assert "--capture-step sets the reference of the walking check" in capsys.readouterr().err


def test_clearance_finds_the_lowest_swing_sole_point_by_hand(robot):
    """swing_sole_low and the clearance check on hand-made sole points: a stance foot below
    the ground is not the check's business; a swinging one is, beyond the tolerance."""
    from drake_ferl.feasibility_checks import (
        CLEARANCE_TOLERANCE,
        Clearance,
        SampledCycle,
        swing_sole_low,
    )

    points = np.zeros((3, 2, 4, 3))
    points[:, 0, :, 2] = -0.004  # the left foot stands (a little sunk): ignored
    points[:, 1, :, 2] = [[0.003, 0.002, 0.004, 0.005],  # the right swings ...
                          [0.001, -0.0005, 0.002, 0.003],  # ... and dips 0.5 mm here
                          [0.0, 0.0, 0.0, 0.0]]
    stance = np.array([[True, False], [True, False], [True, True]])
    low = swing_sole_low(points, stance)
    np.testing.assert_array_equal(low[:2], [0.002, -0.0005])
    assert np.isnan(low[2])

    def cycle(swing_low):
        n = len(swing_low)
        return SampledCycle(1.0, np.linspace(0.0, 0.5, n), np.ones((n, 2), bool),
                            np.zeros((n, 10)), np.ones((n, 2), bool), np.ones((n, 2)), robot,
                            swing_sole_low=swing_low)

    dipped = Clearance().run(cycle(low))
    assert not dipped.feasible and dipped.worst_margin == pytest.approx(-0.5 + CLEARANCE_TOLERANCE)
    assert dipped.worst_time == pytest.approx(0.25)
    level = Clearance().run(cycle(np.array([0.0, -1e-7, np.nan])))  # 0.1 um: within tolerance
    assert level.feasible


def test_the_paper_swing_clears_the_ground(model):
    report = check_gait(GaitConfig(), samples=120, model=model)
    assert report.checks["clearance"].feasible
    assert report.checks["clearance"].extra["swing_samples"] > 0
