"""Evaluation scores the task's own episodes, whatever the run trained on."""

from __future__ import annotations

import dataclasses

from drake_ferl.config import EnvConfig, PerturbationConfig, TrainConfig
from drake_ferl.config_io import save_yaml
from drake_ferl.evaluate import run_env_config
from drake_ferl.policy_io import CONFIG_FILE


def test_a_run_trained_on_short_episodes_is_evaluated_over_25_s(tmp_path):
    """The push-recovery walker trains on 5 s episodes; evaluate, promote and push_ceiling
    must still score 25 s ones (run_env_config is where they all read the run's env)."""
    config = TrainConfig(env=dataclasses.replace(EnvConfig(), episode_seconds=5.0))
    save_yaml(tmp_path / CONFIG_FILE, config)
    env = run_env_config(tmp_path, perturb=None)
    assert env.episode_seconds == 25.0
    pushed = run_env_config(tmp_path, perturb=True, force_range=(10.0, 100.0))
    assert pushed.episode_seconds == 25.0 and pushed.perturbation.force_max == 100.0


def test_a_run_trained_on_a_narrowed_schedule_is_evaluated_on_the_papers(tmp_path):
    """A run may train with pushes along x and y only, every other cycle; every evaluation
    still pushes as the paper does, every cycle along any axis."""
    pushes = PerturbationConfig(enabled=True, force_max=175.0, axes="xy", every_cycles=2,
                                calm_fraction=0.5)
    config = TrainConfig(env=dataclasses.replace(EnvConfig(), perturbation=pushes))
    save_yaml(tmp_path / CONFIG_FILE, config)
    for env in (run_env_config(tmp_path, perturb=None),
                run_env_config(tmp_path, perturb=True, force_range=(10.0, 100.0))):
        assert env.perturbation.axes == "xyz" and env.perturbation.every_cycles == 1
        assert env.perturbation.enabled and env.perturbation.calm_fraction == 0.0


def test_checkpoints_of_a_stairs_run_are_evaluated_on_the_stairs(tmp_path, monkeypatch):
    """promote and evaluate --checkpoints judge a stairs run's checkpoints on the stairs (the
    run's saved scenario is flat: the env lays the stairs for the task)."""
    import types

    import drake_ferl.evaluate as evaluate
    import drake_ferl.policy_io as policy_io
    from drake_ferl.config import Scenario

    (tmp_path / "checkpoints").mkdir()
    (tmp_path / "checkpoints" / "policy_000020480.pt").write_bytes(b"")
    seen = []
    monkeypatch.setattr(policy_io, "load_policy", lambda run_dir, path=None: types.SimpleNamespace(
        scenario=Scenario(), act=None, include_phase=False))
    monkeypatch.setattr(evaluate, "evaluate_episodes", lambda scenario, env, **kw: seen.append(
        scenario) or {"mean": {"survived_fraction": 1.0, "mean_vx": 0.0, "lateral_drift": 0.0,
                               "survival_time": 1.0, "return": 0.0},
                      "episodes": [{"lateral_drift": 0.0}]})
    env = dataclasses.replace(EnvConfig(), task="stairs")
    evaluate.evaluate_checkpoints(tmp_path, env, episodes=1, seed=0, verbose=False)
    assert [s.sim.terrain for s in seen] == ["stairs"]


def test_the_reference_alone_can_follow_a_stairs_plan_file(tmp_path, capsys):
    from pathlib import Path

    import drake_ferl.evaluate as evaluate
    from drake_ferl.config import StairsPlanConfig
    from drake_ferl.config_io import load_config

    plan_file = Path(evaluate.__file__).parent / "configs" / "stairs_reference_plan.yaml"
    scenario = evaluate.reference_scenario(stairs_plan=plan_file)
    assert scenario.control.stairs_plan == load_config(StairsPlanConfig, plan_file)
    assert scenario.control.stairs_plan.enabled and scenario.control.weight == 0.0
    bad = tmp_path / "plan.yaml"
    bad.write_text("speed_ratio: -1\n")
    assert evaluate.main(["--reference-only", "--stairs-plan", str(bad)]) == 2
    assert "plan.yaml" in capsys.readouterr().err
    assert evaluate.main([str(tmp_path), "--stairs-plan", str(plan_file)]) == 2
    assert "--stairs-plan goes with --reference-only" in capsys.readouterr().err


def test_the_flight_down_starts_the_robot_on_its_platform(tmp_path, capsys):
    """``--descend``: the robot stands on the platform (count * rise high) for its first
    second, instead of starting inside it, and the file says which way the flight went."""
    import json

    import drake_ferl.evaluate as evaluate

    out = tmp_path / "down.json"
    assert evaluate.main(["--reference-only", "--task", "stairs", "--descend", "--episodes", "1",
                          "--json", str(out)]) == 0
    summary = json.loads(out.read_text())
    assert summary["settings"]["stairs_direction"] == "down"
    episode = summary["episodes"][0]
    assert episode["survival_time"] > 1.0 and episode["steps_climbed"] >= 0
    assert evaluate.main(["--reference-only", "--descend", "--episodes", "1"]) == 2
    assert "--descend needs the stairs task" in capsys.readouterr().err


def test_the_last_push_before_a_fall_is_the_latest_one_begun_by_then():
    from drake_ferl.evaluate import last_push_before
    from drake_ferl.systems.pusher import Push

    pushes = [Push(0.5, 0.005, (30.0, 0.0, 0.0)), Push(1.2, 0.005, (0.0, -40.0, 0.0)),
              Push(1.9, 0.005, (0.0, 0.0, 50.0))]
    record = last_push_before(pushes, 1.5)
    assert record["time"] == 1.2 and record["force"] == [0.0, -40.0, 0.0]
    assert abs(record["seconds_before_fall"] - 0.3) < 1e-12 and record["magnitude"] == 40.0
    assert last_push_before(pushes, 1.9)["time"] == 1.9  # begun as it fell
    assert last_push_before(pushes, 0.4) is None  # it fell before any push
    assert last_push_before(pushes, None) is None  # it did not fall
