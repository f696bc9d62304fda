"""Load a trained policy from a run folder, with its saved observation normalisation.

A run folder holds ``config.yaml`` (the resolved configuration, with a ``scenario`` section
and an ``env`` section), ``model.zip`` (an SB3 PPO model) and ``vecnormalize.pkl`` (the
VecNormalize statistics saved next to it). Evaluating without those statistics is the most
common SB3 evaluation bug, so a folder without them is refused.
"""

from __future__ import annotations

import dataclasses
import pickle
from collections.abc import Callable
from pathlib import Path

import numpy as np
import yaml

from drake_ferl.cli import UsageError
from drake_ferl.config import ConfigError, Scenario, from_dict
from drake_ferl.systems.observer import observation_size

CONFIG_FILE = "config.yaml"
MODEL_FILE = "model.zip"
NORMALIZATION_FILE = "vecnormalize.pkl"


@dataclasses.dataclass
class ObservationNormalizer:
    """SB3 VecNormalize's observation transform: clip((obs - mean) / sqrt(var + eps))."""

    mean: np.ndarray
    var: np.ndarray
    clip: float
    epsilon: float

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return np.clip((obs - self.mean) / np.sqrt(self.var + self.epsilon), -self.clip, self.clip)

    @classmethod
    def load(cls, path: Path) -> ObservationNormalizer:
        try:
            with open(path, "rb") as handle:
                vec_normalize = pickle.load(handle)
            rms = vec_normalize.obs_rms
            return cls(np.asarray(rms.mean, dtype=float), np.asarray(rms.var, dtype=float),
                       float(vec_normalize.clip_obs), float(vec_normalize.epsilon))
        except Exception as error:  # pickle raises many types on a corrupt file
            raise UsageError(f"normalisation file {path} is unreadable: {error}") from None


@dataclasses.dataclass
class LoadedPolicy:
    """A policy ready for the PolicySystem, and the scenario it was trained in."""

    act: Callable[[np.ndarray], np.ndarray]
    scenario: Scenario
    include_phase: bool
    num_observations: int
    run_dir: Path
    model_path: Path


def normalization_path_for(model_path: Path) -> Path:
    """``model.zip`` -> ``vecnormalize.pkl``; ``model_<steps>.zip`` -> ``vecnormalize_<steps>.pkl``."""
    stem = model_path.stem
    suffix = stem[len("model"):] if stem.startswith("model") else f"_{stem}"
    return model_path.with_name(f"{Path(NORMALIZATION_FILE).stem}{suffix}.pkl")


def read_run_config(run_dir: Path) -> dict:
    path = Path(run_dir) / CONFIG_FILE
    if not path.is_file():
        raise UsageError(f"run folder {run_dir} has no {CONFIG_FILE}")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise UsageError(f"{path} is not valid YAML: {error}") from None
    if not isinstance(data, dict) or "scenario" not in data:
        raise UsageError(f"{path} has no 'scenario' section")
    return data


def load_policy(run_dir: str | Path, model_path: str | Path | None = None) -> LoadedPolicy:
    """Load ``model.zip`` (or ``model_path``) and its normalisation from ``run_dir``."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise UsageError(f"run folder {run_dir} does not exist")
    data = read_run_config(run_dir)
    try:
        scenario = from_dict(Scenario, data["scenario"], "scenario")
    except ConfigError as error:
        raise UsageError(f"{run_dir / CONFIG_FILE}: {error}") from None
    include_phase = bool((data.get("env") or {}).get("include_phase", False))
    model_path = Path(model_path) if model_path else run_dir / MODEL_FILE
    normalization_path = normalization_path_for(model_path)
    if not model_path.is_file():
        raise UsageError(f"run folder {run_dir} has no model {model_path.name}")
    if not normalization_path.is_file():
        raise UsageError(f"run folder {run_dir} has no observation normalisation "
                         f"{normalization_path.name} next to {model_path.name}")
    from stable_baselines3 import PPO

    try:
        model = PPO.load(model_path, device="cpu")
    except Exception as error:  # zip, pickle and torch errors alike
        raise UsageError(f"model {model_path} is unreadable: {error}") from None
    normalize = ObservationNormalizer.load(normalization_path)
    num_obs = int(np.prod(model.observation_space.shape))
    expected = observation_size(include_phase)
    if num_obs != expected or normalize.mean.shape != (num_obs,):
        raise UsageError(
            f"observation size mismatch in {run_dir}: the model takes {num_obs}, the "
            f"normalisation has {normalize.mean.shape[0]}, the env gives {expected}")

    def act(obs: np.ndarray) -> np.ndarray:
        action, _ = model.predict(normalize(np.asarray(obs, dtype=np.float32)),
                                  deterministic=True)
        return np.asarray(action, dtype=float)

    return LoadedPolicy(act, scenario, include_phase, num_obs, run_dir, model_path)
