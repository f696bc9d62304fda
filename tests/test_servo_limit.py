"""The torque-speed servo variant (sim.servo_torque_speed): the block against its formula,
the PD torque it implies against a DC servo's torque-speed line, and the joints' speeds in a
walk against the servo's no-load speed, in Drake and in MuJoCo."""

from __future__ import annotations

import json

import numpy as np
import pytest

from drake_ferl.config import Scenario, SimConfig, TrainConfig
from drake_ferl.config_io import ConfigError, from_dict
from drake_ferl.diagram import build_diagram
from drake_ferl.gait_quality import gait_metrics, record_gait
from drake_ferl.systems.servo_limit import TorqueSpeedServo, limited_command

KP, KD, EFFORT = 20.0, 0.18, 1.373  # the SDF's servo (sdf/khr3hv.sdf)


def _pd(q_d, v_d, q, v):
    """Drake's joint PD, clamped to the effort limit."""
    return np.clip(KP * (q_d - q) + KD * (v_d - v), -EFFORT, EFFORT)


def test_the_block_computes_its_formula_from_the_plant_state(robot):
    ferl = build_diagram(Scenario(sim=SimConfig(servo_torque_speed=True)), action_source="zero",
                         include_pusher=False)
    servo = ferl.diagram.GetSubsystemByName("torque_speed_servo")
    assert isinstance(servo, TorqueSpeedServo)
    np.testing.assert_allclose(servo.kp, KP)
    np.testing.assert_allclose(servo.kd, KD)
    np.testing.assert_allclose(servo.effort, robot.effort_limit)
    np.testing.assert_allclose(servo.no_load_speed, EFFORT / KD)
    rng = np.random.default_rng(0)
    context = servo.CreateDefaultContext()
    plant = ferl.plant
    state = rng.normal(size=plant.num_multibody_states())
    joints = [plant.GetJointByName(n, ferl.model) for n in robot.joint_names]
    q = state[[j.position_start() for j in joints]]
    n = robot.num_joints
    q_cmd, v_cmd = q + rng.normal(0, 0.1, n), rng.normal(0, 3.0, n)
    servo.plant_state_port.FixValue(context, state)
    servo.desired_state_port.FixValue(context, np.concatenate([q_cmd, v_cmd]))
    out = servo.limited_desired_state_port.Eval(context)
    expected = limited_command(q_cmd, v_cmd, q, servo.kp, servo.kd, servo.effort)
    np.testing.assert_allclose(out[:n], expected, atol=1e-12)
    np.testing.assert_allclose(out[n:], 0.0)
    by_hand = q + np.clip(q_cmd - q + KD / KP * v_cmd, -EFFORT / KP, EFFORT / KP)
    np.testing.assert_allclose(expected, by_hand, atol=1e-12)


def test_the_limited_pd_is_the_pd_inside_and_a_torque_speed_line_outside():
    """Over a grid of errors, commanded and joint speeds: where the PD's command term
    kp e + kd v_cmd stays within the effort limit, the torque is the plain PD's; the driving
    torque never exceeds effort (1 - v / w0), w0 = effort / kd, and is zero at w0."""
    e, v_cmd, v = np.meshgrid(np.linspace(-0.3, 0.3, 31), np.linspace(-10, 10, 21),
                              np.linspace(-12, 12, 25), indexing="ij")
    q = np.zeros_like(e)
    q_limited = limited_command(e, v_cmd, q, KP, KD, EFFORT)
    tau = _pd(q_limited, 0.0, q, v)
    plain = _pd(e, v_cmd, q, v)
    inside = np.abs(KP * e + KD * v_cmd) <= EFFORT
    np.testing.assert_allclose(tau[inside], plain[inside], atol=1e-12)
    w0 = EFFORT / KD
    assert np.all(tau * np.sign(v) <= EFFORT * (1 - np.abs(v) / w0) + 1e-12)  # driving side
    assert np.all(np.abs(tau) <= EFFORT + 1e-12)  # braking: the effort limit
    assert np.any(plain * np.sign(v) > EFFORT * (1 - np.abs(v) / w0) + 0.1)  # the plain PD is not


def test_walking_alone_the_joints_stay_under_the_no_load_speed():
    """The default gait alone, 4 s: with the plain PD the joints pass the servo's 7.48 rad/s
    (about a sixth of the samples); with the torque-speed servo none passes effort / kd, and
    the robot still walks."""
    peaks = {}
    for flag in (False, True):
        ferl = build_diagram(Scenario(sim=SimConfig(servo_torque_speed=flag)),
                             action_source="zero", include_pusher=False)
        rec = record_gait(ferl, 4.0, np.random.default_rng(1000))
        metrics = gait_metrics(rec, ferl.scenario.gait.period)
        assert metrics["survived"] and metrics["mean_vx"] > 0.05
        peaks[flag] = metrics["joint_speed_peak"]
    assert peaks[False] > 9.0
    assert peaks[True] < EFFORT / KD


def test_the_variant_refuses_the_randomised_gains():
    with pytest.raises(ConfigError, match="servo_torque_speed"):
        from_dict(TrainConfig, {"scenario": {"sim": {"servo_torque_speed": True}},
                                "env": {"randomization": {"enabled": True}}})


def test_mujoco_holds_its_servos_to_the_same_line(monkeypatch):
    """sim2sim: the control is the joint position plus the error clipped to effort / kp, and
    walking alone in MuJoCo the joints stay under the no-load speed too."""
    import mujoco

    from drake_ferl import sim2sim
    from drake_ferl.rollout import UNSCORED

    runner = sim2sim.MujocoEpisodes(Scenario(sim=SimConfig(servo_torque_speed=True)))
    np.testing.assert_allclose(runner.error_limit, EFFORT / KP)
    ctrl = runner.data.qpos[runner.actuator_qpos] + np.linspace(-0.2, 0.2, runner.model.nu)
    limited = runner._servo_control(ctrl)
    q = runner.data.qpos[runner.actuator_qpos]
    np.testing.assert_allclose(limited - q, np.clip(ctrl - q, -EFFORT / KP, EFFORT / KP))
    speeds = []
    original = mujoco.mj_step

    def step_and_record(model, data, nstep=1):
        original(model, data, nstep=nstep)
        speeds.append(np.abs(data.qvel[model.jnt_dofadr[model.actuator_trnid[:, 0]]]).max())

    monkeypatch.setattr(mujoco, "mj_step", step_and_record)
    result = runner.run(3.0, np.random.default_rng(0), [], UNSCORED)
    assert not result["fell"]
    assert max(speeds[20:]) < EFFORT / KD


def test_evaluate_runs_a_policy_on_the_torque_speed_servo(tmp_path, capsys):
    from drake_ferl import evaluate

    out = tmp_path / "e.json"
    assert evaluate.main(["--reference-only", "--episodes", "1", "--torque-speed-servo",
                          "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["settings"]["servo_torque_speed"] is True
    assert not data["episodes"][0]["fell"]
    assert evaluate.main(["--reference-only", "--episodes", "1", "--json", str(out)]) == 0
    assert "servo_torque_speed" not in json.loads(out.read_text())["settings"]
    assert evaluate.main([str(tmp_path), "--checkpoints", "--torque-speed-servo"]) == 2
    assert "--torque-speed-servo do not go with --checkpoints" in capsys.readouterr().err


def test_montecarlo_runs_every_policy_on_the_servo_and_resumes_so(tmp_path):
    from drake_ferl.montecarlo.command import main
    from drake_ferl.montecarlo.settings import PolicySpec
    from drake_ferl.montecarlo.trials import policy_scenario

    assert policy_scenario(PolicySpec("reference", torque_speed_servo=True)).sim.servo_torque_speed
    assert not policy_scenario(PolicySpec("reference")).sim.servo_torque_speed
    out = tmp_path / "mc"
    args = ["--reference-only", "--trials", "2", "--horizon", "1.5", "--workers", "1"]
    assert main([*args, "--torque-speed-servo", "--out", str(out)]) == 0
    assert json.loads((out / "settings.json").read_text())["torque_speed_servo"] is True
    assert main([*args, "--resume", "--out", str(out)]) == 0  # the stored setting holds
    assert json.loads((out / "settings.json").read_text())["torque_speed_servo"] is True
