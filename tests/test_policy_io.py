"""Loading a trained policy with its saved observation normalisation, from the safe files only."""

from __future__ import annotations

import os
import pickle
import zipfile

import numpy as np
import pytest
from helpers import make_run_folder

from drake_ferl.policy_files import Actor, Normalizer, RunFolderError
from drake_ferl.policy_io import load_policy, normalization_path_for, safe_files_for


def test_loaded_policy_is_sb3s_deterministic_policy_with_the_saved_normalisation(tmp_path):
    from stable_baselines3 import PPO

    run = make_run_folder(tmp_path / "run")
    loaded = load_policy(run)
    stats = pickle.loads((run / "vecnormalize.pkl").read_bytes())  # our own folder: trusted
    model = PPO.load(run / "model.zip", device="cpu")
    rng = np.random.default_rng(0)
    for obs in rng.normal(0.0, 2.0, size=(50, 20)):
        by_hand = np.clip((obs - stats.obs_rms.mean) / np.sqrt(stats.obs_rms.var + stats.epsilon),
                          -stats.clip_obs, stats.clip_obs)
        expected, _ = model.predict(by_hand.astype(np.float32), deterministic=True)
        np.testing.assert_allclose(loaded.act(obs), expected, atol=1e-5)
    raw, _ = model.predict(obs.astype(np.float32), deterministic=True)
    assert not np.allclose(raw, expected)  # the normalisation does change the action


def test_checkpoint_names_pair_with_their_statistics(tmp_path):
    assert normalization_path_for(tmp_path / "model.zip").name == "vecnormalize.pkl"
    assert normalization_path_for(tmp_path / "model_000064.zip").name == "vecnormalize_000064.pkl"
    assert [p.name for p in safe_files_for(tmp_path / "model.zip")] == [
        "policy.pt", "normalization.json"]
    for name in ("model_000064.zip", "policy_000064.pt"):
        assert [p.name for p in safe_files_for(tmp_path / name)] == [
            "policy_000000064.pt", "normalization_000000064.json"]


@pytest.mark.parametrize(("damage", "message"), [
    (lambda run: (run / "normalization.json").unlink(), "no observation normalisation"),
    (lambda run: (run / "policy.pt").unlink(), "has no policy.pt.*convert_run"),
    (lambda run: (run / "policy.pt").write_bytes(b"not a torch file"), "unreadable"),
    (lambda run: (run / "normalization.json").write_text("{junk"), "unreadable"),
    (lambda run: (run / "normalization.json").write_text('{"mean": [1], "var": [-1], "count": 1,'
                                                         ' "clip": 10, "epsilon": 1e-8}'),
     "var >= 0"),
    (lambda run: (run / "config.yaml").unlink(), "no config.yaml"),
    (lambda run: (run / "config.yaml").write_text("scenario: {gait: {period: -1}}"),
     "gait.period must be > 0"),
])
def test_broken_run_folders_are_refused_by_name(tmp_path, damage, message):
    run = make_run_folder(tmp_path / "run")
    damage(run)
    with pytest.raises(RunFolderError, match=message):
        load_policy(run)


def test_observation_size_mismatch_is_refused(tmp_path):
    run = make_run_folder(tmp_path / "run", num_obs=21)
    with pytest.raises(RunFolderError, match="observation size mismatch"):
        load_policy(run)


def test_a_checkpoint_that_does_not_exist_is_named_as_missing(tmp_path):
    run = make_run_folder(tmp_path / "run")
    missing = run / "checkpoints" / "model_000122880.zip"
    with pytest.raises(RunFolderError, match=f"checkpoint {missing} does not exist"):
        load_policy(run, missing)


def test_missing_run_folder(tmp_path):
    with pytest.raises(RunFolderError, match="does not exist"):
        load_policy(tmp_path / "nothing")


class Planted:
    """Unpickling this makes a folder: the proof that a loader ran code from a file."""

    def __init__(self, marker) -> None:
        self.marker = str(marker)

    def __reduce__(self):
        return os.mkdir, (self.marker,)


def plant(run, marker) -> None:
    """Replace the run folder's pickles (SB3's model.zip entries, vecnormalize.pkl) with ones
    that make ``marker`` when unpickled."""
    payload = pickle.dumps(Planted(marker))
    (run / "vecnormalize.pkl").write_bytes(payload)
    with zipfile.ZipFile(run / "model.zip", "w") as archive:
        archive.writestr("data", '{"policy_class": {":serialized:": "'
                         + __import__("base64").b64encode(payload).decode() + '"}}')
        archive.writestr("policy.pth", payload)


def test_the_planted_pickles_do_run_code_when_unpickled(tmp_path):
    """The check that the next tests can fail: SB3's full load does run the planted code."""
    from stable_baselines3 import PPO

    run = make_run_folder(tmp_path / "run")
    marker = tmp_path / "ran"
    plant(run, marker)
    with pytest.raises(Exception):  # noqa: B017 (whatever it raises after the code ran)
        PPO.load(run / "model.zip", device="cpu")
    assert marker.exists()


@pytest.mark.parametrize("command", ["evaluate", "play", "montecarlo", "push_ceiling",
                                     "gait_quality", "promote"])
def test_no_command_that_runs_a_policy_unpickles_the_run_folder(tmp_path, command):
    import importlib

    run = make_run_folder(tmp_path / "run")
    (run / "checkpoints").mkdir()
    for name in ("policy.pt", "normalization.json"):  # one checkpoint, for promote
        stem, dot, ext = name.partition(".")
        (run / "checkpoints" / f"{stem}_000000064{dot}{ext}").write_bytes((run / name).read_bytes())
    marker = tmp_path / "ran"
    plant(run, marker)
    (run / "checkpoints" / "model_000000064.zip").write_bytes((run / "model.zip").read_bytes())
    (run / "checkpoints" / "vecnormalize_000000064.pkl").write_bytes(pickle.dumps(Planted(marker)))
    out = tmp_path / "out"
    argv = {"evaluate": [str(run), "--episodes", "1"],
            "play": ["--policy", str(run), "--seconds", "0.2"],
            "montecarlo": [str(run), "--trials", "1", "--horizon", "0.2", "--out", str(out)],
            "push_ceiling": [str(run), "--episodes", "1", "--ceilings", "10", "--out", str(out)],
            "gait_quality": [str(run), "--seconds", "2", "--frames", "1", "--html-seconds", "0.2",
                             "--out", str(out)],
            "promote": [str(run), "--out", str(out), "--episodes", "1"]}[command]
    module = importlib.import_module(f"drake_ferl.{command}")
    module.main(argv)
    assert not marker.exists()


def test_a_planted_policy_file_is_refused_unread(tmp_path):
    run = make_run_folder(tmp_path / "run")
    marker = tmp_path / "ran"
    import torch

    torch.save({"weights": Planted(marker)}, run / "policy.pt")
    with pytest.raises(RunFolderError, match="unreadable"):
        load_policy(run)
    assert not marker.exists()


def test_actor_checks_its_layers_chain(tmp_path):
    state = {"mlp_extractor.policy_net.0.weight": np.zeros((8, 20)),
             "mlp_extractor.policy_net.0.bias": np.zeros(8),
             "action_net.weight": np.zeros((10, 7)), "action_net.bias": np.zeros(10)}
    with pytest.raises(RunFolderError, match="do not chain"):
        Actor.from_state_dict(state)
    del state["action_net.bias"]
    with pytest.raises(RunFolderError, match="action_net.bias"):
        Actor.from_state_dict(state)


def test_normalizer_round_trips_through_json(tmp_path):
    normalizer = Normalizer(np.arange(3.0), np.ones(3) * 2, 7.0, 10.0, 1e-8)
    path = tmp_path / "n.json"
    path.write_text(normalizer.to_json())
    loaded = Normalizer.load(path)
    obs = np.array([5.0, -40.0, 2.0])
    np.testing.assert_array_equal(loaded(obs), normalizer(obs))
