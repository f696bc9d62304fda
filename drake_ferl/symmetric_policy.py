"""A left-right symmetric PPO policy (``ppo.symmetric_policy``, a variant beyond the paper).

The shipped push walker recovers from a hard backward push in one quarter of its stride and
its mirror image in the opposite quarter (analysis/pushes/symmetry/): what it learned with one
leg it did not learn with the other. A policy that is symmetric by construction,

    mean(o) = (f(o) + M_a f(M_o o)) / 2,    V(o) = (V_f(o) + V_f(M_o o)) / 2,

shares every lesson between the legs (``drake_ferl.mirror`` gives M_o and M_a). Its log std is
the mean of the per-joint log std and its mirror's, so left and right explore alike.

The networks see normalised observations. The mirror is applied in that space, which is exact
only when the normalisation statistics are themselves symmetric (mean_i = s_i mean_p(i), var_i =
var_p(i) for the signed permutation (p, s)): ``symmetrized_statistics`` makes them so, and a
symmetric run keeps them fixed (``train.warm_start``). Then normalising the mirror of o gives
the mirror of o normalised, clip included, and the policy read from the safe files
(``policy_io.load_policy``) acts exactly as it trained.
"""

from __future__ import annotations

import numpy as np
import torch as th
from stable_baselines3.common.distributions import DiagGaussianDistribution
from stable_baselines3.common.policies import ActorCriticPolicy

from drake_ferl.mirror import SignedPermutation

MirrorSpec = tuple[list[int], list[float]]  # (source, sign): a SignedPermutation as plain data


def mirror_spec(mirror: SignedPermutation) -> MirrorSpec:
    """A mirror map as lists, for SB3's saved policy arguments."""
    return [int(i) for i in mirror.source], [float(s) for s in mirror.sign]


def symmetrized_statistics(mean: np.ndarray, var: np.ndarray, mirror: SignedPermutation
                           ) -> tuple[np.ndarray, np.ndarray]:
    """Mean and variance of the observations and their mirror images, pooled half and half."""
    mirrored_mean, mirrored_var = mirror(mean), np.asarray(var)[mirror.source]
    pooled_mean = 0.5 * (mean + mirrored_mean)
    pooled_var = 0.5 * (var + mirrored_var) + 0.25 * np.square(mean - mirrored_mean)
    return pooled_mean, pooled_var


class SymmetricActorCriticPolicy(ActorCriticPolicy):
    """SB3's MlpPolicy averaged with its own mirror image (module docstring). The weights are an
    MlpPolicy's, so a plain run's files warm-start it and its ``policy.pt`` reads as one."""

    def __init__(self, *args, observation_mirror: MirrorSpec, action_mirror: MirrorSpec,
                 **kwargs) -> None:
        self.observation_mirror = observation_mirror
        self.action_mirror = action_mirror
        super().__init__(*args, **kwargs)
        if not isinstance(self.action_dist, DiagGaussianDistribution):
            raise ValueError("a symmetric policy needs a Box action space (Gaussian actions)")
        for name, (source, sign) in (("obs", observation_mirror), ("act", action_mirror)):
            self.register_buffer(f"_{name}_source", th.as_tensor(source, dtype=th.long),
                                 persistent=False)
            self.register_buffer(f"_{name}_sign", th.as_tensor(sign, dtype=th.float32),
                                 persistent=False)

    def _get_constructor_parameters(self) -> dict:
        return {**super()._get_constructor_parameters(),
                "observation_mirror": self.observation_mirror, "action_mirror": self.action_mirror}

    # --- the mirror ---------------------------------------------------------------------------
    def _with_mirrored(self, obs: th.Tensor) -> th.Tensor:
        """The batch followed by its mirror images (normalised observations)."""
        features = self.extract_features(obs)
        return th.cat([features, features[:, self._obs_source] * self._obs_sign])

    def _mirror_actions(self, actions: th.Tensor) -> th.Tensor:
        return actions[:, self._act_source] * self._act_sign

    def symmetric_log_std(self) -> th.Tensor:
        """The per-joint log std that the actions are drawn with: symmetric."""
        return 0.5 * (self.log_std + self.log_std[self._act_source])

    def mean_actions(self, obs: th.Tensor) -> th.Tensor:
        """The symmetric mean action of a batch of normalised observations."""
        mean = self.action_net(self.mlp_extractor.forward_actor(self._with_mirrored(obs)))
        n = obs.shape[0]
        return 0.5 * (mean[:n] + self._mirror_actions(mean[n:]))

    def _symmetric_values(self, latent_vf: th.Tensor, n: int) -> th.Tensor:
        values = self.value_net(latent_vf)
        return 0.5 * (values[:n] + values[n:])

    def _distribution(self, mean: th.Tensor) -> DiagGaussianDistribution:
        return self.action_dist.proba_distribution(mean, self.symmetric_log_std())

    # --- ActorCriticPolicy's entry points ------------------------------------------------------
    def forward(self, obs: th.Tensor, deterministic: bool = False):
        values, distribution = self._values_and_distribution(obs)
        actions = distribution.get_actions(deterministic=deterministic)
        log_prob = distribution.log_prob(actions)
        return actions.reshape((-1, *self.action_space.shape)), values, log_prob

    def evaluate_actions(self, obs: th.Tensor, actions: th.Tensor):
        values, distribution = self._values_and_distribution(obs)
        return values, distribution.log_prob(actions), distribution.entropy()

    def get_distribution(self, obs: th.Tensor) -> DiagGaussianDistribution:
        return self._distribution(self.mean_actions(obs))

    def predict_values(self, obs: th.Tensor) -> th.Tensor:
        latent_vf = self.mlp_extractor.forward_critic(self._with_mirrored(obs))
        return self._symmetric_values(latent_vf, obs.shape[0])

    def _values_and_distribution(self, obs: th.Tensor):
        latent_pi, latent_vf = self.mlp_extractor(self._with_mirrored(obs))
        n = obs.shape[0]
        mean = self.action_net(latent_pi)
        mean = 0.5 * (mean[:n] + self._mirror_actions(mean[n:]))
        return self._symmetric_values(latent_vf, n), self._distribution(mean)
