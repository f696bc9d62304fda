"""Gait-quality metrics against hand-made signals, the recorder against physics, the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from drake_ferl import gait_quality
from drake_ferl.config import Scenario
from drake_ferl.diagram import build_diagram
from drake_ferl.gait_quality import GaitRecording, gait_metrics, high_frequency_fraction
from drake_ferl.robot import load_robot
from drake_ferl.snapshots import FRAME_SIZE

H = 0.005  # s, the recorder samples every plant step
PERIOD = 0.5


def _synthetic(seconds: float = 4.0) -> GaitRecording:
    """A recording whose every metric is known by construction (window from 1 s)."""
    robot = load_robot()
    t = np.arange(0.0, seconds + 1e-9, H)
    n = len(t)
    q_ref = np.column_stack([np.sin(2 * np.pi * t / PERIOD + j) for j in range(10)])
    q = q_ref.copy()
    q[:, 3] = -q_ref[:, 3]  # one joint in anti-phase: correlation -1
    q[:, 5:] *= 0.5  # the right leg moves half as far: range symmetry index 2/3
    # Commands: 1 Hz of amplitude 1 plus 10 Hz of amplitude 0.1 on every joint.
    q_cmd = np.column_stack([np.sin(2 * np.pi * t) + 0.1 * np.sin(2 * np.pi * 10 * t)] * 10)
    phase = np.mod(t, PERIOD) / PERIOD
    left_contact = phase < 0.6  # duty 0.6
    right_contact = (phase >= 0.5) | (phase < 0.1)  # duty 0.6, half a cycle later
    force = np.column_stack([np.where(left_contact, 7.0, 0.0), np.where(right_contact, 7.0, 0.0)])
    # Swing clearance: a half-sine of 20 mm (left) and 10 mm (right) over each swing.
    clearance = np.zeros((n, 2))
    for foot, (mask, peak) in enumerate(((left_contact, 0.020), (right_contact, 0.010))):
        swing = ~mask
        clearance[swing, foot] = peak
    torque = np.zeros((n, 10))
    torque[:, 2] = 0.5 * np.sin(2 * np.pi * t)
    torque[n // 2, 7] = -1.373  # one saturated sample, in the window
    rpy = np.zeros((n, 3))
    rpy[:, 0] = np.radians(3.0) * np.sign(np.sin(2 * np.pi * t / PERIOD))  # +-3 deg: std 3
    position = np.column_stack([0.1 * t, 0.02 * t, np.full(n, 0.2)])
    qdot = np.full((n, 10), -1.0)
    qdot[:, 7] = np.where(phase < 0.25, -8.0, 1.0)  # right knee: 8 rad/s a quarter of the time
    return GaitRecording(
        time=t, q=q, qdot=qdot, q_cmd=q_cmd, q_ref=q_ref, torque=torque, trunk_position=position,
        trunk_rpy=rpy, trunk_angular_velocity=np.zeros((n, 3)), sole_clearance=clearance,
        foot_force=force, plant_positions=np.zeros((n, 17)), fall_time=None,
        control_period=0.02, start_time=1.0, effort_limit=robot.effort_limit,
        velocity_limit=robot.velocity_limit, joint_names=robot.joint_names)


def test_metrics_of_a_hand_made_recording():
    m = gait_metrics(_synthetic(), PERIOD)
    assert m["valid"] and m["survived"]
    per_joint = list(m["reference_correlation_per_joint"].values())
    assert per_joint[3] == pytest.approx(-1.0) and per_joint[0] == pytest.approx(1.0)
    assert m["reference_correlation"] == pytest.approx((9 - 1) / 10)
    assert m["duty_factor"]["left"] == pytest.approx(0.6, abs=0.01)
    assert m["duty_factor"]["right"] == pytest.approx(0.6, abs=0.01)
    assert m["duty_factor_asymmetry"] == pytest.approx(0.0, abs=0.02)
    # ROM right = ROM left / 2 on the five pairs: |1 - 0.5| / 0.75 = 2/3.
    assert m["range_symmetry_index"] == pytest.approx(2 / 3, rel=0.01)  # sampled percentiles
    assert m["trunk_roll_std_deg"] == pytest.approx(3.0, rel=0.01)
    assert m["trunk_pitch_std_deg"] == pytest.approx(0.0, abs=1e-9)
    assert m["trunk_height_std_mm"] == pytest.approx(0.0, abs=1e-9)
    assert m["foot_clearance_mm"] == pytest.approx(15.0)  # mean of 20 mm and 10 mm swings
    assert m["swings"] == pytest.approx(2 * 3 / PERIOD, abs=2)  # 3 s window, two feet
    # 10 Hz of amplitude 0.1 beside 1 Hz of amplitude 1: power fraction 0.01 / 1.01.
    assert m["command_high_frequency_fraction"] == pytest.approx(0.01 / 1.01, rel=0.02)
    assert m["torque_peak"] == pytest.approx(1.373) and m["torque_peak_joint"] == "right_knee_pitch"
    assert m["torque_peak_fraction"] == pytest.approx(1.0)
    assert m["torque_saturated_fraction"] == pytest.approx(1 / 601, rel=0.01)
    assert m["mean_vx"] == pytest.approx(0.1) and m["lateral_drift"] == pytest.approx(0.06)
    # The SDF's servo speed is 7.48 rad/s: the knee's 8 rad/s quarter of each cycle is over it.
    assert m["joint_speed_peak"] == pytest.approx(8.0)
    assert m["joint_speed_peak_joint"] == "right_knee_pitch"
    assert m["joint_speed_limit"] == pytest.approx(7.48)
    assert m["joint_speed_over_limit_fraction"] == pytest.approx(0.25, abs=0.01)


def test_command_step_is_the_mean_absolute_change_per_control_step():
    rec = _synthetic()
    rec.q_cmd = np.column_stack([rec.time * 0.5] * 10)  # 0.5 rad/s: 0.01 rad per 20 ms
    assert gait_metrics(rec, PERIOD)["command_step_mean"] == pytest.approx(0.01)


def test_an_early_fall_gives_no_gait_metrics():
    rec = _synthetic()
    rec.fall_time = 1.5
    m = gait_metrics(rec, PERIOD)
    assert not m["valid"] and not m["survived"] and "duty_factor" not in m


def test_high_frequency_fraction_of_pure_tones():
    t = np.arange(0, 4, 0.02)
    assert high_frequency_fraction(np.sin(2 * np.pi * 2 * t), 50.0, 5.0) == pytest.approx(0.0, abs=1e-12)
    assert high_frequency_fraction(np.sin(2 * np.pi * 8 * t), 50.0, 5.0) == pytest.approx(1.0)


def test_the_recorder_agrees_with_physics():
    """Walking alone for 3 s: the feet carry the robot's weight on average (the trunk ends
    about as fast as it started vertically), and the sole clearance of a supporting foot is
    near zero."""
    scenario = Scenario()
    ferl = build_diagram(scenario, action_source="zero", include_pusher=False)
    rec = gait_quality.record_gait(ferl, 3.0, np.random.default_rng(0))
    assert rec.fall_time is None and rec.time[1] - rec.time[0] == pytest.approx(H)
    weight = load_robot().total_mass * 9.81
    assert rec.foot_force.sum(axis=1)[20:].mean() == pytest.approx(weight, rel=0.03)
    loaded = rec.foot_force > 3.0
    assert np.abs(rec.sole_clearance[loaded]).max() < 0.002
    assert np.abs(rec.torque).max() <= load_robot().effort_limit.max() + 1e-9
    # The joint speeds are the plant's: the positions' change per sample, to a discrete step.
    assert np.allclose(rec.qdot[1:], np.diff(rec.q, axis=0) / H, atol=1e-6)
    # w = 0: the command is the reference held from the last control update. A sample at
    # t_k is read just before the update at t_k, so it holds q_ref(t_k - 20 ms).
    commands = rec.q_cmd[8::4]
    assert np.allclose(commands, rec.q_ref[4::4][:len(commands)], atol=1e-9)


def test_a_capture_step_reference_is_recorded_as_the_adder_received_it():
    """The capture-step reference with step timing runs on its own clock once pushed, so the
    recording's q_ref is its output, not the gait at the simulation's time: with w = 0 the
    command is that output at every sample (the adder holds the same state), while the gait
    at the simulation's time drifts away from it after the push."""
    import dataclasses

    from drake_ferl.config import CaptureStepConfig
    from drake_ferl.diagram import build_closed_loop
    from drake_ferl.systems.pusher import Push

    scenario = Scenario()
    capture = CaptureStepConfig(enabled=True, timing_gain=2.0, max_speedup=0.5)
    control = dataclasses.replace(scenario.control, weight=0.0, capture_step=capture)
    ferl = build_closed_loop(dataclasses.replace(scenario, control=control), None,
                             include_pusher=True)
    push = Push(time=2.0, duration=0.005, force=(40.0, 0.0, 0.0))
    rec = gait_quality.record_gait(ferl, 3.0, np.random.default_rng(0), pushes=(push,))
    assert rec.fall_time is None
    assert np.allclose(rec.q_cmd, rec.q_ref, atol=1e-9)
    after = rec.time > 2.2
    at_sim_time = np.array(ferl.gait.joint_reference(rec.time[after]))
    assert np.abs(at_sim_time - rec.q_ref[after]).max() > 0.05


@pytest.mark.parametrize(("args", "message"), [
    ([], "give RUN_DIR(s), --reference-only, or both"),
    (["--reference-only", "--frames", "0"], "--frames must be >= 1, got 0"),
    (["--reference-only", "--seconds", "-1"], "--seconds must be > 0"),
    (["--reference-only", "--html-seconds", "50"], "--html-seconds must be in [0, --seconds]"),
    (["--gait", "x.yaml", "/nonexistent"], "--gait needs --reference-only"),
    (["/nonexistent/run"], "run folder /nonexistent/run does not exist"),
])
def test_bad_input_exits_two(tmp_path, capsys, args, message):
    assert gait_quality.main([*args, "--out", str(tmp_path / "out")]) == 2
    assert message in capsys.readouterr().err


def test_the_command_writes_metrics_strip_and_replay(tmp_path):
    out = tmp_path / "gait"
    assert gait_quality.main(["--reference-only", "--seconds", "3", "--html-seconds", "1",
                              "--frames", "3", "--out", str(out)]) == 0
    folder = out / "reference"
    metrics = json.loads((folder / "metrics.json").read_text())
    assert metrics["valid"] and metrics["survived"]
    from PIL import Image

    width, height = Image.open(folder / "strip.png").size
    assert width == 3 * FRAME_SIZE[0] and height > FRAME_SIZE[1]  # three frames, and titles
    assert "<html" in (folder / "replay.html").read_text()[:2000].lower()
    summary = json.loads((out / "gait_quality.json").read_text())
    assert summary["policies"]["reference"] == metrics
    assert (out / "gait_quality.csv").read_text().startswith("policy_index,reference_correlation")


def test_a_policy_loads_after_a_strip_was_rendered_in_the_same_process():
    """Rendering (VTK's LLVM) and then loading a policy (Triton's LLVM, through torch) used to
    segfault the process; run in a child so that a crash fails this test, not the suite."""
    import subprocess
    import sys

    from drake_ferl.config import PACKAGE_ROOT

    script = (
        "from drake_ferl.config import Scenario\n"
        "from drake_ferl.diagram import build_diagram\n"
        "from drake_ferl.snapshots import SnapshotRenderer\n"
        "from drake_ferl.policy_io import load_policy\n"
        "ferl = build_diagram(Scenario(), action_source='zero', include_pusher=False)\n"
        "image = SnapshotRenderer(Scenario().sim).render(\n"
        "    ferl.plant.GetPositions(ferl.plant.CreateDefaultContext()))\n"
        "assert image.shape[2] == 3 and image.std() > 0\n"
        f"load_policy({str(PACKAGE_ROOT / 'analysis' / 'policies' / 'ferl_walk_w0.2')!r})\n"
        "print('loaded')\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0 and "loaded" in done.stdout, done.stderr[-2000:]
