"""Loading a trained policy with its saved observation normalisation."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import make_run_folder

from drake_ferl.cli import UsageError
from drake_ferl.policy_io import load_policy, normalization_path_for


def test_loaded_policy_applies_the_saved_normalisation(tmp_path):
    import pickle

    from stable_baselines3 import PPO

    run = make_run_folder(tmp_path / "run")
    loaded = load_policy(run)
    stats = pickle.loads((run / "vecnormalize.pkl").read_bytes())
    model = PPO.load(run / "model.zip", device="cpu")
    obs = np.linspace(-1.0, 1.0, 20)
    by_hand = np.clip((obs - stats.obs_rms.mean) / np.sqrt(stats.obs_rms.var + stats.epsilon),
                      -stats.clip_obs, stats.clip_obs)
    expected, _ = model.predict(by_hand.astype(np.float32), deterministic=True)
    assert np.allclose(loaded.act(obs), expected, atol=1e-6)
    raw, _ = model.predict(obs.astype(np.float32), deterministic=True)
    assert not np.allclose(raw, expected)  # the normalisation does change the action


def test_checkpoint_names_pair_with_their_statistics(tmp_path):
    assert normalization_path_for(tmp_path / "model.zip").name == "vecnormalize.pkl"
    assert normalization_path_for(tmp_path / "model_000064.zip").name == "vecnormalize_000064.pkl"


@pytest.mark.parametrize(("damage", "message"), [
    (lambda run: (run / "vecnormalize.pkl").unlink(), "no observation normalisation"),
    (lambda run: (run / "model.zip").unlink(), "has no model"),
    (lambda run: (run / "model.zip").write_bytes(b"not a zip"), "unreadable"),
    (lambda run: (run / "vecnormalize.pkl").write_bytes(b"junk"), "unreadable"),
    (lambda run: (run / "config.yaml").unlink(), "no config.yaml"),
    (lambda run: (run / "config.yaml").write_text("scenario: {gait: {period: -1}}"),
     "gait.period must be > 0"),
])
def test_broken_run_folders_are_refused_by_name(tmp_path, damage, message):
    run = make_run_folder(tmp_path / "run")
    damage(run)
    with pytest.raises(UsageError, match=message):
        load_policy(run)


def test_observation_size_mismatch_is_refused(tmp_path):
    run = make_run_folder(tmp_path / "run", num_obs=21)
    with pytest.raises(UsageError, match="observation size mismatch"):
        load_policy(run)


def test_missing_run_folder(tmp_path):
    with pytest.raises(UsageError, match="does not exist"):
        load_policy(tmp_path / "nothing")
