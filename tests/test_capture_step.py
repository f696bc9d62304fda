"""The capture-step reference (a variant): footholds moved by e / omega, checked by hand and
against Drake's forward kinematics of the SDF; with no velocity error it is the paper's."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from helpers import EXACT_CYCLE, EXACT_CYCLE_GAIT, drake_ankle_pose
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.analysis import Simulator

from drake_ferl.capture_step import (
    CaptureStepper,
    PeriodicVelocity,
    fit_periodic_velocity,
    to_heading_frame,
)
from drake_ferl.config import CaptureStepConfig, ControlConfig, GaitConfig, Scenario
from drake_ferl.config_io import ConfigError
from drake_ferl.gait import SinusoidalGait
from drake_ferl.orientation import heading_yaw

OMEGA = 7.2  # 1/s, about the default gait's sqrt(g / z_com)


@pytest.fixture(scope="module")
def gait(robot):
    return SinusoidalGait(GaitConfig(), robot)


@pytest.fixture(scope="module")
def stepper(gait):
    steady = PeriodicVelocity(gait.config.period, np.array([[0.136, 0.0], *[[0.0, 0.0]] * 4]), gait)
    return CaptureStepper(gait, CaptureStepConfig(enabled=True), OMEGA, steady)


def run_steps(stepper, error, steps, period=0.02):
    """The stepper driven at the control rate with a constant velocity error."""
    memory = np.zeros(10)
    out = []
    for k in range(steps):
        t = k * period
        old, targets, memory = stepper.update(t, error, memory)
        q, v = stepper.reference_and_rates(t, old, targets)
        out.append((t, q, v, old.copy(), targets.copy()))
    return out


def test_targets_are_the_capture_offset_by_hand(stepper):
    # e = (0.1, 0.05) m/s: dx = 0.1 / 7.2 = 13.9 mm (under the 20 mm bound); sideways the left
    # foot steps out by 0.05 / 7.2 = 6.9 mm, the right foot (inward) not at all.
    targets = stepper.targets(np.array([0.1, 0.05]))
    np.testing.assert_allclose(targets, [[0.1 / 7.2, 0.05 / 7.2], [0.1 / 7.2, 0.0]])
    # A large backward push to the right: bounded, and only the right foot steps out.
    np.testing.assert_allclose(stepper.targets(np.array([-1.0, -1.0])),
                               [[-0.02, 0.0], [-0.02, -0.015]])


def test_max_backward_bounds_only_the_backward_shift(stepper):
    config = dataclasses.replace(stepper.config, max_backward=0.05)
    asymmetric = CaptureStepper(stepper.gait, config, OMEGA, stepper.nominal_trunk_velocity)
    # backward 1 m/s: -1 / 7.2 = -139 mm, held at -50 mm; forward still at +20 mm
    np.testing.assert_allclose(asymmetric.targets(np.array([-1.0, 0.0]))[:, 0], [-0.05, -0.05])
    np.testing.assert_allclose(asymmetric.targets(np.array([-0.3, 0.0]))[:, 0], -0.3 / 7.2)
    np.testing.assert_allclose(asymmetric.targets(np.array([1.0, 0.0]))[:, 0], [0.02, 0.02])
    assert stepper.config.backward_bound == stepper.config.max_forward  # unset: symmetric
    with pytest.raises(ConfigError, match="max_backward must be >= 0 m, got -0.01"):
        CaptureStepConfig(max_backward=-0.01)


def test_no_velocity_error_is_the_papers_reference(stepper):
    gait = stepper.gait
    for t, q, v, _, _ in run_steps(stepper, np.zeros(2), 120):
        q_ref, v_ref = gait.reference_and_rates(t)
        np.testing.assert_allclose(q, q_ref, atol=1e-12)
        np.testing.assert_allclose(v, v_ref, atol=1e-6)


def test_a_standing_foot_keeps_the_offset_it_landed_with_in_drake(stepper, sdf_plant):
    """With a steady forward error, every foot that has swung since stands e / omega further
    forward in the trunk frame than the paper's reference puts it (Drake's FK of the SDF)."""
    error = np.array([0.1, 0.0])
    expected = 0.1 / OMEGA
    gait = stepper.gait
    checked = 0
    for t, q, _, old, _ in run_steps(stepper, error, 150):
        progress = [p[0] for p in gait.swing_progress(t)]
        nominal = gait.joint_reference(t)
        for foot, side in enumerate(("left", "right")):
            if progress[foot] < 0 and old[foot, 0] != 0.0:
                leg = slice(5 * foot, 5 * foot + 5)
                shift = (drake_ankle_pose(sdf_plant, side, q[leg]).translation()
                         - drake_ankle_pose(sdf_plant, side, nominal[leg]).translation())
                np.testing.assert_allclose(shift, [expected, 0.0, 0.0], atol=1e-9)
                checked += 1
    assert checked > 50  # both feet, over several stances


def test_the_reference_stays_continuous_when_the_error_jumps(stepper):
    """A push mid-walk changes the target at once; the swing blends it in, so no control step
    moves a joint reference much more than the paper's own largest step does."""
    gait = stepper.gait
    memory, last_q, jumps = np.zeros(10), None, []
    for k in range(150):
        t = k * 0.02
        error = np.array([0.3, -0.2]) if k >= 60 else np.zeros(2)
        old, targets, memory = stepper.update(t, error, memory)
        q, _ = stepper.reference_and_rates(t, old, targets)
        if last_q is not None:
            jumps.append(np.abs(q - last_q).max())
        last_q = q
    plain = np.abs(np.diff(gait.joint_reference(np.arange(150) * 0.02), axis=0)).max()
    assert max(jumps) < 1.5 * plain


def test_a_backward_error_slows_the_clock_and_can_reverse_it(stepper):
    """The clock rates of control.capture_step.reverse_gain by hand."""
    reverse = CaptureStepper(stepper.gait, dataclasses.replace(
        stepper.config, timing_gain=2.0, reverse_gain=6.0, max_reverse=2.0), OMEGA,
        stepper.nominal_trunk_velocity)
    # e_x = -0.2 m/s: 1 - 6 (0.2 - 0.1) = 0.4; -0.3: 1 - 1.2 = -0.2; -0.6: held at 1 - 2 = -1
    for e_x, rate in ((-0.2, 0.4), (-0.3, -0.2), (-0.6, -1.0)):
        assert reverse.clock_rate(np.array([e_x, 0.05])) == pytest.approx(rate)
    # forward, sideways or within the band: the speed-up, 1 + min(2 (|e| - 0.1), 0.5)
    assert reverse.clock_rate(np.array([0.2, 0.0])) == pytest.approx(1.2)
    assert reverse.clock_rate(np.array([-0.05, 0.3])) == pytest.approx(1.0 + 2 * (np.hypot(
        0.05, 0.3) - 0.1))
    # without reverse_gain a backward error speeds the clock up like any other
    timing = dataclasses.replace(reverse.config, reverse_gain=0.0)
    plain = CaptureStepper(stepper.gait, timing, OMEGA, stepper.nominal_trunk_velocity)
    assert plain.clock_rate(np.array([-0.3, 0.0])) == pytest.approx(1.4)
    with pytest.raises(ConfigError, match="reverse_gain must be >= 0 per m/s, got -1"):
        CaptureStepConfig(reverse_gain=-1.0)


def test_a_swing_played_backward_lands_where_it_lifted_off(stepper):
    """Forward into the left swing with a forward error, then (pushed back: a backward error,
    whose targets are 20 mm back) the clock backward through the
    swing's start and the double support into the right swing's end: the left foot lands on
    the offset it lifted off from, the right one keeps its own, and no control step moves a
    joint reference more than the forward walk does."""
    gait = stepper.gait
    error = np.array([0.1, 0.0])
    grid = np.arange(0, 5, 0.02)
    left = np.array([gait.swing_progress(t)[0][0] for t in grid])
    lift = next(t for t, p, p_before in zip(grid[1:], left[1:], left[:-1], strict=True)
                if t > gait.config.ramp_time + gait.config.period and p >= 0 > p_before)
    times = np.r_[np.arange(0, lift + 0.1, 0.02), np.arange(lift + 0.1, lift - 0.2, -0.02)]
    memory, steps = np.zeros(10), []
    for k, t in enumerate(times):
        pushed_back = k > 0 and t < times[k - 1]  # the clock runs backward after a push back
        old, targets, memory = stepper.update(t, np.array([-0.3, 0.0]) if pushed_back
                                              else error, memory)
        q, _ = stepper.reference_and_rates(t, old, targets)
        steps.append((t, q, old.copy(), targets.copy()))
    turn = int(np.argmax(np.diff(times) < 0))
    stood_on = steps[turn - int(0.1 / 0.02) - 1][2]  # offsets before the left foot lifted
    t_end, _, old_end, targets_end = steps[-1]
    progress = [p[0] for p in gait.swing_progress(t_end)]
    assert progress[0] < 0 and progress[1] > 0.5  # left standing, right in its swing's end
    np.testing.assert_allclose(old_end[0], stood_on[0])  # the left lands where it lifted off
    np.testing.assert_allclose(targets_end[1], old_end[1])  # the right swings on its own
    jumps = [np.abs(b[1] - a[1]).max() for a, b in zip(steps, steps[1:], strict=False)]
    assert max(jumps[turn:]) < 1.05 * max(jumps[:turn])  # backward as smooth as forward


def test_the_periodic_fit_recovers_a_known_series(gait):
    period = gait.config.period
    times = gait.config.ramp_time + np.arange(300) * 0.02
    angle = 2 * np.pi * times / period
    velocities = np.stack([0.1 + 0.05 * np.cos(angle) - 0.02 * np.sin(3 * angle),
                           0.15 * np.sin(angle)], axis=1)
    fitted = fit_periodic_velocity(times, velocities, gait, harmonics=4)
    for t, v in zip(times[::37], velocities[::37], strict=True):
        np.testing.assert_allclose(fitted(t), v, atol=1e-12)  # after the ramp: envelope 1


def test_the_undisturbed_reference_has_little_velocity_error():
    """Walking alone, the capture-step reference (gain 0: footholds never move) sees errors
    a fraction of the trunk's own velocity swings, which are what the fitted nominal removes."""
    from drake_ferl.diagram import undisturbed_trunk_velocity

    scenario = Scenario()
    nominal = undisturbed_trunk_velocity(scenario.gait, scenario.sim)
    ferl, simulator, context = _capture_step_diagram(CaptureStepConfig(enabled=True, gain=0.0))
    plant_context = ferl.plant.GetMyContextFromRoot(context)
    raw, errors = [], []
    for k in range(1, 300):
        simulator.AdvanceTo(k * 0.02)
        state = ferl.plant.get_state_output_port().Eval(plant_context)
        if k * 0.02 > 2.0:
            errors.append(ferl.reference.velocity_error(k * 0.02, state))
            raw.append(errors[-1] + nominal(k * 0.02))
    errors, raw = np.array(errors), np.array(raw)
    # the error's sideways size stays within a fifth of the trunk's own sideways swing
    assert np.abs(errors[:, 1]).mean() < 0.2 * np.abs(raw[:, 1] - raw[:, 1].mean()).mean()
    assert np.abs(errors.mean(axis=0)).max() < 0.01  # m/s: no bias


def _capture_step_diagram(capture: CaptureStepConfig):
    from drake_ferl.diagram import build_closed_loop, set_initial_state

    scenario = Scenario()
    control = dataclasses.replace(scenario.control, weight=0.0, capture_step=capture)
    ferl = build_closed_loop(dataclasses.replace(scenario, control=control), None,
                             include_pusher=False)
    simulator = Simulator(ferl.diagram)
    context = simulator.get_mutable_context()
    set_initial_state(ferl, context, np.random.default_rng(0))
    simulator.Initialize()
    return ferl, simulator, context


def test_heading_frame_by_hand():
    half = np.sqrt(0.5)
    yaw = heading_yaw(np.array([half, 0.0, 0.0, half]))  # 90 deg about z
    assert yaw == pytest.approx(np.pi / 2)
    np.testing.assert_allclose(to_heading_frame(np.array([0.3, 0.0]), yaw), [0.0, -0.3],
                               atol=1e-12)


def test_capture_step_needs_the_reference():
    with pytest.raises(ConfigError, match="capture_step"):
        ControlConfig(reference=False, capture_step=CaptureStepConfig(enabled=True))
    with pytest.raises(ConfigError, match="gain"):
        CaptureStepConfig(gain=-1.0)


def test_the_diagram_reads_the_trunk_velocity_from_the_plant():
    """In the built diagram, the system's velocity error is the plant's trunk velocity (set
    by hand) minus the gait's planned one."""
    ferl, _, context = _capture_step_diagram(CaptureStepConfig(enabled=True))
    plant_context = ferl.plant.GetMyMutableContextFromRoot(context)
    # omega from the CoM height of the robot standing in the diagram's own plant
    com_height = ferl.plant.CalcCenterOfMassPositionInWorld(plant_context, [ferl.model])[2]
    assert ferl.reference.stepper.omega == pytest.approx(np.sqrt(9.81 / com_height), rel=0.01)
    ferl.plant.SetFreeBodySpatialVelocity(
        plant_context, ferl.trunk(), SpatialVelocity(np.zeros(3), np.array([0.25, -0.1, 0.0])))
    state = ferl.plant.get_state_output_port().Eval(plant_context)
    error = ferl.reference.velocity_error(0.0, state)
    nominal = ferl.reference.stepper.nominal_trunk_velocity(0.0)
    np.testing.assert_allclose(error, np.array([0.25, -0.1]) - nominal, atol=1e-12)


def test_the_step_timing_clock_rate_by_hand(gait):
    steady = PeriodicVelocity(gait.config.period, np.zeros((9, 2)), gait)
    timed = CaptureStepper(gait, CaptureStepConfig(enabled=True, timing_gain=2.0,
                                                   timing_deadband=0.1, max_speedup=0.5),
                           OMEGA, steady)
    assert timed.clock_rate(np.array([0.05, 0.0])) == 1.0  # inside the band
    assert timed.clock_rate(np.array([0.3, 0.0])) == pytest.approx(1.0 + 2.0 * 0.2)
    assert timed.clock_rate(np.array([0.3, 0.4])) == pytest.approx(1.5)  # |e| 0.5: capped
    plain = CaptureStepper(gait, CaptureStepConfig(enabled=True), OMEGA, steady)
    assert plain.clock_rate(np.array([1.0, 1.0])) == 1.0  # no timing: real time
    with pytest.raises(ConfigError, match="timing_gain"):
        CaptureStepConfig(timing_gain=-1.0)
    with pytest.raises(ConfigError, match="timing_deadband"):
        CaptureStepConfig(timing_deadband=-0.1)


def test_a_push_runs_the_gaits_clock_ahead_of_time():
    """With step timing, a 100 N push runs the reference's clock (its phase) ahead of the
    simulation's time, by the speed-up the velocity error asks; undisturbed it keeps time."""
    from drake_ferl.diagram import build_closed_loop
    from drake_ferl.rollout import Rollout
    from drake_ferl.systems.pusher import Push

    scenario = Scenario()
    capture = CaptureStepConfig(enabled=True, timing_gain=2.0, max_speedup=0.5)
    control = dataclasses.replace(scenario.control, weight=0.0, capture_step=capture)
    ferl = build_closed_loop(dataclasses.replace(scenario, control=control), None,
                             include_pusher=True)
    rollout = Rollout(ferl)
    ahead = []
    for pushes in ((), (Push(time=1.0, duration=0.005, force=(100.0, 0.0, 0.0)),)):
        rollout.reset(np.random.default_rng(0), pushes)
        rollout.simulator.AdvanceTo(1.5)
        context = ferl.reference.GetMyContextFromRoot(rollout.context)
        ahead.append(ferl.reference.gait_clock(context) - 1.5)
    assert 0.0 <= ahead[0] < 0.03  # one control step ahead (the clock is the next step's)
    assert 0.1 < ahead[1] <= 0.5 * 0.5 + 0.03  # at most max_speedup over the 0.5 s after it


def test_the_planned_trunk_velocity_of_the_papers_gait_by_hand(gait):
    """The paper's trunk advances steadily at the nominal speed and sways on A sin(2 pi t / T
    - phi), so its planned velocity is V forward and A (2 pi / T) cos(2 pi t / T - phi)
    sideways (the trunk moves with the sway: the ankles sit at the width minus it)."""
    from drake_ferl.capture_step import planned_trunk_velocity

    c = gait.config
    nominal = planned_trunk_velocity(gait)
    t = gait.periodic_from() + np.linspace(0.0, 3 * c.period, 17)
    sideways = c.sway_amplitude * 2 * np.pi / c.period * np.cos(2 * np.pi * t / c.period
                                                                   - c.sway_phase)
    expected = np.stack([np.full_like(t, c.nominal_speed), sideways], axis=-1)
    np.testing.assert_allclose([nominal(ti) for ti in t], expected, atol=2e-4)


def test_the_planned_nominal_lets_a_gait_that_falls_alone_walk():
    """The capture step's zero error taken from the plan: the gait that falls alone within
    3 s (and that the walked nominal therefore refuses) stays up 10 s with gain 0.5."""
    from drake_ferl.config_io import load_config
    from drake_ferl.walk_alone import rollout_reference

    gait = load_config(GaitConfig, EXACT_CYCLE_GAIT)
    base = Scenario()

    def with_capture(**fields) -> Scenario:
        capture = CaptureStepConfig(enabled=True, **fields)
        return dataclasses.replace(base, control=dataclasses.replace(base.control,
                                                                     capture_step=capture))

    (alone,) = rollout_reference(gait, 10.0, (0,), base)
    assert alone.fell and alone.fall_time < 3.0
    with pytest.raises(ConfigError, match="walks alone.*nominal_velocity: plan"):
        rollout_reference(gait, 10.0, (0,), with_capture(gain=0.5))
    (walked,) = rollout_reference(gait, 10.0, (0,), with_capture(gain=0.5,
                                                                 nominal_velocity="plan"))
    assert not walked.fell and walked.distance_x > 1.5


def test_unknown_nominal_velocities_are_refused():
    with pytest.raises(ConfigError, match="unknown control.capture_step.nominal_velocity 'ideal'"):
        CaptureStepConfig(nominal_velocity="ideal")


def test_stance_elapsed_is_the_time_since_each_planned_touchdown(gait):
    c = gait.config  # the left foot lands at whole cycles, the right half a cycle later
    t = np.linspace(0.0, 2 * c.period, 401)
    left, right = gait.stance_elapsed(t)
    progress = gait.swing_progress(t)
    for elapsed, swing, touchdown in ((left, progress[0], 0.0), (right, progress[1], 0.5)):
        standing = swing < 0
        np.testing.assert_array_equal(elapsed >= 0, standing)
        np.testing.assert_allclose(elapsed[standing],
                                   np.mod(t[standing] - touchdown * c.period, c.period))
        assert elapsed[standing].max() < c.stance_time


def _roll_lift_stepper(gait, gain: float, hold: float = 0.1) -> CaptureStepper:
    steady = PeriodicVelocity(gait.config.period, np.zeros((5, 2)), gait)
    return CaptureStepper(gait, CaptureStepConfig(enabled=True, roll_lift_gain=gain,
                                                  roll_lift_hold=hold), OMEGA, steady)


def test_the_roll_lift_raises_a_swing_foot_by_the_rotation_by_hand(gait):
    """Mid-swing of the left foot, the trunk rolled 0.05 rad toward it (negative roll: the
    left side down), gain 1.5: the left target's height becomes cos(a) z - sin(a) y with
    a = -0.075; the right foot, standing past the hold, and the x and y of both, unchanged."""
    c = gait.config
    t = np.array([c.stance_time + 0.5 * c.single_support_time])  # left progress 0.5
    assert gait.swing_progress(t)[0][0] == pytest.approx(0.5)
    assert gait.stance_elapsed(t)[1][0] > 0.1
    zero = np.zeros((2, 2))
    plain = _roll_lift_stepper(gait, 0.0).ankle_targets(t, np.array([True, False]), zero, zero,
                                                        -0.05)
    lifted = _roll_lift_stepper(gait, 1.5).ankle_targets(t, np.array([True, False]), zero,
                                                         zero, -0.05)
    (x, y, z), a = plain[0][0], -0.075
    assert y > 0 and z < 0  # the left ankle, out to the left and below the trunk
    np.testing.assert_allclose(lifted[0][0], [x, y, np.cos(a) * z - np.sin(a) * y])
    assert 0.001 < lifted[0][0][2] - z < 0.005  # a few mm up
    np.testing.assert_allclose(lifted[1], plain[1])
    # rolled away from the left foot, it is already higher: nothing changes
    away = _roll_lift_stepper(gait, 1.5).ankle_targets(t, np.array([True, False]), zero, zero,
                                                       0.05)
    np.testing.assert_allclose(away[0], plain[0])


def test_the_roll_lift_grows_over_the_swing_and_fades_in_the_stance(gait):
    stepper = _roll_lift_stepper(gait, 1.0, hold=0.1)
    c = gait.config
    t = np.linspace(0.0, 2 * c.period, 4001)
    left, right = stepper.roll_lift_weights(t)
    for weight, swing, elapsed in zip((left, right), gait.swing_progress(t),
                                      gait.stance_elapsed(t), strict=True):
        assert np.abs(np.diff(weight)).max() < 0.02  # no jump, at lift-off or at touchdown
        np.testing.assert_allclose(weight[swing >= 0.3], 1.0)
        np.testing.assert_allclose(weight[elapsed >= 0.1], 0.0)
        assert np.all((weight >= 0) & (weight <= 1))


def test_roll_lift_fields_are_checked():
    with pytest.raises(ConfigError, match="roll_lift_gain must be >= 0, got -1"):
        CaptureStepConfig(roll_lift_gain=-1.0)
    with pytest.raises(ConfigError, match="roll_lift_hold must be > 0 s, got 0"):
        CaptureStepConfig(roll_lift_hold=0.0)


def test_the_roll_lift_walks_the_exact_cycle_gait_faster():
    """The exact-cycle gait with the capture step, from seed 0 for 8 s: its swing foot comes
    down early and the unloaded stance foot is swept back (footholds.txt). The roll lift of
    capture_step_roll_lift.yaml makes the walk after 3 s faster by more than a tenth."""
    from drake_ferl.config_io import load_config
    from drake_ferl.walk_alone import reference_alone, walking_scenario

    gait = load_config(GaitConfig, EXACT_CYCLE_GAIT)
    lifted = load_config(CaptureStepConfig, EXACT_CYCLE / "capture_step_roll_lift.yaml")
    assert lifted.roll_lift_gain > 0
    speeds = []
    for capture in (dataclasses.replace(lifted, roll_lift_gain=0.0), lifted):
        rollout = reference_alone(gait, walking_scenario(capture))
        rollout.reset(np.random.default_rng(0))
        run = rollout.run(8.0, record=True, stop_on_fall=True)
        assert not run.fell
        late = run.trace["time"] > 3.0
        speeds.append(np.polyfit(run.trace["time"][late], run.trace["base_x"][late], 1)[0])
    assert speeds[1] > 1.1 * speeds[0], speeds
