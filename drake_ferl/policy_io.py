"""Load a trained policy from a run folder, with its saved observation normalisation,
without unpickling anything.

A run folder holds ``config.yaml`` (the resolved configuration, with a ``scenario`` section
and an ``env`` section), SB3's ``model.zip`` and ``vecnormalize.pkl`` (pickles: for
``train --resume`` and ``--init-from`` only), and the safe pair that every command which only
runs a policy reads: ``policy.pt`` (the actor's weights, read with ``weights_only=True``) and
``normalization.json`` (see ``drake_ferl.policy_files``). Evaluating without the statistics
is the most common SB3 evaluation bug, so a folder without them is refused.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import yaml

from drake_ferl.config import Scenario
from drake_ferl.config_io import ConfigError, from_dict
from drake_ferl.policy_files import Actor, Normalizer, RunFolderError, policy_paths
from drake_ferl.systems.observer import observation_size

if TYPE_CHECKING:
    from drake_ferl.mirror import SignedPermutation

CONFIG_FILE = "config.yaml"
MODEL_FILE = "model.zip"
NORMALIZATION_FILE = "vecnormalize.pkl"


@dataclasses.dataclass
class LoadedPolicy:
    """A policy ready for the PolicySystem, and the scenario it was trained in."""

    act: Callable[[np.ndarray], np.ndarray]
    scenario: Scenario
    include_phase: bool
    num_observations: int
    run_dir: Path
    model_path: Path  # the policy file read
    actor: Actor
    normalizer: Normalizer
    # (observation mirror, action mirror) of a symmetric policy (ppo.symmetric_policy), whose
    # action is the mean of the actor's at o and mirrored at the mirror of o; None otherwise
    mirror: tuple[SignedPermutation, SignedPermutation] | None = None


def normalization_path_for(model_path: Path) -> Path:
    """``model.zip`` -> ``vecnormalize.pkl``; ``model_<steps>.zip`` -> ``vecnormalize_<steps>.pkl``."""
    stem = model_path.stem
    suffix = stem[len("model"):] if stem.startswith("model") else f"_{stem}"
    return model_path.with_name(f"{Path(NORMALIZATION_FILE).stem}{suffix}.pkl")


def checkpoint_steps(path: Path) -> int | None:
    """The env steps in a numbered checkpoint's name (``model_000409600.zip``,
    ``policy_000409600.pt``, ...); None for the folder's latest model."""
    tail = Path(path).stem.rpartition("_")[2]
    return int(tail) if tail.isdigit() and "_" in Path(path).stem else None


def safe_files_for(model_path: Path) -> tuple[Path, Path]:
    """The policy and statistics files that stand for an SB3 model file (or a policy file)."""
    return policy_paths(Path(model_path).parent, checkpoint_steps(model_path))


def read_run_config(run_dir: Path) -> dict:
    path = Path(run_dir) / CONFIG_FILE
    if not path.is_file():
        raise RunFolderError(f"run folder {run_dir} has no {CONFIG_FILE}")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise RunFolderError(f"{path} is not valid YAML: {error}") from None
    if not isinstance(data, dict) or "scenario" not in data:
        raise RunFolderError(f"{path} has no 'scenario' section")
    return data


def load_policy(run_dir: str | Path, model_path: str | Path | None = None) -> LoadedPolicy:
    """The policy of ``run_dir`` (or of its checkpoint ``model_path``: an SB3 ``model_*.zip``
    name or a ``policy_*.pt``), read from the safe files only."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise RunFolderError(f"run folder {run_dir} does not exist")
    data = read_run_config(run_dir)
    try:
        scenario = from_dict(Scenario, data["scenario"], "scenario")
    except ConfigError as error:
        raise RunFolderError(f"{run_dir / CONFIG_FILE}: {error}") from None
    include_phase = bool((data.get("env") or {}).get("include_phase", False))
    policy_path, statistics_path = safe_files_for(Path(model_path) if model_path
                                                  else run_dir / MODEL_FILE)
    if model_path is not None and not Path(model_path).is_file() and not policy_path.is_file():
        raise RunFolderError(f"checkpoint {model_path} does not exist")
    if not policy_path.is_file():
        raise RunFolderError(
            f"run folder {run_dir} has no {policy_path.name}: it was written before policies "
            f"were saved safely. If you trust the folder (its SB3 pickles run code when "
            f"opened), convert it with: python -m drake_ferl.convert_run {run_dir}")
    if not statistics_path.is_file():
        raise RunFolderError(f"run folder {run_dir} has no observation normalisation "
                             f"{statistics_path.name} next to {policy_path.name}")
    actor = Actor.load(policy_path)
    normalize = Normalizer.load(statistics_path)
    num_obs = actor.num_observations
    expected = observation_size(include_phase)
    if num_obs != expected or normalize.mean.shape != (num_obs,):
        raise RunFolderError(
            f"observation size mismatch in {run_dir}: the policy takes {num_obs}, the "
            f"normalisation has {normalize.mean.shape[0]}, the env gives {expected}")

    mirror = None
    if bool((data.get("ppo") or {}).get("symmetric_policy", False)):
        from drake_ferl.mirror import joint_mirror, observation_mirror
        from drake_ferl.robot import load_robot

        robot = load_robot(scenario.sim.sdf_path)
        mirror = observation_mirror(robot, include_phase), joint_mirror(robot)

    def act(obs: np.ndarray) -> np.ndarray:
        obs = np.asarray(obs, dtype=np.float32)
        if mirror is None:
            return np.asarray(actor(normalize(obs)), dtype=float)
        observation_mirror_map, action_mirror_map = mirror
        mean = 0.5 * (actor.mean(normalize(obs))
                      + action_mirror_map(actor.mean(normalize(observation_mirror_map(obs)))))
        return np.clip(np.asarray(mean, dtype=float), -1.0, 1.0)

    return LoadedPolicy(act, scenario, include_phase, num_obs, run_dir, policy_path, actor,
                        normalize, mirror)
