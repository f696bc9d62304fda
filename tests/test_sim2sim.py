"""python -m drake_ferl.sim2sim: the state maps between the engines, the controller against the
Drake diagram's, the episodes' JSON and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import mujoco  # the mujoco extra, which scripts/setup.sh installs
import numpy as np
import pytest

from drake_ferl import sim2sim
from drake_ferl.config import Scenario
from drake_ferl.diagram import build_closed_loop, set_initial_state
from drake_ferl.rollout import Rollout

WALKER = Path(__file__).resolve().parents[1] / "analysis" / "policies" / "ferl_walk_w0.2"


@pytest.fixture(scope="module")
def runner():
    return sim2sim.MujocoEpisodes(Scenario())


def test_a_state_goes_to_mujoco_and_back_unchanged_and_means_the_same_pose(runner):
    set_initial_state(runner.ferl, runner.context, np.random.default_rng(3))
    plant = runner.ferl.plant
    plant_context = plant.GetMyContextFromRoot(runner.context)
    state = plant.GetPositionsAndVelocities(plant_context)
    state[runner.map.drake_v_base] = [0.3, -0.2, 0.1, 0.05, 0.02, -0.01]  # w_W, v_W
    runner.map.to_mujoco(state, runner.data)
    assert np.allclose(runner.map.to_drake(runner.data, runner.size), state, atol=1e-12)
    mujoco.mj_forward(runner.model, runner.data)
    plant.SetPositionsAndVelocities(plant_context, state)
    trunk = mujoco.mj_name2id(runner.model, mujoco.mjtObj.mjOBJ_BODY, "trunk")
    # MuJoCo's body velocity (cvel: [w; v] at the subtree CoM, world axes): its angular part
    assert np.allclose(runner.data.cvel[trunk][:3], state[runner.map.drake_v_base][:3])
    for side in ("left", "right"):
        body = plant.GetBodyByName(f"{side}_foot")
        index = mujoco.mj_name2id(runner.model, mujoco.mjtObj.mjOBJ_BODY, body.name())
        assert np.allclose(runner.data.xpos[index],
                           plant.EvalBodyPoseInWorld(plant_context, body).translation(),
                           atol=1e-12)


def test_the_servo_commands_are_the_drake_diagrams(runner):
    """At t = 0 (before any update) and after the first control update, the command that
    MuJoCo's servos get is the Drake adder's desired state."""
    ferl = build_closed_loop(Scenario(), None, include_pusher=False)
    rollout = Rollout(ferl)
    rollout.reset(np.random.default_rng(0))
    adder_context = ferl.adder.GetMyContextFromRoot(rollout.context)
    n = ferl.robot.num_joints
    order = runner.actuator_joint
    for t in (0.0, 0.02, 0.4):
        if t > 0:
            rollout.simulator.AdvanceTo(t + 1e-4)  # the update at t has happened
        desired = ferl.adder.desired_state_port.Eval(adder_context)
        q_d, v_d = desired[:n], desired[n:]
        control = runner._command(t, np.zeros(n))
        assert np.allclose(control, q_d[order] + runner.kd_over_kp * v_d[order], atol=1e-12)


def test_the_capture_step_commands_are_the_drake_diagrams():
    """The capture-step reference (feedback: footholds and, with step timing, the gait's
    clock move with the trunk's velocity): fed the plant states that Drake's closed loop
    went through, pushed, MuJoCo's control updates give the Drake adder's desired state at
    every update, memory and clock carried as Drake carries them. Drake's update at t_k
    reads the state after the plant's step from t_k (its plant steps first); the state at
    t_k itself gives other targets (the last assertion)."""
    import dataclasses

    from drake_ferl.config import CaptureStepConfig
    from drake_ferl.systems.pusher import Push

    base = Scenario()
    capture = CaptureStepConfig(enabled=True, timing_gain=2.0, max_speedup=0.5)
    scenario = dataclasses.replace(
        base, control=dataclasses.replace(base.control, capture_step=capture))
    ferl = build_closed_loop(scenario, None)
    rollout = Rollout(ferl)
    rollout.reset(np.random.default_rng(0), [Push(1.0, 0.005, (120.0, 0.0, 0.0))])
    plant_context = ferl.plant.GetMyContextFromRoot(rollout.context)
    adder_context = ferl.adder.GetMyContextFromRoot(rollout.context)
    runner = sim2sim.MujocoEpisodes(scenario)
    n, order = ferl.robot.num_joints, runner.actuator_joint
    runner.capture_memory = runner.capture_memory.start()
    moved, misread = 0, runner.capture_memory.start()
    for k in range(100):  # 2 s: the push at 1 s and the steps after it
        t_k = 0.02 * k
        rollout.simulator.AdvanceTo(t_k)
        before = ferl.plant.GetPositionsAndVelocities(plant_context)
        rollout.simulator.AdvanceTo(t_k + 1e-4)  # the update at t_k has happened
        state = ferl.plant.GetPositionsAndVelocities(plant_context)  # after the plant step
        desired = ferl.adder.desired_state_port.Eval(adder_context)
        control = runner._command(t_k, np.zeros(n), state)
        np.testing.assert_allclose(control, desired[:n][order]
                                   + runner.kd_over_kp * desired[n:][order], atol=1e-12)
        misread = runner.capture(t_k, before, misread)[3]
        q_time_based = ferl.gait.joint_reference(t_k)
        moved += not np.allclose(desired[:n], q_time_based, atol=1e-6)
    clock = ferl.reference.gait_clock(ferl.reference.GetMyContextFromRoot(rollout.context))
    assert clock > 2.0 + 0.02  # it stepped sooner
    assert moved > 10  # and its footholds moved: the comparison is not of the time-based gait
    assert np.abs(misread.offsets - runner.capture_memory.offsets).max() > 1e-4


def test_both_engines_run_the_same_seeds_with_evaluates_keys(tmp_path, capsys):
    out = tmp_path / "s.json"
    assert sim2sim.main([str(WALKER), "--episodes", "1", "--json", str(out)]) == 0
    data = json.loads(out.read_text())["policies"]["ferl_walk_w0.2"]
    drake, mj = data["drake"], data["mujoco"]
    assert [e["seed"] for e in drake["episodes"]] == [e["seed"] for e in mj["episodes"]] == [1000]
    keys = {"survival_time", "fell", "distance_x", "lateral_drift", "mean_vx", "return"}
    assert keys <= set(drake["episodes"][0]) and keys <= set(mj["episodes"][0])
    assert mj["settings"]["engine"] == "mujoco"
    assert mj["episodes"][0]["distance_x"] > 0.1  # it walks forward in MuJoCo too, for a while
    assert "mujoco" in capsys.readouterr().out


def test_bad_input_exits_2(tmp_path, capsys):
    out = tmp_path / "s.json"
    assert sim2sim.main(["--reference-only", "--engine", "bullet", "--json", str(out)]) == 2
    assert "--engine bullet: unknown" in capsys.readouterr().err
    assert sim2sim.main([str(tmp_path / "none"), "--json", str(out)]) == 2
    assert "does not exist" in capsys.readouterr().err and not out.exists()
    assert sim2sim.main(["--reference-only", "--substeps", "0", "--json", str(out)]) == 2
    assert "--substeps must be >= 1, got 0" in capsys.readouterr().err and not out.exists()


def test_the_reference_alone_walks_in_mujoco_at_its_default_step():
    """At 0.05 ms (the default, 100 MuJoCo steps per Drake plant step) the reference gait alone,
    which walks in Drake, stays up for 6 s in MuJoCo too: the two engines agree on the
    feedforward gait before any policy is compared."""
    from drake_ferl.evaluate import reference_scenario
    from drake_ferl.rollout import UNSCORED

    runner = sim2sim.MujocoEpisodes(reference_scenario(None))
    assert runner.substeps == sim2sim.DEFAULT_SUBSTEPS == 100
    assert runner.model.opt.timestep == pytest.approx(0.00005)
    result = runner.run(6.0, np.random.default_rng(0), [], UNSCORED)
    assert not result["fell"] and result["survival_time"] == pytest.approx(6.0)
    assert result["distance_x"] > 0.3  # it walks forward, not in place


def test_the_fast_gait_falls_in_mujoco_at_1_ms_and_walks_at_the_default_step():
    """MuJoCo's step, not the robot model, decides the fast gait's fate there: alone, it falls
    at 1 ms (after 1.7-4.5 s from seeds 1000-1004) and walks 25 s from all five at 0.25 ms
    and finer (analysis/sim2sim/step_convergence/); Drake walks it 25 s from all five."""
    from drake_ferl.evaluate import reference_scenario
    from drake_ferl.rollout import UNSCORED

    scenario = reference_scenario(Path(sim2sim.__file__).parent / "configs" / "gait_fast.yaml")
    coarse = sim2sim.MujocoEpisodes(scenario, substeps=5).run(
        5.0, np.random.default_rng(1000), [], UNSCORED)
    assert coarse["fell"] and coarse["survival_time"] < 5.0
    fine = sim2sim.MujocoEpisodes(scenario).run(5.0, np.random.default_rng(1000), [], UNSCORED)
    assert not fine["fell"] and fine["distance_x"] > 0.8  # near its plan's 0.267 m/s


def test_mujoco_reads_the_servo_effort_in_joint_order(runner):
    """``_effort_fraction``: MuJoCo's actuator force, |clamp(kp (ctrl - q) - kd v)| / effort
    by hand from Drake's gains, put in our joint order; and a servo_effort episode charges
    its saturated steps."""
    from drake_ferl.config import EnvConfig
    from drake_ferl.mujoco_model import servo_gains
    from drake_ferl.rollout import episode_rules

    rules = episode_rules(EnvConfig(reward="servo_effort"), runner.scenario.sim)
    result = runner.run(0.4, np.random.default_rng(0), [], rules)
    assert "saturation" in result["reward_terms"] and result["reward_terms"]["saturation"] <= 0
    gains = servo_gains(runner.ferl.plant, runner.ferl.model)
    # from none to 0.3 rad off: the larger offsets saturate
    runner.data.ctrl[:] = runner.data.qpos[runner.actuator_qpos] + np.linspace(0.0, 0.3, 10)
    mujoco.mj_forward(runner.model, runner.data)
    q, v = runner.data.qpos[runner.actuator_qpos], runner.data.qvel[runner.actuator_dof]
    fraction = runner._effort_fraction()
    names = runner.ferl.robot.joint_names
    for k, joint in enumerate(runner.actuator_joint):
        g = gains[names[joint]]
        u = np.clip(g.kp * (runner.data.ctrl[k] - q[k]) - g.kd * v[k], -g.effort, g.effort)
        assert fraction[joint] == pytest.approx(abs(u) / g.effort, abs=1e-9)
    assert np.any(fraction >= 0.99) and np.any(fraction < 0.99)


def test_mujoco_leaves_the_steps_near_a_push_uncharged():
    """The saturation grace in MuJoCo as in the env: a walker that saturates in every step
    (the full span, its sign flipped in every control step) is charged for fewer steps with
    a 0.2 s grace after a push at 0 s, and for none when the grace covers the episode."""
    from drake_ferl.config import EnvConfig
    from drake_ferl.rollout import episode_rules
    from drake_ferl.systems.pusher import Push

    calls = []

    def flipping(obs: np.ndarray) -> np.ndarray:  # called once per control step
        calls.append(None)
        return (-1.0) ** len(calls) * np.ones(10)

    runner = sim2sim.MujocoEpisodes(Scenario(), flipping)
    pushes = [Push(0.0, 0.005, (20.0, 0.0, 0.0))]
    charged = {}
    for grace in (0.0, 0.2, 1.0):
        rules = episode_rules(EnvConfig(reward="servo_effort", saturation_grace=grace),
                              runner.scenario.sim)
        calls.clear()
        result = runner.run(0.4, np.random.default_rng(0), pushes, rules)
        charged[grace] = result["reward_terms"]["saturation"]
    assert charged[0.0] < charged[0.2] < charged[1.0] == 0.0
