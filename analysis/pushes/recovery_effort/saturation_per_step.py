"""How often a walker's servos saturate per control step, as the servo_effort reward sees it
(issue 18): the share of control steps with a servo at 99 % of its torque limit at the step's
end, and in any of its plant steps (what the reward charges), walking flat and under the
paper's pushes to 100 N, with Gaussian exploration noise of each std given (action units,
white, added to the deterministic action and clipped). Episodes of 5 s (``EPISODES`` of
them, seeds 3000 up: used by no training, selection or test).

Usage: python analysis/pushes/recovery_effort/saturation_per_step.py POLICY_FOLDER STD...
"""
import dataclasses
import sys

import numpy as np

from drake_ferl.config import EnvConfig
from drake_ferl.config_io import from_dict
from drake_ferl.env import KHR3HVEnv
from drake_ferl.policy_io import load_policy, read_run_config
from drake_ferl.rewards import SATURATED
from drake_ferl.rollout import effort_fraction

EPISODES = 4
folder, stds = sys.argv[1], [float(s) for s in sys.argv[2:]]
policy = load_policy(folder)
trained = from_dict(EnvConfig, read_run_config(folder)["env"], "env")
rng = np.random.default_rng(0)
for std in stds:
    for pushed in (False, True):
        pushes = dataclasses.replace(trained.perturbation, enabled=pushed, force_max=100.0)
        env = KHR3HVEnv(scenario=policy.scenario, env_config=dataclasses.replace(
            trained, reward="servo_effort", episode_seconds=5.0, perturbation=pushes))
        at_end = anywhere = steps = falls = 0
        for seed in range(3000, 3000 + EPISODES):
            obs, _ = env.reset(seed=seed)
            while True:
                action = np.clip(policy.act(obs) + std * rng.standard_normal(10), -1.0, 1.0)
                obs, _, terminated, truncated, info = env.step(action)
                at_end += bool(np.any(effort_fraction(env.ferl, env._context) >= SATURATED))
                anywhere += info["reward_terms"]["saturation"] < 0
                steps += 1
                if terminated or truncated:
                    falls += terminated
                    break
        print(f"std {std:<5} {'pushed to 100 N' if pushed else 'flat           '}: saturated at "
              f"the step's end {at_end / steps:.1%}, in any plant step {anywhere / steps:.1%} "
              f"of {steps} control steps; {falls} of {EPISODES} episodes fell", flush=True)
