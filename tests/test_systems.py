"""The FERL LeafSystems, each checked against values computed independently."""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.math import RollPitchYaw
from pydrake.systems.analysis import Simulator

from drake_ferl.config import ControlConfig, GaitConfig, Scenario, SimConfig
from drake_ferl.diagram import build_diagram, set_initial_state
from drake_ferl.gait import SinusoidalGait
from drake_ferl.rollout import trace_tilt, trunk_state
from drake_ferl.systems.adder import WeightedAdder
from drake_ferl.systems.pusher import Push
from drake_ferl.systems.reference import ReferenceGaitSystem

KNEE = 2  # left knee pitch: limits [0, 150 deg], so its span at fraction 0.5 is 75 deg


def _adder_output(adder, action, q_ref=None, v_ref=None):
    context = adder.CreateDefaultContext()
    adder.action_port.FixValue(context, action)
    if adder.reference:
        adder.q_ref_port.FixValue(context, q_ref)
        adder.v_ref_port.FixValue(context, v_ref)
    return adder.desired_state_port.Eval(context)


def test_adder_weights_and_clips(robot):
    span = robot.span(0.5)
    assert span[KNEE] == pytest.approx(0.5 * np.radians(150), abs=1e-6)
    adder = WeightedAdder(span=span, lower=robot.lower, upper=robot.upper, weight=0.2)
    q_ref = np.full(10, 0.1)
    q_ref[KNEE] = 1.0
    v_ref = np.arange(10.0)
    action = np.zeros(10)
    action[KNEE], action[1] = 1.0, -0.5
    out = _adder_output(adder, action, q_ref, v_ref)
    expected = q_ref.copy()
    expected[KNEE] = 1.0 + 0.2 * np.radians(75)  # 1.2618 rad, hand-computed
    expected[1] = 0.1 - 0.2 * 0.5 * 0.5 * np.radians(145)  # thigh range -100..45 deg
    assert np.allclose(out[:10], expected, atol=1e-6)
    assert np.allclose(out[10:], v_ref)


def test_adder_clips_to_the_joint_limits_and_the_action_to_unit(robot):
    adder = WeightedAdder(span=robot.span(0.5), lower=robot.lower, upper=robot.upper, weight=1.0)
    q_ref = np.zeros(10)
    q_ref[KNEE] = 2.5
    action = np.zeros(10)
    action[KNEE] = 7.0  # clipped to 1 first: 2.5 + 1.309 = 3.809, then to the 150 deg limit
    action[0] = -3.0  # hip roll: 0 - 0.6109 = -0.6109, exactly its lower limit
    out = _adder_output(adder, action, q_ref, np.zeros(10))
    assert out[KNEE] == pytest.approx(np.radians(150), abs=1e-6)
    assert out[0] == pytest.approx(-np.radians(35), abs=1e-6)


def test_plain_rl_adder_has_no_reference(robot):
    adder = WeightedAdder(span=robot.span(0.5), lower=robot.lower, upper=robot.upper,
                          weight=0.2, reference=False)
    assert adder.weight == 1.0  # plain RL: the full span, as w = 1
    action = np.zeros(10)
    action[KNEE], action[KNEE + 5] = 0.5, -0.5
    out = _adder_output(adder, action)
    assert out[KNEE] == pytest.approx(0.5 * np.radians(75), abs=1e-6)
    assert out[KNEE + 5] == 0.0  # the knee cannot bend backward past 0
    assert np.all(out[10:] == 0.0)


def test_weight_outside_unit_interval_is_refused():
    with pytest.raises(ValueError, match="weight must be in"):
        ControlConfig(weight=1.2)


# 0.8 s: 40 control periods per cycle; 0.69 s: 34.5, so two cycles repeat; 0.7311 s: no
# whole number of cycles up to 50 is a whole number of periods, and a stairs plan never
# repeats: those are tabulated for HORIZON seconds and computed after it.
@pytest.mark.parametrize(("period", "stairs_plan", "repeats"),
                         [(0.8, False, True), (0.69, False, True), (0.7311, False, False),
                          (0.69, True, False)])
def test_reference_system_samples_the_gait(robot, period, stairs_plan, repeats):
    from drake_ferl.config import SimConfig
    from drake_ferl.stairs_plan import StairsPlan

    config = GaitConfig(period=period)
    plan = StairsPlan(config, SimConfig(terrain="stairs")) if stairs_plan else None
    gait = SinusoidalGait(config, robot, heights=plan)
    system = ReferenceGaitSystem(gait, control_period=0.02)
    assert system.repeats == repeats
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    times = [0.0, 0.02, 0.5, 1.34, 1.36, 2.04, 7.3, 20.02, 24.98]
    beyond = [system.HORIZON - 0.02, system.HORIZON + 0.04] if not repeats else []
    for t in times + beyond:
        simulator.AdvanceTo(t + 1e-4)  # just past the update at t
        k = round(t / 0.02)
        q, v = gait.reference_and_rates(k * 0.02)
        assert np.allclose(system.q_ref_port.Eval(context), q, atol=1e-12)
        assert np.allclose(system.v_ref_port.Eval(context), v, atol=1e-12)


def test_observer_gives_table_two_from_the_plant_state(rng):
    ferl = build_diagram(Scenario(), action_source="port")
    context = ferl.diagram.CreateDefaultContext()
    plant, model = ferl.plant, ferl.model
    plant_context = plant.GetMyMutableContextFromRoot(context)
    q = plant.GetPositions(plant_context)
    quaternion = rng.normal(size=4)
    quaternion /= np.linalg.norm(quaternion)
    trunk = ferl.trunk()
    start = trunk.floating_positions_start()
    q[start:start + 4] = -np.sign(quaternion[0]) * quaternion  # w < 0: tests the sign convention
    q[start + 4:start + 7] = [0.3, -0.2, 0.25]
    plant.SetPositions(plant_context, q)
    for name in ferl.robot.joint_names:
        plant.GetJointByName(name, model).set_angle(plant_context, rng.uniform(-0.3, 0.3))
    plant.SetVelocities(plant_context, rng.normal(size=plant.num_velocities()))
    obs = ferl.observation_port.Eval(context)
    assert obs.shape == (20,)
    angles = [plant.GetJointByName(n, model).get_angle(plant_context) for n in ferl.robot.joint_names]
    X = plant.EvalBodyPoseInWorld(plant_context, trunk)
    V = plant.EvalBodySpatialVelocityInWorld(plant_context, trunk)
    expected_q = X.rotation().ToQuaternion().wxyz()
    expected_q *= np.sign(expected_q[0])
    assert np.allclose(obs[:10], angles)
    assert obs[10] >= 0 and np.allclose(obs[10:14], expected_q, atol=1e-9)
    assert np.allclose(obs[14:17], V.rotational())
    assert np.allclose(obs[17:20], V.translational())


@pytest.mark.parametrize("draw", range(5))
def test_trunk_state_matches_drakes_kinematics(draw):
    """trunk_state reads the floating-base state; Drake's body kinematics is the truth."""
    rng = np.random.default_rng(draw)
    ferl = build_diagram(Scenario(), action_source="port")
    context = ferl.diagram.CreateDefaultContext()
    plant = ferl.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    q = plant.GetPositions(plant_context)
    start = ferl.trunk().floating_positions_start()
    quaternion = rng.normal(size=4)
    q[start:start + 4] = quaternion / np.linalg.norm(quaternion)
    q[start + 4:start + 7] = [0.4, -0.1, 0.3]
    plant.SetPositions(plant_context, q)
    plant.SetVelocities(plant_context, rng.normal(size=plant.num_velocities()))
    state = trunk_state(ferl, context)
    X = plant.EvalBodyPoseInWorld(plant_context, ferl.trunk())
    V = plant.EvalBodySpatialVelocityInWorld(plant_context, ferl.trunk())
    assert np.allclose(state.position, X.translation())
    assert np.allclose(state.rotation, X.rotation().matrix(), atol=1e-12)
    assert np.allclose(state.velocity, V.translational())
    assert np.allclose(state.angular_velocity, V.rotational())
    assert np.allclose(state.roll_pitch_yaw, RollPitchYaw(X.rotation()).vector())
    assert np.allclose(state.quaternion, X.rotation().ToQuaternion().wxyz())  # w >= 0 as Drake's
    assert state.tilt == pytest.approx(np.arccos(X.rotation().matrix()[2, 2]))
    trace = {"base_qx": np.array([state.quaternion[1]]), "base_qy": np.array([state.quaternion[2]])}
    assert trace_tilt(trace)[0] == pytest.approx(state.tilt)


def test_adder_is_made_of_cpp_blocks_only(robot):
    """The plant reads the adder at every physics step: no Python system inside it."""
    from pydrake.systems.framework import LeafSystem

    adder = WeightedAdder(span=robot.span(0.5), lower=robot.lower, upper=robot.upper, weight=0.2)
    leaves = adder.GetSystems()
    assert len(leaves) == 5
    assert not any(type(system).__module__.startswith("drake_ferl") for system in leaves)
    assert all(isinstance(system, LeafSystem) for system in leaves)


def test_observer_phase_option_adds_sin_and_cos():
    ferl = build_diagram(Scenario(), action_source="port", include_phase=True)
    context = ferl.diagram.CreateDefaultContext()
    ferl.action_port.FixValue(context, np.zeros(10))
    simulator = Simulator(ferl.diagram, context)
    quarter = ferl.scenario.gait.period / 4
    simulator.AdvanceTo(quarter + 1e-4)  # a quarter cycle: phase angle pi / 2
    obs = ferl.observation_port.Eval(context)
    assert obs.shape == (22,)
    # The update at the last control tick before the quarter stored the phase of that tick.
    tick = np.floor((quarter + 1e-4) / ferl.scenario.sim.control_period) * ferl.scenario.sim.control_period
    angle = 2 * np.pi * tick / ferl.scenario.gait.period
    assert np.allclose(obs[20:], [np.sin(angle), np.cos(angle)], atol=1e-9)


def test_pusher_changes_momentum_by_the_impulse():
    """Newton: in the air, a 100 N push for one 5 ms step changes the CoM velocity by F h / m."""
    ferl = build_diagram(Scenario(sim=SimConfig(), initial_joint_noise=0.0), action_source="zero")
    simulator = Simulator(ferl.diagram)
    context = simulator.get_mutable_context()
    set_initial_state(ferl, context, np.random.default_rng(0))
    plant_context = ferl.plant.GetMyMutableContextFromRoot(context)
    X = ferl.plant.GetFreeBodyPose(plant_context, ferl.trunk())
    X.set_translation(X.translation() + [0, 0, 1.0])  # lift it clear of the ground
    ferl.plant.SetFreeBodyPose(plant_context, ferl.trunk(), X)
    push = Push(time=0.02, duration=0.005, force=(0.0, 100.0, 0.0))
    ferl.pusher.set_schedule(ferl.pusher.GetMyMutableContextFromRoot(context), [push])
    assert push.impulse == pytest.approx(0.5)

    def com_velocity():
        return ferl.plant.CalcCenterOfMassTranslationalVelocityInWorld(plant_context, [ferl.model])

    simulator.AdvanceTo(0.02)
    before = com_velocity()
    simulator.AdvanceTo(0.025)
    after = com_velocity()
    mass = ferl.robot.total_mass
    # (SAP regularises the joint-limit constraints, hence 1e-4 rather than 1e-9.)
    assert after[1] - before[1] == pytest.approx(100.0 * 0.005 / mass, rel=1e-4)
    simulator.AdvanceTo(0.03)
    assert com_velocity()[1] == pytest.approx(after[1], abs=1e-4)  # the push is over
    assert ferl.pusher.schedule(ferl.pusher.GetMyContextFromRoot(context)) == [push]


def test_policy_system_closes_the_loop(robot):
    seen = []

    def policy(obs):
        seen.append(obs.copy())
        return np.full(10, 0.5)

    scenario = Scenario(control=ControlConfig(weight=0.4))
    ferl = build_diagram(scenario, action_source="policy", policy=policy)
    simulator = Simulator(ferl.diagram)
    context = simulator.get_mutable_context()
    set_initial_state(ferl, context, np.random.default_rng(0))
    simulator.AdvanceTo(0.05)  # updates at 0, 0.02 and 0.04
    assert len(seen) == 3 and seen[0].shape == (20,)
    adder_context = ferl.adder.GetMyContextFromRoot(context)
    q_ref = ferl.reference.q_ref_port.Eval(ferl.reference.GetMyContextFromRoot(context))
    expected = np.clip(q_ref + 0.4 * robot.span(0.5) * 0.5, robot.lower, robot.upper)
    assert np.allclose(ferl.adder.desired_state_port.Eval(adder_context)[:10], expected)
