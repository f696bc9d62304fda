"""The Gymnasium env: both env checkers, determinism, Table III rewards, episode ends."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

import drake_ferl  # noqa: F401  (registers the env ids)
from drake_ferl.config import PerturbationConfig, Scenario
from drake_ferl.env import KHR3HVEnv
from drake_ferl.rewards import paper_stairs, paper_walk
from drake_ferl.rollout import reward_state, trunk_state


@pytest.fixture(scope="module")
def env():
    # Through gymnasium.make, so that the env has a spec (the checker re-makes it per render mode).
    return gym.make("drake_ferl/KHR3HV-Walk-v0", weight=0.2).unwrapped


def test_gymnasium_make_with_options():
    env = gym.make("drake_ferl/KHR3HV-Walk-v0", weight=0.2)
    assert env.unwrapped.scenario.control.weight == 0.2
    stairs = gym.make("drake_ferl/KHR3HV-Stairs-v0", weight=0.4, reference=True)
    assert stairs.unwrapped.scenario.sim.terrain == "stairs"
    assert stairs.unwrapped.config.task == "stairs"


def test_gymnasium_env_checker_passes_without_warnings(env):
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
    assert [str(w.message) for w in caught] == []


def test_sb3_env_checker_passes_without_warnings(env):
    from stable_baselines3.common.env_checker import check_env

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, warn=True)
    assert [str(w.message) for w in caught] == []


def test_same_seed_same_rollout():
    def rollout(seed):
        env = KHR3HVEnv(weight=0.3, perturbation=True)
        obs, _ = env.reset(seed=seed)
        actions = np.random.default_rng(7).uniform(-0.3, 0.3, (40, 10))
        out = [obs]
        for a in actions:
            obs, reward, terminated, truncated, _ = env.step(a)
            out.append(np.append(obs, reward))
            if terminated or truncated:
                break
        return out, env.pushes

    a, pushes_a = rollout(3)
    b, pushes_b = rollout(3)
    c, pushes_c = rollout(4)
    assert pushes_a == pushes_b and pushes_a != pushes_c
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0])  # the initial joint noise differs


def _pose_trunk(env, rpy_deg, velocity, position):
    plant, context = env.ferl.plant, env.ferl.plant.GetMyMutableContextFromRoot(env._context)
    X = RigidTransform(RollPitchYaw(np.radians(rpy_deg)), position)
    plant.SetFreeBodyPose(context, env.ferl.trunk(), X)
    v = plant.GetVelocities(context)
    start = env.ferl.trunk().floating_velocities_start_in_v()
    v[start:start + 6] = [0, 0, 0, *velocity]
    plant.SetVelocities(context, v)
    return trunk_state(env.ferl, env._context)


def test_walking_reward_matches_table_three_by_hand(env):
    env.reset(seed=0)
    state = _pose_trunk(env, (10.0, -5.0, 20.0), (0.5, 0.1, 0.0), (1.0, 0.2, 0.21))
    terms = paper_walk(reward_state(state, target_speed=0.3))
    # r_l = 1; r_s = -0.01 (10 + 5 + 20) deg; r_a = 3 exp(-|0.5 - 0.3|) = 2.456192...
    assert terms["alive"] == 1.0
    assert terms["stability"] == pytest.approx(-0.35, abs=1e-9)
    assert terms["velocity"] == pytest.approx(2.4561922592339458, abs=1e-9)
    assert sum(terms.values()) == pytest.approx(3.1061922592339458, abs=1e-9)


def test_stairs_reward_matches_table_three_by_hand(env):
    env.reset(seed=0)
    state = _pose_trunk(env, (0.0, 30.0, -2.0), (0.1, 0.0, 0.05), (0.8, 0.0, 0.26))
    terms = paper_stairs(reward_state(state, target_speed=0.3))
    # r_l = -2; r_s = -0.32; r_a = exp(-0.2) + height 0.26 + forward 0.8
    assert terms == pytest.approx({"alive": -2.0, "stability": -0.32,
                                   "velocity": 0.8187307530779818, "height": 0.26,
                                   "forward": 0.8}, abs=1e-9)


def test_stairs_progress_variant_adds_the_climb_rate_by_hand(env):
    from drake_ferl.rewards import PROGRESS_GAIN, stairs_progress

    env.reset(seed=0)
    state = _pose_trunk(env, (0.0, 30.0, -2.0), (0.1, 0.0, 0.05), (0.8, 0.0, 0.26))
    terms = stairs_progress(reward_state(state, target_speed=0.3))
    # Table III's five terms unchanged, and 3 (0.1 + 0.05) m/s
    assert PROGRESS_GAIN == 3.0
    assert terms == pytest.approx({"alive": -2.0, "stability": -0.32,
                                   "velocity": 0.8187307530779818, "height": 0.26,
                                   "forward": 0.8, "progress": 0.45}, abs=1e-9)


def test_step_reports_named_terms_that_sum_to_the_reward(env):
    env.reset(seed=1)
    _, reward, _, _, info = env.step(np.zeros(10))
    assert set(info["reward_terms"]) == {"alive", "stability", "velocity"}
    assert reward == pytest.approx(sum(info["reward_terms"].values()))
    assert info["time"] == pytest.approx(0.02)


def test_a_fall_terminates():
    env = KHR3HVEnv(weight=1.0)
    env.reset(seed=0)
    action = np.tile([1.0, -1.0, 1.0, 1.0, 1.0], 2)
    for _ in range(200):
        _, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert terminated and not truncated and info["fell"]
    assert info["time"] < 4.0
    assert "fall" not in info["reward_terms"]  # walking: r_l = +1, a fall already forgoes it


def _fall_on_stairs(**env_options):
    env = KHR3HVEnv(task="stairs", weight=1.0, **env_options)
    env.reset(seed=0)
    action = np.tile([1.0, -1.0, 1.0, 1.0, 1.0], 2)
    for step in range(1, 201):
        _, reward, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            return step, reward, terminated, info
    raise AssertionError("no fall in 4 s")


def test_a_fall_on_the_stairs_pays_the_living_cost_it_cuts_off():
    step, reward, terminated, info = _fall_on_stairs()
    assert terminated and info["fell"] and not info["reached_goal"]
    left = round(25.0 / 0.02) - step  # steps of the 25 s episode the fall cut off
    assert info["reward_terms"]["fall"] == pytest.approx(-2.0 * left)
    assert reward == pytest.approx(sum(info["reward_terms"].values()))


def test_table_three_literally_charges_no_fall():
    from drake_ferl.config import EnvConfig

    step, reward, _, info = _fall_on_stairs(
        env_config=EnvConfig(task="stairs", charge_falls=False))
    assert info["fell"] and "fall" not in info["reward_terms"]
    assert reward == pytest.approx(sum(info["reward_terms"].values())) and reward > -5.0


def test_fall_charge_by_hand():
    from drake_ferl.rewards import fall_charge

    assert fall_charge({"alive": -2.0, "height": 0.2}, 100) == {"fall": -200.0}
    assert fall_charge({"alive": 1.0}, 100) == {}  # walking
    assert fall_charge({"alive": -2.0}, 0) == {}  # the fall was the episode's last step
    assert fall_charge({"alive": -2.0}, 300, cap=100) == {"fall": -200.0}
    assert fall_charge({"alive": -2.0}, 30, cap=100) == {"fall": -60.0}


def test_a_capped_fall_charge_in_the_env_and_the_evaluation():
    """The reference alone falls on the 15 mm stairs within 4 s: the env (any action at
    w = 0) and evaluate's rollout charge the same capped fall and sum the same return."""
    from drake_ferl.config import EnvConfig
    from drake_ferl.config_io import ConfigError
    from drake_ferl.evaluate import evaluate_episodes, reference_scenario, scenario_for_task

    config = EnvConfig(task="stairs", fall_charge_cap=100)
    scenario = scenario_for_task(reference_scenario(), "stairs")
    env = KHR3HVEnv(scenario=scenario, env_config=config)
    env.reset(seed=0)
    total, terminated, steps = 0.0, False, 0
    while not terminated:
        _, reward, terminated, truncated, info = env.step(np.ones(10))
        total, steps = total + reward, steps + 1
        assert not truncated
    assert info["fell"] and round(25.0 / 0.02) - steps > 100  # more cut off than the cap
    assert info["reward_terms"]["fall"] == pytest.approx(-200.0)
    (episode,) = evaluate_episodes(scenario, config, episodes=1, seed=0)["episodes"]
    assert episode["reward_terms"]["fall"] == pytest.approx(-200.0)
    assert episode["return"] == pytest.approx(total, rel=1e-6)
    with pytest.raises(ConfigError, match="fall_charge_cap must be >= 1 step or null, got 0"):
        EnvConfig(fall_charge_cap=0)


def test_time_limit_truncates_not_terminates():
    env = KHR3HVEnv(weight=0.2, episode_seconds=0.1)
    env.reset(seed=0)
    ends = [env.step(np.zeros(10))[2:4] for _ in range(5)]
    assert ends[:4] == [(False, False)] * 4
    assert ends[4] == (False, True)


def test_default_episode_is_the_papers_25_seconds(env):
    assert env.config.episode_seconds == 25.0
    assert round(env.config.episode_seconds / 0.005) == 5000


class FailingSimulator:
    """A simulator whose every step fails, as SAP's does when it cannot converge."""

    def __init__(self, real) -> None:
        self.real = real

    def AdvanceTo(self, t):  # noqa: N802 (Drake's name)
        raise RuntimeError("SAP did not converge\n(and pages of detail)")

    def get_mutable_context(self):
        return self.real.get_mutable_context()


def test_simulator_failure_truncates_with_a_flag(env):
    env.reset(seed=0)
    real = env._simulator
    env._simulator = FailingSimulator(real)
    try:
        obs, reward, terminated, truncated, info = env.step(np.zeros(10))
    finally:
        env._simulator = real
    assert truncated and not terminated and reward == 0.0
    assert info["simulator_error"] == "SAP did not converge"  # its first line
    assert obs.shape == (20,)
    assert {"x", "y", "vx", "time", "reward_terms"} <= set(info)  # what training reads


def test_simulator_failure_does_not_crash_the_training_monitor():
    from stable_baselines3.common.monitor import Monitor

    env = KHR3HVEnv(weight=0.2)
    monitored = Monitor(env, info_keywords=("x",))
    monitored.reset(seed=0)
    env._simulator = FailingSimulator(env._simulator)
    *_, truncated, info = monitored.step(np.zeros(10))
    assert truncated and "x" in info["episode"]


def test_pushes_once_per_cycle_within_the_papers_range():
    env = KHR3HVEnv(weight=0.2, perturbation=True)
    env.reset(seed=5)
    pushes = env.pushes
    period = env.scenario.gait.period
    cycles_in_episode = 25.0 / period  # 36.2 for the default 0.69 s cycle
    assert len(pushes) in (int(cycles_in_episode), int(cycles_in_episode) + 1)  # those before 25 s
    cycles = [int(p.time // period) for p in pushes]
    assert len(set(cycles)) == len(cycles)  # one per cycle
    for p in pushes:
        force = np.array(p.force)
        assert np.count_nonzero(force) == 1  # along one world axis
        assert 10.0 <= np.abs(force).max() <= 300.0
        assert p.duration == 0.005 and p.impulse == pytest.approx(np.abs(force).max() * 0.005)


def test_the_default_schedule_draws_as_the_papers_always_did():
    """The schedule's variants leave the paper's draws alone: the same generator gives the
    pushes of the original loop (per cycle: moment, sign, force, axis among x, y, z), so every
    seeded evaluation scores the episodes it always did."""
    from drake_ferl.env import sample_pushes

    period, seconds = 0.69, 25.0
    pushes = sample_pushes(np.random.default_rng(11), PerturbationConfig(enabled=True),
                           period, seconds)
    rng = np.random.default_rng(11)
    expected = []
    for cycle in range(int(np.ceil(seconds / period))):
        t = (cycle + rng.uniform()) * period
        if t >= seconds:
            continue
        # The loop's ``force[axis] = sign * magnitude`` evaluates its right side first.
        sign, magnitude, axis = rng.choice([-1.0, 1.0]), rng.uniform(10, 300), rng.integers(3)
        expected.append((t, axis, sign * magnitude))
    assert len(pushes) == len(expected)
    for push, (t, axis, force) in zip(pushes, expected, strict=True):
        assert push.time == pytest.approx(t)
        assert push.force[axis] == pytest.approx(force)


def test_a_narrowed_schedule_pushes_only_along_its_axes_and_cycles():
    from drake_ferl.env import sample_pushes

    period = 0.69
    config = PerturbationConfig(enabled=True, axes="xy", every_cycles=3)
    pushes = sample_pushes(np.random.default_rng(3), config, period, 25.0)
    cycles = [int(p.time // period) for p in pushes]
    # Cycles 0, 3, ..., 33, and 36 if its moment falls before 25 s (it starts at 24.84 s).
    assert cycles[:12] == list(range(0, 36, 3)) and cycles[12:] in ([], [36])
    assert all(p.force[2] == 0.0 and np.count_nonzero(p.force) == 1 for p in pushes)
    assert {int(np.flatnonzero(p.force)[0]) for p in pushes} == {0, 1}


def test_calm_episodes_have_no_push_and_the_rest_the_papers_draws():
    """calm_fraction: each episode first draws whether it is calm (and only then); a pushed
    episode's schedule is the paper's schedule drawn from the generator after that draw."""
    from drake_ferl.env import sample_pushes

    period, calm = 0.69, PerturbationConfig(enabled=True, calm_fraction=0.3)
    schedules = [sample_pushes(np.random.default_rng(seed), calm, period, 5.0)
                 for seed in range(400)]
    calm_share = np.mean([not s for s in schedules])
    assert calm_share == pytest.approx(0.3, abs=0.07)  # 400 draws: sd 0.023
    for seed, schedule in enumerate(schedules[:40]):
        rng = np.random.default_rng(seed)
        if rng.uniform() < 0.3:
            assert schedule == []
        else:
            assert schedule == sample_pushes(rng, PerturbationConfig(enabled=True), period, 5.0)


@pytest.mark.parametrize(("changes", "message"), [
    ({"axes": ""}, "axes must be distinct letters of xyz, got ''"),
    ({"axes": "xw"}, "axes must be distinct letters of xyz, got 'xw'"),
    ({"axes": "xx"}, "axes must be distinct letters of xyz, got 'xx'"),
    ({"every_cycles": 0}, "every_cycles must be >= 1, got 0"),
    ({"calm_fraction": 1.0}, "calm_fraction must be in \\[0, 1\\), got 1.0"),
    ({"calm_fraction": -0.1}, "got -0.1"),
])
def test_bad_schedule_variants_are_named(changes, message):
    from drake_ferl.config_io import ConfigError

    with pytest.raises(ConfigError, match=message):
        PerturbationConfig(**changes)


def test_push_ceiling_changes_from_the_next_reset():
    from drake_ferl.config_io import ConfigError

    env = KHR3HVEnv(weight=0.2, perturbation=True)
    env.set_push_force_max(40.0)
    env.reset(seed=5)
    forces = [np.abs(np.array(p.force)).max() for p in env.pushes]
    assert 10.0 <= min(forces) and max(forces) <= 40.0 and len(forces) >= 31
    with pytest.raises(ConfigError, match="perturbation on"):
        KHR3HVEnv(weight=0.2).set_push_force_max(40.0)


def _top_of_the_stairs(env: KHR3HVEnv) -> float:
    """Height of the highest step in the env's SceneGraph (Drake's geometry, not our SDF)."""
    from pydrake.geometry import Role

    plant = env.ferl.plant
    inspector = env.ferl.scene_graph.model_inspector()
    model = plant.GetModelInstanceByName("stairs")
    tops = []
    for body in plant.GetBodyIndices(model):
        frame = plant.GetBodyFrameIdOrThrow(body)
        for geometry in inspector.GetGeometries(frame, Role.kProximity):
            z = inspector.GetPoseInFrame(geometry).translation()[2]
            tops.append(z + inspector.GetShape(geometry).height() / 2)
    return max(tops)


def test_stairs_rise_changes_from_the_next_reset():
    from drake_ferl.config_io import ConfigError

    env = KHR3HVEnv(task="stairs", weight=0.2)
    env.reset(seed=0)
    assert _top_of_the_stairs(env) == pytest.approx(5 * 0.015)
    env.step(np.zeros(10))
    env.set_stairs_rise(0.005)
    _, _, _, _, info = env.step(np.zeros(10))  # the running episode keeps its stairs
    assert info["time"] == pytest.approx(0.04) and _top_of_the_stairs(env) == pytest.approx(0.075)
    env.reset(seed=0)
    assert _top_of_the_stairs(env) == pytest.approx(5 * 0.005)
    assert env.scenario.sim.stairs.rise == 0.005
    _, _, _, _, info = env.step(np.zeros(10))
    assert info["time"] == pytest.approx(0.02)
    with pytest.raises(ConfigError, match="stairs.rise must be > 0 m, got -0.01"):
        env.set_stairs_rise(-0.01)
    with pytest.raises(ConfigError, match="needs the stairs task"):
        KHR3HVEnv(weight=0.2).set_stairs_rise(0.005)


def test_plain_rl_and_phase_options():
    from drake_ferl.config_io import ConfigError

    env = KHR3HVEnv(reference=False)
    assert env.ferl.reference is None  # plain RL has no reference gait
    obs, _ = env.reset(seed=0)
    assert obs.shape == (20,)
    assert KHR3HVEnv(include_phase=True).reset(seed=0)[0].shape == (22,)
    with pytest.raises(ConfigError, match="phase observation needs the reference"):
        KHR3HVEnv(reference=False, include_phase=True)


def test_bad_options_are_named():
    from drake_ferl.config_io import ConfigError

    with pytest.raises(ConfigError, match="weight must be in"):
        KHR3HVEnv(weight=1.5)
    with pytest.raises(ConfigError, match="unknown task 'swim'"):
        KHR3HVEnv(task="swim")
    with pytest.raises(ConfigError, match="unknown reward variant"):
        KHR3HVEnv(reward="fast")
    with pytest.raises(ConfigError, match="render_mode"):
        KHR3HVEnv(render_mode="rgb_array")


def test_straight_variant_adds_heading_and_lateral_terms_by_hand(env):
    from drake_ferl.rewards import straight_walk

    env.reset(seed=0)
    state = _pose_trunk(env, (10.0, -5.0, 20.0), (0.5, 0.1, 0.0), (1.0, 0.2, 0.21))
    terms = straight_walk(reward_state(state, target_speed=0.3))
    assert terms["heading"] == pytest.approx(-10.0 * np.radians(20.0), abs=1e-9)
    assert terms["lateral_velocity"] == pytest.approx(-0.1, abs=1e-9)
    assert terms["stability"] == pytest.approx(-0.35, abs=1e-9)  # Table III's terms unchanged


@pytest.mark.parametrize("perturbation", [PerturbationConfig(force_max=50.0), {"force_max": 50.0}])
def test_push_settings_without_enabled_warn_that_nothing_pushes(perturbation):
    with pytest.warns(UserWarning, match="sets force_max but not enabled=True"):
        env = KHR3HVEnv(perturbation=perturbation)
    assert env.reset(seed=0)[1]["pushes"] == []


def test_a_simulator_failure_ends_a_rollout_the_same_way():
    from drake_ferl.diagram import build_closed_loop
    from drake_ferl.rollout import Rollout

    rollout = Rollout(build_closed_loop(Scenario(), None, include_pusher=False))
    rollout.reset(np.random.default_rng(0))
    rollout.simulator = FailingSimulator(rollout.simulator)
    result = rollout.run(1.0, stop_on_fall=True)
    assert result.simulator_error == "SAP did not converge" and not result.fell
    assert result.summary()["simulator_error"] == "SAP did not converge"


def test_servo_effort_variant_charges_a_saturated_step_by_hand(env):
    from drake_ferl.config import EnvConfig
    from drake_ferl.config_io import ConfigError
    from drake_ferl.rewards import SATURATED, reward_function, servo_effort_walk

    env.reset(seed=0)
    state = _pose_trunk(env, (10.0, -5.0, 20.0), (0.5, 0.1, 0.0), (1.0, 0.2, 0.21))
    below = np.full(10, 0.98)
    at_limit = below.copy()
    at_limit[7] = 1.0
    assert SATURATED == 0.99 and EnvConfig().saturation_cost == 1.0
    free = servo_effort_walk(reward_state(state, 0.3, below), cost=1.0)
    charged = servo_effort_walk(reward_state(state, 0.3, at_limit), cost=1.0)
    assert free["saturation"] == 0.0 and charged["saturation"] == -1.0
    # Table III's terms unchanged (test_walking_reward_matches_table_three_by_hand's numbers)
    assert charged["stability"] == pytest.approx(-0.35, abs=1e-9)
    assert charged["velocity"] == pytest.approx(2.4561922592339458, abs=1e-9)
    with pytest.raises(ValueError, match="needs the joint torques"):
        servo_effort_walk(reward_state(state, 0.3), cost=1.0)
    # env.saturation_cost sets the cost
    reward = reward_function("servo_effort", "walk", 4.0)
    assert reward(reward_state(state, 0.3, at_limit))["saturation"] == -4.0
    with pytest.raises(ConfigError, match="needs env.saturation_cost"):
        reward_function("servo_effort", "walk")
    with pytest.raises(ConfigError, match="env.saturation_cost must be >= 0, got -1"):
        EnvConfig(saturation_cost=-1.0)


def test_a_pushed_step_is_not_charged_for_saturation():
    """env.saturation_grace: the steps that overlap [push time, push time + grace) are not
    charged (the windows by hand), and the rest are, with Table III's terms unchanged."""
    from drake_ferl.config import EnvConfig
    from drake_ferl.config_io import ConfigError
    from drake_ferl.rewards import servo_effort_walk
    from drake_ferl.systems.pusher import Push

    env = KHR3HVEnv(weight=0.2, env_config=EnvConfig(reward="servo_effort",
                                                     saturation_grace=0.11))
    env.reset(seed=2)
    env._pushes = [Push(0.5, 0.005, (50.0, 0.0, 0.0))]  # the grace's schedule only
    windows = {round(t0, 2): env._pushed_within_grace(t0, t0 + 0.02)
               for t0 in np.arange(0.44, 0.68, 0.02)}
    assert [t0 for t0, pushed in windows.items() if pushed] == [0.5, 0.52, 0.54, 0.56, 0.58,
                                                                0.6]
    assert not KHR3HVEnv(weight=0.2)._pushed_within_grace(0.5, 0.52)  # grace 0: never
    # the full span each way saturates a servo: free while pushed, charged after
    env._pushes = [Push(0.0, 0.005, (50.0, 0.0, 0.0))]
    terms = [env.step((-1) ** k * np.ones(10))[4]["reward_terms"] for k in range(9)]
    assert [t["saturation"] for t in terms] == [0.0] * 6 + [-1.0] * 3  # up to 0.12 s
    state = _pose_trunk(env, (10.0, -5.0, 20.0), (0.5, 0.1, 0.0), (1.0, 0.2, 0.21))
    pushed = servo_effort_walk(reward_state(state, 0.3, np.ones(10), pushed=True), cost=4.0)
    charged = servo_effort_walk(reward_state(state, 0.3, np.ones(10)), cost=4.0)
    assert pushed["saturation"] == 0.0 and charged["saturation"] == -4.0
    assert {k: v for k, v in pushed.items() if k != "saturation"} == {
        k: v for k, v in charged.items() if k != "saturation"}
    with pytest.raises(ConfigError, match="env.saturation_grace must be >= 0 s, got -0.1"):
        EnvConfig(saturation_grace=-0.1)


def _servo_pd_by_hand(ferl, root) -> np.ndarray:
    """Drake's joint PD, |clamp(kp (q_d - q) + kd (v_d - v), +-effort)| / effort, joint by
    joint, from the actuators' gains and the adder's desired state. The discrete plant's PD
    is implicit: the torque of its last step is the PD at the state that step ended in."""
    plant = ferl.plant
    context = plant.GetMyContextFromRoot(root)
    actuators = {plant.get_joint_actuator(i).joint().name(): plant.get_joint_actuator(i)
                 for i in plant.GetJointActuatorIndices()}
    q, v = plant.GetPositions(context), plant.GetVelocities(context)
    desired = ferl.adder.desired_state_port.Eval(ferl.adder.GetMyContextFromRoot(root))
    out = []
    for k, name in enumerate(ferl.robot.joint_names):
        joint, actuator = plant.GetJointByName(name, ferl.model), actuators[name]
        gains, limit = actuator.get_controller_gains(), actuator.effort_limit()
        u = (gains.p * (desired[k] - q[joint.position_start()])
             + gains.d * (desired[10 + k] - v[joint.velocity_start()]))
        out.append(abs(float(np.clip(u, -limit, limit))) / limit)
    return np.array(out)


def test_effort_fraction_is_the_clamped_pd_torque_by_hand():
    from drake_ferl.rewards import SATURATED, reads_effort
    from drake_ferl.rollout import effort_fraction

    by_hand = KHR3HVEnv(weight=0.2, reward="servo_effort")
    assert reads_effort(by_hand._rules.reward) and not reads_effort(paper_walk)
    rewarded = KHR3HVEnv(weight=0.2, reward="servo_effort")
    plain = KHR3HVEnv(weight=0.2)  # one AdvanceTo per control step
    for env in (by_hand, rewarded, plain):
        env.reset(seed=2)
        env.step(np.zeros(10))
    # the full action span (which saturates some servos), plant step by plant step by hand
    by_hand._action_value.GetMutableData().get_mutable_value().SetFromVector(np.ones(10))
    t0, h = by_hand._context.get_time(), by_hand.scenario.sim.time_step
    largest = np.zeros(10)
    for k in range(1, 5):
        by_hand._simulator.AdvanceTo(t0 + k * h)
        fraction = effort_fraction(by_hand.ferl, by_hand._context)
        if k == 1:  # the plant step at t0 still acts on the zero action's command
            assert fraction.max() < 0.1
        else:
            np.testing.assert_allclose(
                fraction, _servo_pd_by_hand(by_hand.ferl, by_hand._context),
                rtol=1e-9, atol=1e-12)
        largest = np.maximum(largest, fraction)
    _, _, _, _, info = rewarded.step(np.ones(10))
    plain.step(np.ones(10))
    assert by_hand._context.get_time() == pytest.approx(rewarded._context.get_time())
    states = [env.ferl.plant.GetPositionsAndVelocities(
        env.ferl.plant.GetMyContextFromRoot(env._context)) for env in (by_hand, rewarded, plain)]
    np.testing.assert_array_equal(states[0], states[1])  # the same plant steps ...
    np.testing.assert_array_equal(states[1], states[2])  # ... as one AdvanceTo takes
    assert bool(np.any(largest >= SATURATED))
    assert info["reward_terms"]["saturation"] == -1.0
    assert set(info["reward_terms"]) == {"alive", "stability", "velocity", "saturation"}


def test_the_saturation_term_reads_every_plant_step():
    """The zero action after the full span the other way: the servos saturate in the plant
    steps after the command changes, and not at the control step's end."""
    from drake_ferl.rewards import SATURATED
    from drake_ferl.rollout import advance_reading_effort, effort_fraction

    env = KHR3HVEnv(weight=0.2, reward="servo_effort")
    env.reset(seed=2)
    env.step(-np.ones(10))
    env._action_value.GetMutableData().get_mutable_value().SetFromVector(np.zeros(10))
    t_next = env._context.get_time() + env.control_period
    largest = advance_reading_effort(env.ferl, env._simulator, t_next)
    last = effort_fraction(env.ferl, env._context)
    assert env._context.get_time() == pytest.approx(t_next)
    assert np.all(largest >= last) and np.sum(largest >= SATURATED) >= 3
    assert last.max() < 0.5


def test_evaluate_leaves_the_steps_near_a_push_uncharged_as_the_env_does():
    """``evaluate`` scores a servo_effort run with its saturation grace: a walker that
    saturates (alternating full-span actions) under pushes gets the env's return, step for
    step, with the grace and without it; and the grace changes that return."""
    import dataclasses

    from drake_ferl.config import EnvConfig, PerturbationConfig
    from drake_ferl.evaluate import evaluate_episodes, reference_scenario

    scenario = reference_scenario()
    scenario = dataclasses.replace(scenario,
                                   control=dataclasses.replace(scenario.control, weight=0.2))
    action = np.array([1.0, -1.0] * 5)
    saturation = {}
    for grace in (0.0, 0.4):
        config = EnvConfig(reward="servo_effort", saturation_grace=grace, episode_seconds=3.0,
                           perturbation=PerturbationConfig(enabled=True, force_min=100.0,
                                                           force_max=175.0))
        env = KHR3HVEnv(scenario=scenario, env_config=config)
        env.reset(seed=3)
        total, charged, done = 0.0, 0.0, False
        while not done:
            _, reward, terminated, truncated, info = env.step(action)
            total, done = total + reward, terminated or truncated
            charged += info["reward_terms"]["saturation"]
        (episode,) = evaluate_episodes(scenario, config, policy=lambda obs: action,
                                       episodes=1, seed=3)["episodes"]
        assert episode["return"] == pytest.approx(total, rel=1e-9)
        assert episode["reward_terms"]["saturation"] == pytest.approx(charged)
        saturation[grace] = charged
    assert saturation[0.0] < saturation[0.4] <= 0.0  # the pushed steps went free
