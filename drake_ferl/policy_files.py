"""Policy files that load without running any code from them.

SB3's ``model.zip`` (its ``data`` entry) and VecNormalize's ``.pkl`` are pickles: opening one
runs whatever code its author put in it. So beside them every run folder holds

    policy.pt            the policy's weights (SB3's ActorCriticPolicy state dict: actor,
                         critic and log std, tensors only), read with
                         ``torch.load(..., weights_only=True)``; the actor runs the policy,
                         the critic lets ``train --init-from`` warm-start from the folder
    normalization.json   the observation statistics (mean, var, count, clip, epsilon)

(``checkpoints/`` holds ``policy_<steps>.pt`` and ``normalization_<steps>.json`` beside each
numbered SB3 checkpoint), and every command that only runs a policy reads these two files
(``policy_io.load_policy``). The actor is SB3's MlpPolicy actor: ``hidden`` tanh layers then a
linear mean; the deterministic action is that mean, clipped to [-1, 1], as ``predict(...,
deterministic=True)`` gives it.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from pathlib import Path

import numpy as np

from drake_ferl.config_io import atomic_write_text

POLICY_FILE = "policy.pt"
STATISTICS_FILE = "normalization.json"
ACTOR_PREFIXES = ("mlp_extractor.policy_net.", "action_net.")


class RunFolderError(ValueError):
    """A run folder, policy or statistics file that is missing, unreadable or does not fit."""


def policy_paths(folder: Path, steps: int | None = None) -> tuple[Path, Path]:
    """The two safe files of a run folder (``steps``: of a numbered checkpoint)."""
    if steps is None:
        return folder / POLICY_FILE, folder / STATISTICS_FILE
    policy, statistics = Path(POLICY_FILE), Path(STATISTICS_FILE)
    return (folder / f"{policy.stem}_{steps:09d}{policy.suffix}",
            folder / f"{statistics.stem}_{steps:09d}{statistics.suffix}")


def normalize_observation(obs: np.ndarray, mean: np.ndarray, var: np.ndarray, clip: float,
                          epsilon: float, enabled: bool = True) -> np.ndarray:
    """VecNormalize's observation transform, float32 as VecNormalize returns it: the one copy,
    used by training's rollout workers and by the loaded policy alike."""
    if not enabled:
        return np.asarray(obs, dtype=np.float32)
    return np.clip((obs - mean) / np.sqrt(var + epsilon), -clip, clip).astype(np.float32)


@dataclasses.dataclass(frozen=True)
class Normalizer:
    """VecNormalize's observation transform: clip((obs - mean) / sqrt(var + eps), +-clip)."""

    mean: np.ndarray
    var: np.ndarray
    count: float
    clip: float
    epsilon: float
    enabled: bool = True

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return normalize_observation(obs, self.mean, self.var, self.clip, self.epsilon,
                                     self.enabled)

    def to_json(self) -> str:
        return json.dumps({"mean": self.mean.tolist(), "var": self.var.tolist(),
                           "count": self.count, "clip": self.clip, "epsilon": self.epsilon,
                           "enabled": self.enabled}, indent=1) + "\n"

    def apply_to(self, venv) -> None:
        """Set a VecNormalize's observation statistics (and settings) to these."""
        if venv.obs_rms.mean.shape != self.mean.shape:
            raise RunFolderError(f"the statistics are of {self.mean.size} observations, the "
                                 f"env has {venv.obs_rms.mean.size}")
        venv.obs_rms.mean, venv.obs_rms.var = self.mean.copy(), self.var.copy()
        venv.obs_rms.count = self.count
        venv.clip_obs, venv.epsilon = self.clip, self.epsilon

    @classmethod
    def from_vec_normalize(cls, venv) -> Normalizer:
        rms = venv.obs_rms
        return cls(np.array(rms.mean, dtype=float), np.array(rms.var, dtype=float),
                   float(rms.count), float(venv.clip_obs), float(venv.epsilon),
                   bool(venv.norm_obs))

    @classmethod
    def load(cls, path: Path) -> Normalizer:
        try:
            data = json.loads(Path(path).read_text())
            mean = np.asarray(data["mean"], dtype=float)
            var = np.asarray(data["var"], dtype=float)
            fields = (float(data["count"]), float(data["clip"]), float(data["epsilon"]))
            enabled = bool(data.get("enabled", True))
        except (OSError, ValueError, KeyError, TypeError) as error:
            raise RunFolderError(f"statistics file {path} is unreadable: {error}") from None
        if mean.ndim != 1 or var.shape != mean.shape or not np.all(np.isfinite(mean)) \
                or not np.all(var >= 0) or not all(math.isfinite(f) for f in fields):
            raise RunFolderError(f"statistics file {path}: mean and var must be finite "
                                  f"vectors of one length, var >= 0")
        return cls(mean, var, *fields, enabled)


@dataclasses.dataclass(frozen=True)
class Actor:
    """The deterministic actor: ``len(layers) - 1`` tanh layers, then the linear mean."""

    layers: tuple[tuple[np.ndarray, np.ndarray], ...]  # (weight [out, in], bias [out])

    @property
    def num_observations(self) -> int:
        return self.layers[0][0].shape[1]

    @property
    def num_actions(self) -> int:
        return self.layers[-1][0].shape[0]

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Mean action, clipped to [-1, 1], for one normalised observation (or a batch)."""
        return np.clip(self.mean(obs), -1.0, 1.0)

    def mean(self, obs: np.ndarray) -> np.ndarray:
        """The Gaussian's mean before the clip to the action bounds."""
        x = np.asarray(obs, dtype=np.float32)
        for weight, bias in self.layers[:-1]:
            x = np.tanh(x @ weight.T + bias)
        weight, bias = self.layers[-1]
        return x @ weight.T + bias

    @classmethod
    def from_state_dict(cls, state: dict, where: str = "policy") -> Actor:
        """From an SB3 ActorCriticPolicy's state dict (or its actor part)."""
        hidden = sorted({int(k.split(".")[2]) for k in state
                         if k.startswith(ACTOR_PREFIXES[0]) and k.endswith(".weight")})
        names = [f"{ACTOR_PREFIXES[0]}{i}" for i in hidden] + ["action_net"]
        try:
            layers = tuple((np.asarray(state[f"{n}.weight"], dtype=np.float32),
                            np.asarray(state[f"{n}.bias"], dtype=np.float32)) for n in names)
        except KeyError as error:
            raise RunFolderError(f"{where} has no {error.args[0]}") from None
        for (w, b), (w_next, _) in zip(layers, layers[1:] + ((None, None),), strict=True):
            if w.ndim != 2 or b.shape != (w.shape[0],) or (
                    w_next is not None and w_next.shape[1] != w.shape[0]):
                raise RunFolderError(f"{where}: its layers do not chain "
                                      f"({[lw.shape for lw, _ in layers]})")
        return cls(layers)

    @classmethod
    def load(cls, path: Path) -> Actor:
        return cls.from_state_dict({k: v.numpy() for k, v in load_state_dict(path).items()},
                                   str(path))


def load_state_dict(path: Path) -> dict:
    """The tensors of a policy file, read without unpickling any object."""
    import pickle

    import torch

    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except (OSError, RuntimeError, EOFError, pickle.UnpicklingError, ValueError) as error:
        raise RunFolderError(f"policy file {path} is unreadable: {error}") from None
    if not isinstance(state, dict) or not all(isinstance(v, torch.Tensor)
                                              for v in state.values()):
        raise RunFolderError(f"policy file {path} holds a {type(state).__name__}, "
                              f"not a state dict of tensors")
    return state


def save_policy_files(policy, venv, policy_path: Path, statistics_path: Path) -> None:
    """Write SB3 ``policy``'s weights and ``venv``'s statistics, each atomically."""
    import torch

    state = {k: v.detach().cpu().clone() for k, v in policy.state_dict().items()}
    tmp = policy_path.with_name(f".{policy_path.name}.tmp")
    torch.save(state, tmp)
    os.replace(tmp, policy_path)
    atomic_write_text(statistics_path, Normalizer.from_vec_normalize(venv).to_json())
