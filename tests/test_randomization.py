"""Domain randomisation (EnvConfig.randomization): the draws, their effect on the Drake
diagram (read back from the plant, SceneGraph and the actuators), the latency, and that an
env without it is unchanged."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from drake_ferl.config import EnvConfig, RandomizationConfig
from drake_ferl.config_io import ConfigError, from_dict
from drake_ferl.env import KHR3HVEnv
from drake_ferl.randomization import EpisodeDomain, sample_domain

FIXED = RandomizationConfig(enabled=True, ground_friction_scale=(0.5, 0.5),
                            trunk_mass_scale=(1.2, 1.2), trunk_com_offset=0.0,
                            servo_kp_scale=(0.75, 0.75), servo_kd_scale=(1.5, 1.5),
                            latency_probability=0.0)


def _env(randomization: RandomizationConfig, episode_seconds: float = 2.0) -> KHR3HVEnv:
    return KHR3HVEnv(env_config=EnvConfig(randomization=randomization,
                                          episode_seconds=episode_seconds))


def test_draws_are_reproducible_and_inside_their_ranges():
    config = RandomizationConfig(enabled=True)
    draws = [sample_domain(np.random.default_rng(seed), config, 10) for seed in range(200)]
    again = sample_domain(np.random.default_rng(7), config, 10)
    assert again == draws[7]
    for name in ("ground_friction_scale", "trunk_mass_scale"):
        values = [getattr(d, name) for d in draws]
        low, high = getattr(config, name)
        assert low <= min(values) and max(values) <= high and max(values) - min(values) > 0.5 * (high - low)
    kp = np.array([d.servo_kp_scale for d in draws])
    low, high = config.servo_kp_scale
    assert kp.shape == (200, 10) and low <= kp.min() <= kp.max() <= high
    offsets = np.abs(np.array([d.trunk_com_offset for d in draws]))
    assert offsets.max() <= config.trunk_com_offset
    late = np.mean([d.latency_steps for d in draws])
    assert 0.4 < late < 0.6  # probability 0.5


def test_the_episode_runs_on_the_drawn_model():
    """Read back from the diagram: the trunk's mass and centre of mass in the plant's context,
    the servo gains on the actuators, the ground's friction in SceneGraph's context."""
    env = _env(dataclasses.replace(FIXED, trunk_com_offset=0.004))
    _, info = env.reset(seed=3)
    ferl, context = env.ferl, env._context
    plant_context = ferl.plant.GetMyContextFromRoot(context)
    trunk = ferl.trunk()
    assert trunk.get_mass(plant_context) == pytest.approx(1.2 * trunk.default_mass())
    offset = np.asarray(info["domain"]["trunk_com_offset"])
    assert np.abs(offset).max() <= 0.004
    com = trunk.CalcCenterOfMassInBodyFrame(plant_context)
    assert np.allclose(com, trunk.default_com() + offset, atol=1e-12)
    for index in ferl.plant.GetJointActuatorIndices(ferl.model):
        gains = ferl.plant.get_joint_actuator(index).get_controller_gains()
        assert (gains.p, gains.d) == pytest.approx((0.75 * 20.0, 1.5 * 0.18))  # the SDF's 20, 0.18
    query = ferl.scene_graph.get_query_output_port().Eval(
        ferl.scene_graph.GetMyContextFromRoot(context))
    grounds = env._randomizer.terrain
    assert len(grounds) == 1
    friction = query.inspector().GetProximityProperties(grounds[0]).GetProperty(
        "material", "coulomb_friction")
    assert (friction.static_friction(), friction.dynamic_friction()) == pytest.approx((0.45, 0.4))
    env.close()


def test_the_nominal_draw_gives_the_unrandomised_episode():
    """Randomisation with every range at the model's value walks exactly as the plain env
    (after the extra draws, the same states): nothing else changes."""
    plain = _env(RandomizationConfig())
    nominal = _env(RandomizationConfig(enabled=True, ground_friction_scale=(1, 1),
                                       trunk_mass_scale=(1, 1), trunk_com_offset=0.0,
                                       servo_kp_scale=(1, 1), servo_kd_scale=(1, 1),
                                       latency_probability=0.0))
    obs_a, _ = plain.reset(seed=5)
    obs_b, info = nominal.reset(seed=5)
    assert info["domain"] == dataclasses.asdict(EpisodeDomain.nominal(10))
    assert np.array_equal(obs_a, obs_b)
    action = np.full(10, 0.3)
    for _ in range(25):
        obs_a, *_ = plain.step(action)
        obs_b, *_ = nominal.step(action)
    assert np.array_equal(obs_a, obs_b)


def test_one_step_of_latency_applies_each_action_one_step_late():
    """With latency, stepping a1, a2, ... walks as a plain env stepping 0, a1, a2, ..."""
    late = _env(dataclasses.replace(FIXED, latency_probability=1.0))
    prompt = _env(dataclasses.replace(FIXED, latency_probability=0.0))
    late.reset(seed=2)
    prompt.reset(seed=2)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (20, 10))
    prompt_obs = [prompt.step(a)[0] for a in [np.zeros(10), *actions[:-1]]]
    late_obs = [late.step(a)[0] for a in actions]
    assert np.allclose(late_obs, prompt_obs, atol=0, rtol=0)


def test_randomisation_is_off_by_default_and_bad_ranges_are_named():
    assert not EnvConfig().randomization.enabled
    with pytest.raises(ConfigError, match=r"env\.randomization\.trunk_mass_scale must be \[MIN, MAX\]"):
        from_dict(EnvConfig, {"randomization": {"trunk_mass_scale": [1.2, 0.8]}})
    with pytest.raises(ConfigError, match="latency_probability must be in"):
        RandomizationConfig(latency_probability=1.5)
