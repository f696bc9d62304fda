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

KP, KD, EFFORT, W0 = 20.0, 0.18, 1.373, 7.48  # the SDF's servo (sdf/khr3hv.sdf)
H = 0.005  # s, the plant step
BETA = KD + KP * H - EFFORT / W0


def _line(v):
    """The servo's torque-speed line: the most driving torque at speed |v|."""
    return EFFORT * (1.0 - np.abs(v) / W0)


def _implicit_pd(q_d, v_d, q, v):
    """Drake's discrete joint PD over one step at a steady speed v (q_next = q + h v)."""
    return np.clip(KP * (q_d - q - H * v) + KD * (v_d - v), -EFFORT, EFFORT)


def test_the_block_computes_its_formula_from_the_plant_state(robot):
    ferl = build_diagram(Scenario(sim=SimConfig(servo_torque_speed=True)), action_source="zero",
                         include_pusher=False)
    servo = ferl.diagram.GetSubsystemByName("torque_speed_servo")
    assert isinstance(servo, TorqueSpeedServo)
    np.testing.assert_allclose(servo.kp, KP)
    np.testing.assert_allclose(servo.kd, KD)
    np.testing.assert_allclose(servo.effort, robot.effort_limit)
    np.testing.assert_allclose(servo.no_load_speed, robot.velocity_limit)
    np.testing.assert_allclose(servo.beta, BETA)
    rng = np.random.default_rng(0)
    context = servo.CreateDefaultContext()
    plant = ferl.plant
    state = rng.normal(size=plant.num_multibody_states())
    joints = [plant.GetJointByName(n, ferl.model) for n in robot.joint_names]
    q = state[[j.position_start() for j in joints]]
    v = state[[plant.num_positions() + j.velocity_start() for j in joints]]
    n = robot.num_joints
    q_cmd, v_cmd = q + rng.normal(0, 0.1, n), rng.normal(0, 3.0, n)
    servo.plant_state_port.FixValue(context, state)
    servo.desired_state_port.FixValue(context, np.concatenate([q_cmd, v_cmd]))
    out = servo.limited_desired_state_port.Eval(context)
    expected = limited_command(q_cmd, v_cmd, q, v, servo.kp, servo.kd, servo.effort, servo.beta)
    np.testing.assert_allclose(out[:n], expected, atol=1e-12)
    np.testing.assert_allclose(out[n:], 0.0)


def test_the_limited_pd_is_the_pd_inside_and_the_torque_speed_line_outside():
    """Over a grid of drives, commanded and joint speeds, Drake's implicit PD fed the block's
    command: where the drive kp e + kd v_cmd is within the effort limit of the line's offset
    beta v, the torque is the plain PD's; the driving torque never exceeds the servo's line
    effort (1 - v / w0), which reaches zero at w0 = 7.48 rad/s; the plain PD passes it."""
    e, v_cmd, v = np.meshgrid(np.linspace(-0.3, 0.3, 31), np.linspace(-10, 10, 21),
                              np.linspace(-12, 12, 25), indexing="ij")
    q = np.zeros_like(e)
    q_d = limited_command(e, v_cmd, q, v, KP, KD, EFFORT, BETA)
    tau = _implicit_pd(q_d, 0.0, q, v)
    plain = _implicit_pd(e, v_cmd, q, v)
    inside = np.abs(KP * e + KD * v_cmd - BETA * v) <= EFFORT
    np.testing.assert_allclose(tau[inside], plain[inside], atol=1e-12)
    assert np.all(tau * np.sign(v) <= _line(v) + 1e-12)  # driving side
    assert np.all(np.abs(tau) <= EFFORT + 1e-12)  # braking: the effort limit
    assert np.any(plain * np.sign(v) > _line(v) + 0.1)  # the plain PD does not obey the line


def test_walking_the_servos_obey_their_line_in_drake():
    """The main job's fast gait alone for 1.2 s (it falls soon on this servo), sampled every
    plant step: each joint's torque, in the direction of its motion, stays under the line at
    the step's new speed, but for beta times the speed's change over the step (the block
    reads the old speed); with the plain PD it passes the line by the effort limit and more."""
    from drake_ferl.config import GaitConfig
    from drake_ferl.config_io import load_config

    gait = load_config(GaitConfig, "drake_ferl/configs/gait_fast.yaml")
    excess = {}
    for flag in (False, True):
        ferl = build_diagram(Scenario(gait=gait, sim=SimConfig(servo_torque_speed=flag)),
                             action_source="zero", include_pusher=False)
        rec = record_gait(ferl, 1.2, np.random.default_rng(1))
        v, tau = rec.qdot[1:], rec.torque[1:]
        change = np.abs(np.diff(rec.qdot, axis=0))
        excess[flag] = float((tau * np.sign(v) - _line(v) - BETA * change).max())
        if flag:
            assert np.abs(rec.qdot).max() < 2 * W0  # the plain PD: 45 rad/s
    assert excess[True] <= 1e-9
    assert excess[False] > 1.0


def test_walking_alone_the_default_gait_still_walks():
    ferl = build_diagram(Scenario(sim=SimConfig(servo_torque_speed=True)), action_source="zero",
                         include_pusher=False)
    rec = record_gait(ferl, 4.0, np.random.default_rng(1000))
    metrics = gait_metrics(rec, ferl.scenario.gait.period)
    assert metrics["survived"] and metrics["mean_vx"] > 0.05


def test_the_variant_refuses_the_randomised_gains():
    with pytest.raises(ConfigError, match="servo_torque_speed"):
        from_dict(TrainConfig, {"scenario": {"sim": {"servo_torque_speed": True}},
                                "env": {"randomization": {"enabled": True}}})


def test_mujoco_holds_its_servos_to_the_same_line(monkeypatch):
    """sim2sim: the control is the joint position plus the clipped drive, at every MuJoCo
    step, and walking alone in MuJoCo every actuator's force, in the direction of its joint's
    motion, stays under the line at the step's speed (MuJoCo's force is explicit)."""
    import mujoco

    from drake_ferl import sim2sim
    from drake_ferl.rollout import UNSCORED

    runner = sim2sim.MujocoEpisodes(Scenario(sim=SimConfig(servo_torque_speed=True)))
    kp, limit, slope = runner.servo_line
    np.testing.assert_allclose(limit, EFFORT / KP)
    np.testing.assert_allclose(slope, (KD - EFFORT / W0) / KP)
    excess = []
    original = mujoco.mj_step

    def step_and_record(model, data, nstep=1):
        v = data.qvel[runner.actuator_dof].copy()
        original(model, data, nstep=nstep)
        excess.append(float((data.actuator_force * np.sign(v) - _line(v)).max()))

    monkeypatch.setattr(mujoco, "mj_step", step_and_record)
    result = runner.run(3.0, np.random.default_rng(0), [], UNSCORED)
    assert not result["fell"]
    assert len(excess) == round(3.0 / runner.model.opt.timestep)  # every MuJoCo step
    assert max(excess) <= 1e-9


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


def test_the_pass_can_walk_the_reference_on_the_servo(tmp_path, capsys):
    """feasibility --torque-speed-servo: the walking check on the servo's line. The main job's
    fast gait walks alone on the plain PD and falls on it; the flag needs the walking check."""
    from drake_ferl import feasibility

    gait = "drake_ferl/configs/gait_fast.yaml"
    verdicts = {}
    for flag in ([], ["--torque-speed-servo"]):
        out = tmp_path / f"f{len(flag)}.json"
        feasibility.main(["--gait", gait, "--walk-seconds", "2", "--walk-seeds", "1",
                          "--json", str(out), *flag])
        walk = json.loads(out.read_text())["walks_alone"]
        verdicts[bool(flag)] = walk["feasible"]
        assert walk["torque_speed_servo"] is bool(flag)
    assert verdicts == {False: True, True: False}
    assert feasibility.main(["--walk-seconds", "0", "--torque-speed-servo"]) == 2
    assert "--torque-speed-servo" in capsys.readouterr().err


FAST_GAIT = "drake_ferl/configs/gait_fast.yaml"  # walks on the plain PD, falls at 1.2-1.3 s here


def _fell_early(command: str, tmp_path) -> bool:
    """Run one command with --torque-speed-servo on the fast gait alone; did it fall by 2 s?"""
    from drake_ferl import gait_quality, play, push_ceiling, sim2sim

    if command == "play":
        out = tmp_path / "p.json"
        assert play.main(["--gait", FAST_GAIT, "--seconds", "3", "--json", str(out),
                          "--torque-speed-servo"]) == 0
        data = json.loads(out.read_text())
        return data["fell"] and data["fall_time"] < 2.0
    if command == "gait_quality":
        assert gait_quality.main(["--reference-only", "--gait", FAST_GAIT, "--seconds", "3",
                                  "--html-seconds", "0", "--frames", "1", "--out",
                                  str(tmp_path / "g"), "--torque-speed-servo"]) == 0
        ref = json.loads((tmp_path / "g" / "gait_quality.json").read_text())["policies"]["reference"]
        return not ref["survived"] and ref["fall_time"] < 2.0
    if command == "push_ceiling":
        assert push_ceiling.main(["--reference-only", "--gait", FAST_GAIT, "--ceilings", "10",
                                  "--episodes", "1", "--out", str(tmp_path / "c"),
                                  "--torque-speed-servo"]) == 0
        (episode,) = json.loads((tmp_path / "c" / "reference" / "ceiling_10.json").read_text()
                                )["episodes"]
        return episode["fell"] and episode["survival_time"] < 2.0
    out = tmp_path / "s.json"
    assert sim2sim.main(["--reference-only", "--gait", FAST_GAIT, "--episodes", "1", "--json",
                         str(out), "--torque-speed-servo"]) == 0
    engines = json.loads(out.read_text())["policies"]["reference"]
    return all(engines[e]["episodes"][0]["fell"] and engines[e]["episodes"][0]["survival_time"]
               < 2.0 for e in ("drake", "mujoco"))


@pytest.mark.parametrize("command", ["play", "gait_quality", "push_ceiling", "sim2sim"])
def test_every_command_that_runs_policies_takes_the_servo(command, tmp_path):
    assert _fell_early(command, tmp_path)
