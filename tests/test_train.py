"""Training through the CLI: a complete run folder, resume after an interrupt, evaluate."""

from __future__ import annotations

import dataclasses
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from helpers import make_run_folder

from drake_ferl import evaluate, train
from drake_ferl.config import GaitConfig, TrainConfig
from drake_ferl.config_io import load_config
from drake_ferl.runs import read_progress
from drake_ferl.training_callbacks import training_callbacks

SMALL = {"ppo": {"buffer_size": 64, "batch_size": 32, "hidden_units": 32, "n_epochs": 2},
         "checkpoint_every": 64}


@pytest.fixture
def small_config(tmp_path) -> Path:
    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(SMALL))
    return path


def test_smoke_run_writes_a_complete_run_folder(tmp_path, small_config):
    run = tmp_path / "run"
    assert train.main(["--timesteps", "64", "--n-envs", "1", "--config", str(small_config),
                       "--run-dir", str(run), "--seed", "3"]) == 0
    for name in ("config.yaml", "command.txt", "git.txt", "model.zip", "vecnormalize.pkl",
                 "progress.csv", "state.json"):
        assert (run / name).is_file(), name
    assert (run / "checkpoints" / "model_000000064.zip").is_file()
    assert (run / "checkpoints" / "vecnormalize_000000064.pkl").is_file()
    assert any((run / "tb").rglob("events.out.tfevents.*"))
    config = load_config(TrainConfig, run / "config.yaml")
    assert config.seed == 3 and config.ppo.buffer_size == 64
    assert config.ppo.learning_rate == 3e-4 and config.ppo.ent_coef == 0.005  # Table I
    header = (run / "progress.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["env_steps", "simulated_seconds", "paper_steps", "wall_seconds"]
    rows = np.genfromtxt(run / "progress.csv", delimiter=",", names=True)
    assert float(rows["env_steps"]) == 64
    assert float(rows["paper_steps"]) == pytest.approx(64 * 0.02 / 0.005)
    assert "--seed 3" in (run / "command.txt").read_text()
    assert json.loads((run / "state.json").read_text())["finished"] is True
    assert np.isnan(float(rows["reached_goal_fraction"]))  # walking has no goal


def test_progress_counts_the_training_episodes_that_reach_the_top(tmp_path):
    """Stairs whose success line lies behind the start: every episode is a success at its
    first step, so the fraction is exactly 1; walking has no goal (nan)."""
    config = tmp_path / "behind.yaml"
    config.write_text(yaml.safe_dump({**SMALL, "scenario": {"sim": {"stairs": {
        "start_x": -1.0, "run": 0.05, "count": 1, "rise": 0.002}}}}))
    run = tmp_path / "run"
    assert train.main(["--task", "stairs", "--timesteps", "64", "--n-envs", "1", "--config",
                       str(config), "--run-dir", str(run)]) == 0
    row = read_progress(run)[-1]
    assert row["episodes"] == 64 and row["reached_goal_fraction"] == 1.0
    assert row["mean_episode_seconds"] == pytest.approx(0.02)
    # Each named reward term's mean per env step: Table III's stairs terms, r_l = -2 per
    # step, and together the return per step (one-step episodes: the mean return)
    terms = {c: v for c, v in row.items() if c.startswith("term_")}
    assert set(terms) == {"term_alive", "term_stability", "term_velocity", "term_height",
                          "term_forward"}
    assert terms["term_alive"] == -2.0
    assert sum(terms.values()) == pytest.approx(row["mean_episode_reward"], abs=1e-5)


def test_table_one_defaults():
    config = TrainConfig()
    assert config.ppo.buffer_size == 20480 and config.n_steps * config.n_envs == 20480
    assert (config.ppo.batch_size, config.ppo.n_epochs, config.ppo.clip_range,
            config.ppo.gae_lambda) == (2048, 4, 0.2, 0.95)
    assert (config.ppo.hidden_layers, config.ppo.hidden_units) == (3, 512)


@pytest.mark.slow  # about 18 s: two worker processes (test_rollout_workers checks them fast)
def test_two_workers_and_evaluate(tmp_path, small_config):
    run = tmp_path / "run"
    assert train.main(["--timesteps", "128", "--n-envs", "2", "--config", str(small_config),
                       "--run-dir", str(run)]) == 0
    out = tmp_path / "eval.json"
    assert evaluate.main([str(run), "--episodes", "2", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert len(data["episodes"]) == 2
    for key in ("seed", "survival_time", "fell", "distance_x", "lateral_drift", "mean_vx",
                "return", "reward_terms"):
        assert key in data["episodes"][0]
        assert key == "seed" or key in data["mean"]
    assert data["episodes"][0]["seed"] != data["episodes"][1]["seed"]
    sweep = tmp_path / "sweep.json"
    assert evaluate.main([str(run), "--checkpoints", "--episodes", "1", "--json", str(sweep)]) == 0
    rows = json.loads(sweep.read_text())["checkpoints"]
    assert [r["env_steps"] for r in rows] == [64, 128]


def test_interrupt_counts_only_trained_steps_and_resume_ends_at_the_budget(tmp_path):
    """SIGTERM in mid-rollout (rollouts of 1,024 steps per env take seconds, updates of the
    tiny network milliseconds) saves the last complete update: the run folder counts the steps
    it trained on, not the cut-off rollout's. The resumed run then ends at the budget, with one
    learning-curve row per update."""
    from stable_baselines3 import PPO

    config = tmp_path / "long_rollouts.yaml"
    config.write_text(yaml.safe_dump({"ppo": {"buffer_size": 2048, "batch_size": 1024,
                                              "hidden_units": 16, "n_epochs": 1},
                                      "checkpoint_every": 2048}))
    run = tmp_path / "run"
    budget = 4 * 2048
    command = [sys.executable, "-m", "drake_ferl.train", "--timesteps", str(budget),
               "--n-envs", "2", "--workers", "2", "--config", str(config), "--run-dir", str(run)]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 300  # generous: under a loaded machine the imports alone take 30 s
    while not (run / "checkpoints" / "model_000002048.zip").exists():
        if process.poll() is not None or time.time() > deadline:
            process.kill()
            _, err = process.communicate()
            pytest.fail(f"no checkpoint at 2048 steps (exit {process.returncode}):\n{err[-3000:]}")
        time.sleep(0.05)
    time.sleep(0.5)  # into the second rollout
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert "--resume" in err
    state = json.loads((run / "state.json").read_text())
    rows_before = read_progress(run)
    assert state["finished"] is False
    assert state["env_steps"] == rows_before[-1]["env_steps"] == 2048
    assert PPO.load(run / "model.zip", device="cpu").num_timesteps == 2048
    assert max(int(p.stem.split("_")[1]) for p in run.glob("checkpoints/model_*.zip")) == 2048

    assert train.main(["--resume", str(run)]) == 0
    state = json.loads((run / "state.json").read_text())
    assert state["finished"] is True and state["env_steps"] == budget
    steps = [row["env_steps"] for row in read_progress(run)]
    assert steps == [2048, 4096, 6144, 8192]  # one row per update, none counted twice
    assert PPO.load(run / "model.zip", device="cpu").num_timesteps == budget
    assert (run / "command.txt").read_text().count("drake_ferl.train") == 2


@pytest.mark.parametrize(("argv", "message"), [
    (["--weight", "1.5"], "--weight must be in [0, 1], got 1.5"),
    (["--timesteps", "0"], "--timesteps must be > 0, got 0"),
    (["--n-envs", "0"], "n_envs must be >= 1, got 0"),
    (["--n-envs", "-3"], "n_envs must be >= 1, got -3"),
    (["--workers", "0"], "workers must be >= 1, got 0"),
    (["--resume", "/nonexistent/run"], "cannot resume /nonexistent/run"),
    (["--config", "/nonexistent.yaml"], "config file /nonexistent.yaml does not exist"),
])
def test_train_bad_arguments_exit_2(argv, message, capsys, tmp_path):
    run = tmp_path / "run"
    assert train.main([*argv, "--run-dir", str(run)]) == 2
    assert message in capsys.readouterr().err
    assert not run.exists()  # no run folder is left behind


def test_unknown_task_exits_2():
    with pytest.raises(SystemExit) as exit_info:
        train.main(["--task", "swim"])
    assert exit_info.value.code == 2


def test_existing_run_folder_needs_force(tmp_path, small_config, capsys):
    run = tmp_path / "run"
    run.mkdir()
    (run / "keep.txt").write_text("precious")
    argv = ["--timesteps", "64", "--n-envs", "1", "--config", str(small_config), "--run-dir",
            str(run)]
    assert train.main(argv) == 2
    assert "already exists; pass --force" in capsys.readouterr().err
    assert (run / "keep.txt").read_text() == "precious"
    assert train.main([*argv, "--force"]) == 0
    assert not (run / "keep.txt").exists()


def test_evaluate_bad_input_exits_2(tmp_path, capsys):
    run = make_run_folder(tmp_path / "run")
    (run / "policy.pt").write_bytes(b"corrupt")
    assert evaluate.main([str(run), "--episodes", "1"]) == 2
    assert "unreadable" in capsys.readouterr().err
    mismatch = make_run_folder(tmp_path / "mismatch", num_obs=23)
    assert evaluate.main([str(mismatch), "--episodes", "1"]) == 2
    assert "observation size mismatch" in capsys.readouterr().err
    assert evaluate.main([str(tmp_path / "none")]) == 2
    assert evaluate.main(["--reference-only", "--episodes", "0"]) == 2


def test_evaluate_reference_only(tmp_path):
    out = tmp_path / "ref.json"
    assert evaluate.main(["--reference-only", "--episodes", "1", "--json", str(out)]) == 0
    assert json.loads(out.read_text())["settings"]["weight"] == 0.0


def test_evaluate_on_lower_stairs(tmp_path, capsys):
    """The reference alone climbs all five steps of 2 mm (it falls on the first of 15 mm)."""
    out = tmp_path / "low.json"
    assert evaluate.main(["--reference-only", "--task", "stairs", "--rise", "0.002",
                          "--episodes", "1", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["settings"]["stairs_rise"] == 0.002
    (episode,) = data["episodes"]
    assert episode["reached_top"] and episode["steps_climbed"] == 5 and not episode["fell"]
    assert evaluate.main(["--reference-only", "--rise", "0.002"]) == 2
    assert "--rise 0.002 needs the stairs task (this evaluation is on walk)" in (
        capsys.readouterr().err)
    assert evaluate.main(["--reference-only", "--task", "stairs", "--rise", "-1"]) == 2
    assert "--rise: stairs.rise must be > 0 m, got -1.0" in capsys.readouterr().err


def test_evaluate_force_range(tmp_path, capsys):
    out = tmp_path / "ref.json"
    assert evaluate.main(["--reference-only", "--episodes", "1", "--force-range", "20", "40",
                          "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    pushes = data["settings"]["perturbation"]
    assert pushes["enabled"] and (pushes["force_min"], pushes["force_max"]) == (20.0, 40.0)
    episode = data["episodes"][0]
    # every push is 20-40 N for 5 ms: 0.1-0.2 N s each, one per gait cycle of the 25 s (the
    # last, partial cycle's push falls inside the episode or after it)
    assert 0.1 * episode["pushes"] <= episode["impulse_total"] <= 0.2 * episode["pushes"]
    cycles = 25.0 / GaitConfig().period
    assert episode["pushes"] in (int(cycles), int(cycles) + 1)
    assert evaluate.main(["--reference-only", "--force-range", "300", "10"]) == 2
    assert "force_min <= force_max" in capsys.readouterr().err


def test_warm_start_copies_the_weights_and_statistics(tmp_path, small_config):
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    source = tmp_path / "source"
    assert train.main(["--timesteps", "64", "--n-envs", "1", "--config", str(small_config),
                       "--run-dir", str(source)]) == 0
    config = train.resolve_config(train._parser().parse_args(
        ["--config", str(small_config), "--n-envs", "1", "--perturb",
         "--init-from", str(source)]))
    venv, model = train.warm_start(config, tmp_path / "target")
    try:
        expected = PPO.load(source / "model.zip", device="cpu").policy.state_dict()
        for name, value in model.policy.state_dict().items():
            assert np.array_equal(value.numpy(), expected[name].numpy()), name
        saved = VecNormalize.load(str(source / "vecnormalize.pkl"), venv.venv)
        assert np.array_equal(venv.obs_rms.mean, saved.obs_rms.mean)
        assert venv.training
        assert config.env.perturbation.enabled  # the new run's own task, not the source's
    finally:
        venv.close()


def test_warm_start_into_another_weight_keeps_the_corrections(tmp_path, small_config):
    """From w = 0.2 into w = 0.4: the mean correction w * a on any observation and its spread
    start out as the source's, so a warm start with more authority does not double them."""
    import torch
    from stable_baselines3 import PPO

    source = tmp_path / "source"
    assert train.main(["--timesteps", "64", "--n-envs", "1", "--config", str(small_config),
                       "--run-dir", str(source)]) == 0
    config = train.resolve_config(train._parser().parse_args(
        ["--config", str(small_config), "--n-envs", "1", "--weight", "0.4",
         "--init-from", str(source)]))
    venv, model = train.warm_start(config, tmp_path / "target")
    venv.close()
    old = PPO.load(source / "model.zip", device="cpu").policy
    obs = torch.as_tensor(np.random.default_rng(0).normal(size=(5, old.observation_space.shape[0])),
                          dtype=torch.float32)
    with torch.no_grad():
        old_dist, new_dist = old.get_distribution(obs), model.policy.get_distribution(obs)
        old_mean, new_mean = old_dist.distribution.mean, new_dist.distribution.mean
        old_std, new_std = old_dist.distribution.stddev, new_dist.distribution.stddev
    assert not torch.allclose(old_mean, torch.zeros_like(old_mean))
    assert torch.allclose(0.4 * new_mean, 0.2 * old_mean, atol=1e-6)
    assert torch.allclose(0.4 * new_std, 0.2 * old_std, atol=1e-6)
    hidden = "mlp_extractor.policy_net.0.weight"  # the rest of the network is copied as it is
    assert torch.equal(model.policy.state_dict()[hidden], old.state_dict()[hidden])


def test_warm_start_can_reset_the_exploration_std(tmp_path, small_config, capsys):
    """init_reset_std: the source's weights, but the action std of ppo.log_std_init."""
    import torch
    from stable_baselines3 import PPO

    source = tmp_path / "source"
    assert train.main(["--timesteps", "64", "--n-envs", "1", "--config", str(small_config),
                       "--run-dir", str(source)]) == 0
    config = train.resolve_config(train._parser().parse_args(
        ["--config", str(small_config), "--n-envs", "1", "--init-from", str(source)]))
    config = dataclasses.replace(config, init_reset_std=True,
                                 ppo=dataclasses.replace(config.ppo, log_std_init=-4.0))
    venv, model = train.warm_start(config, tmp_path / "target")
    venv.close()
    old = PPO.load(source / "model.zip", device="cpu").policy.state_dict()
    new = model.policy.state_dict()
    assert not torch.allclose(old["log_std"], new["log_std"])
    assert torch.allclose(new["log_std"], torch.full_like(new["log_std"], -4.0))
    for name in ("action_net.weight", "mlp_extractor.policy_net.0.weight"):
        assert torch.equal(new[name], old[name]), name
    bad = small_config.parent / "bad.yaml"
    bad.write_text(small_config.read_text() + "init_reset_std: true\n")
    assert train.main(["--config", str(bad), "--run-dir", str(tmp_path / "b")]) == 2
    assert "init_reset_std needs init_from" in capsys.readouterr().err


def test_warm_start_adding_the_phase_observation_keeps_actions_and_values(tmp_path, small_config):
    """From a 20-observation walker into a run with the phase (22): the new inputs get zero
    weights, so for any phase the actions and values are the source's, and the statistics of
    the first 20 observations are the source's."""
    import torch
    from stable_baselines3 import PPO

    from drake_ferl.policy_files import Normalizer

    source = tmp_path / "source"
    assert train.main(["--timesteps", "64", "--n-envs", "1", "--config", str(small_config),
                       "--run-dir", str(source)]) == 0
    with_phase = tmp_path / "phase.yaml"
    with_phase.write_text(yaml.safe_dump({**SMALL, "env": {**SMALL.get("env", {}),
                                                           "include_phase": True}}))
    config = train.resolve_config(train._parser().parse_args(
        ["--config", str(with_phase), "--n-envs", "1", "--init-from", str(source)]))
    venv, model = train.warm_start(config, tmp_path / "target")
    grown = Normalizer.from_vec_normalize(venv)
    venv.close()
    old = PPO.load(source / "model.zip", device="cpu").policy
    saved = Normalizer.load(source / "normalization.json")
    assert np.array_equal(grown.mean[:20], saved.mean) and np.array_equal(grown.var[:20], saved.var)
    obs = np.random.default_rng(1).normal(size=(4, 20)).astype(np.float32)
    phase = np.random.default_rng(2).uniform(-1, 1, size=(4, 2)).astype(np.float32)
    with torch.no_grad():
        for net in (lambda p, x: p.get_distribution(x).distribution.mean, lambda p, x: p.predict_values(x)):
            expected = net(old, torch.as_tensor(obs))
            assert torch.allclose(net(model.policy, torch.as_tensor(np.hstack([obs, phase]))),
                                  expected, atol=1e-6)


def test_warm_start_from_a_slim_folder_copies_the_same_weights_without_unpickling(
        tmp_path, small_config):
    from drake_ferl import promote
    from drake_ferl.policy_files import Normalizer, RunFolderError

    source = tmp_path / "source"
    assert train.main(["--timesteps", "64", "--n-envs", "1", "--config", str(small_config),
                       "--run-dir", str(source)]) == 0
    slim = tmp_path / "slim"
    promote.export_run(source, 64, slim, slim=True)
    assert not (slim / "model.zip").exists() and not (slim / "vecnormalize.pkl").exists()
    with pytest.raises(RunFolderError, match="has no checkpoint of 63 env steps \\(saved: 64\\)"):
        promote.export_run(source, 63, tmp_path / "missing", slim=True)
    assert not (tmp_path / "missing").exists()

    def started_from(folder):
        config = train.resolve_config(train._parser().parse_args(
            ["--config", str(small_config), "--n-envs", "1", "--init-from", str(folder)]))
        venv, model = train.warm_start(config, tmp_path / "target")
        venv.close()
        return model.policy.state_dict(), Normalizer.from_vec_normalize(venv)

    (full_weights, full_stats), (slim_weights, slim_stats) = started_from(source), started_from(slim)
    assert full_weights.keys() == slim_weights.keys()
    for name, value in full_weights.items():
        assert np.array_equal(value.numpy(), slim_weights[name].numpy()), name
    assert np.array_equal(full_stats.mean, slim_stats.mean)
    assert np.array_equal(full_stats.var, slim_stats.var)
    assert full_stats.count == slim_stats.count


def test_warm_start_from_an_actor_only_policy_file_says_how_to_fix_it(
        tmp_path, small_config, capsys):
    import torch

    source = tmp_path / "source"
    assert train.main(["--timesteps", "64", "--n-envs", "1", "--config", str(small_config),
                       "--run-dir", str(source)]) == 0
    (source / "model.zip").unlink()
    state = torch.load(source / "policy.pt", weights_only=True)
    torch.save({k: v for k, v in state.items() if "value" not in k}, source / "policy.pt")
    assert train.main(["--timesteps", "64", "--n-envs", "1", "--config", str(small_config),
                       "--run-dir", str(tmp_path / "b"), "--init-from", str(source)]) == 2
    assert "convert_run --overwrite" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()


def test_warm_start_bad_sources_exit_2(tmp_path, small_config, capsys):
    argv = ["--timesteps", "64", "--n-envs", "1", "--config", str(small_config)]
    assert train.main([*argv, "--run-dir", str(tmp_path / "a"),
                       "--init-from", str(tmp_path / "missing")]) == 2
    assert "init_from" in capsys.readouterr().err and not (tmp_path / "a").exists()
    phase = make_run_folder(tmp_path / "phase", num_obs=22)
    assert train.main([*argv, "--run-dir", str(tmp_path / "b"), "--init-from", str(phase)]) == 2
    assert "does not fit" in capsys.readouterr().err and not (tmp_path / "b").exists()


def test_promote_exports_the_best_checkpoint(tmp_path, small_config):
    from drake_ferl import gait_quality, promote

    run = tmp_path / "run"
    assert train.main(["--timesteps", "128", "--n-envs", "1", "--config", str(small_config),
                       "--run-dir", str(run)]) == 0
    out = tmp_path / "best"
    assert promote.main([str(run), "--out", str(out), "--episodes", "1"]) == 0
    selection = json.loads((out / "selection.json").read_text())
    rows = selection["checkpoints"]
    assert [r["env_steps"] for r in rows] == [64, 128]
    chosen = selection["chosen"]
    assert chosen == max(rows, key=lambda r: (r["survived_fraction"], r["return"]))
    steps = chosen["env_steps"]
    assert chosen["checkpoint"] == f"policy_{steps:09d}.pt"
    for exported, saved in (("policy.pt", f"policy_{steps:09d}.pt"),
                            ("normalization.json", f"normalization_{steps:09d}.json"),
                            ("model.zip", f"model_{steps:09d}.zip"),
                            ("vecnormalize.pkl", f"vecnormalize_{steps:09d}.pkl")):
        assert (out / exported).read_bytes() == (run / "checkpoints" / saved).read_bytes()
    for name in ("config.yaml", "progress.csv", "command.txt", "git.txt"):
        assert (out / name).is_file(), name
    assert not (out / "checkpoints").exists()
    # the exported folder is a run folder that evaluate accepts, and nothing is overwritten
    assert evaluate.main([str(out), "--episodes", "1"]) == 0
    assert promote.main([str(run), "--out", str(out), "--episodes", "1"]) == 2
    slim = tmp_path / "slim"  # the safe files only
    assert promote.main([str(run), "--out", str(slim), "--episodes", "1", "--slim"]) == 0
    assert not (slim / "model.zip").exists() and not (slim / "vecnormalize.pkl").exists()
    assert evaluate.main([str(slim), "--episodes", "1"]) == 0
    within = tmp_path / "within"  # a budget: only the checkpoints up to --max-steps compete
    assert promote.main([str(run), "--out", str(within), "--episodes", "1", "--slim",
                         "--max-steps", "100"]) == 0
    selection = json.loads((within / "selection.json").read_text())
    assert [r["env_steps"] for r in selection["checkpoints"]] == [64]
    assert selection["chosen"]["env_steps"] == 64 and selection["max_steps"] == 100
    assert promote.main([str(run), "--out", str(tmp_path / "none"), "--max-steps", "10"]) == 2
    # Under a saturation bound every row carries gait_quality's number for that checkpoint,
    # walking alone on the first validation seed.
    bounded = tmp_path / "bounded"
    assert promote.main([str(run), "--out", str(bounded), "--episodes", "1", "--slim",
                         "--max-saturation", "1"]) == 0
    selection = json.loads((bounded / "selection.json").read_text())
    assert selection["max_saturation"] == 1.0
    row = selection["checkpoints"][0]
    assert 0.0 <= row["servo_saturated_fraction"] <= 1.0  # measured (None: the walk fell)
    assert gait_quality.main([str(within), "--out", str(tmp_path / "gq"), "--seed", "2000",
                              "--html-seconds", "0", "--frames", "1"]) == 0
    metrics = json.loads((tmp_path / "gq" / "gait_quality.json").read_text())["policies"]
    assert row["servo_saturated_fraction"] == metrics["within"].get("torque_saturated_fraction")
    assert promote.main([str(run), "--out", str(tmp_path / "x"), "--max-saturation", "0"]) == 2
    # With --saturation-seeds 2 the worst of the first two validation seeds' walks decides.
    two = tmp_path / "two"
    assert promote.main([str(run), "--out", str(two), "--episodes", "1", "--slim",
                         "--max-saturation", "1", "--saturation-seeds", "2"]) == 0
    assert gait_quality.main([str(within), "--out", str(tmp_path / "gq1"), "--seed", "2001",
                              "--html-seconds", "0", "--frames", "1"]) == 0
    second = json.loads((tmp_path / "gq1" / "gait_quality.json").read_text())["policies"]
    both = [metrics["within"].get("torque_saturated_fraction"),
            second["within"].get("torque_saturated_fraction")]
    chosen = json.loads((two / "selection.json").read_text())
    assert chosen["saturation_seeds"] == 2
    assert chosen["checkpoints"][0]["servo_saturated_fraction"] == (
        None if None in both else max(both))
    assert promote.main([str(run), "--out", str(tmp_path / "y"), "--saturation-seeds", "0"]) == 2


def test_a_saturation_bound_keeps_only_the_checkpoints_under_it():
    from drake_ferl.cli import UsageError
    from drake_ferl.promote import within_saturation

    rows = [{"env_steps": 1, "servo_saturated_fraction": 0.2},
            {"env_steps": 2, "servo_saturated_fraction": None},  # fell: not measured
            {"env_steps": 3, "servo_saturated_fraction": 0.03}]
    assert within_saturation(rows, 0.05) == [rows[2]]
    with pytest.raises(UsageError, match=r"under 0.01 of the samples \(lowest: 0.030 at 3 env"):
        within_saturation(rows, 0.01)
    with pytest.raises(UsageError, match="every one fell"):
        within_saturation(rows[1:2], 0.5)


def test_promote_best_checkpoint_rule():
    from drake_ferl.promote import best_checkpoint

    rows = [{"survived_fraction": 1.0, "return": 10.0}, {"survived_fraction": 0.8, "return": 99.0},
            {"survived_fraction": 1.0, "return": 12.0}]
    assert best_checkpoint(rows) is rows[2]
    # on the stairs, reaching the top comes first: standing safely at the foot survives too
    stairs = [{"reached_top_fraction": 0.0, "survived_fraction": 1.0, "return": -1300.0},
              {"reached_top_fraction": 0.9, "survived_fraction": 0.9, "return": -500.0},
              {"reached_top_fraction": 0.9, "survived_fraction": 0.9, "return": -400.0}]
    assert best_checkpoint(stairs) is stairs[2]


def test_push_curriculum_raises_the_ceiling_and_resumes(tmp_path):
    # 0.2 s episodes (10 steps) always last their whole length, so every update promotes
    config = tmp_path / "curriculum.yaml"
    config.write_text(yaml.safe_dump({
        **SMALL, "env": {"episode_seconds": 0.2, "perturbation": {"enabled": True}},
        "push_curriculum": {"enabled": True, "start_force_max": 50.0, "step": 25.0}}))
    run = tmp_path / "run"
    assert train.main(["--timesteps", "128", "--n-envs", "1", "--config", str(config),
                       "--run-dir", str(run)]) == 0
    rows = np.genfromtxt(run / "progress.csv", delimiter=",", names=True)
    assert list(rows["push_force_max"]) == [50.0, 75.0]  # the ceiling each update trained with
    assert json.loads((run / "state.json").read_text())["push_force_max"] == 100.0
    assert train.main(["--resume", str(run), "--timesteps", "192"]) == 0
    rows = np.genfromtxt(run / "progress.csv", delimiter=",", names=True)
    assert list(rows["push_force_max"]) == [50.0, 75.0, 100.0]


def test_stairs_curriculum_raises_the_steps_and_resumes(tmp_path):
    """Stairs whose success line lies behind the start: every episode reaches the top, so
    every update promotes, 2 mm -> 3 mm -> 4 mm, capped at the task's own 4 mm steps."""
    config = tmp_path / "curriculum.yaml"
    config.write_text(yaml.safe_dump({
        **SMALL, "env": {"task": "stairs"},
        "scenario": {"sim": {"stairs": {"start_x": -1.0, "run": 0.05, "count": 1,
                                        "rise": 0.004}}},
        "stairs_curriculum": {"enabled": True, "start_rise": 0.002, "step": 0.001}}))
    run = tmp_path / "run"
    assert train.main(["--timesteps", "128", "--n-envs", "1", "--config", str(config),
                       "--run-dir", str(run)]) == 0
    rows = read_progress(run)
    assert [r["stairs_rise"] for r in rows] == pytest.approx([0.002, 0.003])
    assert json.loads((run / "state.json").read_text())["stairs_rise"] == pytest.approx(0.004)
    assert train.main(["--resume", str(run), "--timesteps", "256"]) == 0
    rows = read_progress(run)
    assert [r["stairs_rise"] for r in rows] == pytest.approx([0.002, 0.003, 0.004, 0.004])
    from drake_ferl.curves import load_curve

    curve = load_curve(run, metric="stairs_rise")  # curves --metric stairs_rise plots them
    assert list(curve.reward) == pytest.approx([0.002, 0.003, 0.004, 0.004])
    # evaluation climbs the task's own stairs, not the curriculum's
    assert load_config(TrainConfig, run / "config.yaml").scenario.sim.stairs.rise == 0.004


def test_the_first_episode_already_climbs_the_curriculum_steps(tmp_path):
    """The curricula reach the envs before learn's first reset, so the first episode of a run
    (and of a resumed run) is on the curriculum's steps, not on the task's."""
    from drake_ferl.config_io import from_dict

    config = from_dict(TrainConfig, {**SMALL, "n_envs": 1, "env": {"task": "stairs"},
                                     "stairs_curriculum": {"enabled": True}})
    venv = train.build_vec_env(config)
    callbacks, _, _ = training_callbacks(tmp_path, config, venv, [], {"stairs_rise": 0.006})
    callbacks.before_learning()
    venv.reset()
    assert venv.get_attr("scenario")[0].sim.stairs.rise == 0.006
    venv.close()


def test_train_gives_the_envs_the_curriculum_before_learning(tmp_path, monkeypatch):
    """train() itself, not only the monitor, hands the curriculum's steps to the envs before
    ``learn`` resets them: a stand-in ``learn`` resets the envs, reads the steps' rise and
    stops the run."""
    from stable_baselines3 import PPO

    from drake_ferl.config_io import from_dict

    class Looked(Exception):
        pass

    seen = []

    def reset_and_look(self, total_timesteps, **kwargs):
        self.env.reset()
        seen.append(self.env.get_attr("scenario")[0].sim.stairs.rise)
        self.env.close()
        raise Looked

    monkeypatch.setattr(PPO, "learn", reset_and_look)
    config = from_dict(TrainConfig, {**SMALL, "n_envs": 1, "timesteps": 64,
                                     "env": {"task": "stairs"},
                                     "stairs_curriculum": {"enabled": True, "start_rise": 0.004}})
    with pytest.raises(Looked):
        train.train(config, tmp_path / "run")
    assert seen == [0.004]  # the task's own steps are 15 mm


@pytest.mark.parametrize(("settings", "message"), [
    ({"stairs_curriculum": {"enabled": True}}, "needs env.task: stairs"),
    ({"env": {"task": "stairs"}, "stairs_curriculum": {"enabled": True, "start_rise": 0.05}},
     "start_rise (0.05 m) must be <= scenario.sim.stairs.rise (0.015 m)"),
    ({"stairs_curriculum": {"step": 0.0}}, "stairs_curriculum.step must be > 0 m, got 0.0"),
])
def test_bad_stairs_curriculum_is_named(tmp_path, capsys, settings, message):
    config = tmp_path / "bad.yaml"
    config.write_text(yaml.safe_dump(settings))
    assert train.main(["--config", str(config)]) == 2
    assert message in capsys.readouterr().err


def test_push_curriculum_needs_pushes(tmp_path, capsys):
    config = tmp_path / "bad.yaml"
    config.write_text(yaml.safe_dump({"push_curriculum": {"enabled": True}}))
    assert train.main(["--config", str(config)]) == 2
    assert "push_curriculum.enabled needs env.perturbation.enabled" in capsys.readouterr().err


@pytest.mark.parametrize(("start_x", "reached"), [(0.3, True), (6.0, False)])
def test_stairs_success_is_the_trunk_over_the_landing(start_x, reached):
    """One 2 mm step the reference walks over (landing at 0.44 m, success at 0.51 m), or one
    6 m away, further than the reference walks in 25 s (2.7 m)."""
    import dataclasses

    from drake_ferl.config import EnvConfig, Scenario, StairsConfig
    from drake_ferl.config_io import with_overrides

    scenario = Scenario()
    stairs = StairsConfig(rise=0.002, run=0.14, count=1, start_x=start_x)
    scenario = dataclasses.replace(scenario, control=with_overrides(scenario.control, weight=0.0),
                                   sim=with_overrides(scenario.sim, terrain="stairs", stairs=stairs))
    summary = evaluate.evaluate_episodes(scenario, EnvConfig(task="stairs"), episodes=1, seed=0)
    (episode,) = summary["episodes"]
    assert not episode["fell"]
    assert episode["reached_top"] is reached
    assert episode["steps_climbed"] == (1 if reached else 0)
    assert summary["mean"]["reached_top_fraction"] == float(reached)
    if not reached:
        return
    # The top ends the episode (EnvConfig.end_at_top), in the env as in the evaluation: the
    # env, stepped with any action at w = 0, stops at the same step with the same return.
    from drake_ferl.env import KHR3HVEnv

    assert episode["survival_time"] < 10.0
    env = KHR3HVEnv(scenario=scenario, env_config=EnvConfig(task="stairs"))
    env.reset(seed=0)
    total, steps, terminated, truncated = 0.0, 0, False, False
    while not (terminated or truncated):
        _, reward, terminated, truncated, info = env.step(np.ones(10))
        total, steps = total + reward, steps + 1
    assert terminated and info["reached_goal"] and not info["fell"]
    assert info["x"] >= stairs.success_x
    assert steps * 0.02 == pytest.approx(episode["survival_time"])
    assert total == pytest.approx(episode["return"], rel=1e-6)
