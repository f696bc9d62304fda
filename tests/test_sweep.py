"""The sweep: the grid, its bad inputs, and a tiny grid run, skipped, extended and resumed."""

from __future__ import annotations

import dataclasses
import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from drake_ferl import sweep
from drake_ferl.config import Scenario, TrainConfig
from drake_ferl.config_io import from_dict
from drake_ferl.runs import PAPER_TIME_STEP, read_progress, read_state
from drake_ferl.sweep import jobs

SMALL_PPO = {"ppo": {"buffer_size": 64, "batch_size": 32, "hidden_units": 32, "n_epochs": 2},
             "checkpoint_every": 64}


def test_default_grid_is_the_papers_weight_sweep():
    config = sweep.SweepConfig()
    by_name = {e.name: e for e in config.entries}
    assert not by_name["reference"].train and by_name["reference"].weight == 0.0
    assert [by_name[f"ferl-w{w}"].weight for w in ("0.2", "0.4", "0.6", "0.8", "1.0")] == \
        [0.2, 0.4, 0.6, 0.8, 1.0]
    assert len(by_name["ferl-w0.2"].seeds) >= 3 and len(by_name["plain"].seeds) >= 3
    assert not by_name["plain"].reference
    paper_steps = config.timesteps * Scenario().sim.control_period / PAPER_TIME_STEP
    assert paper_steps == pytest.approx(4e6)


def test_runs_go_in_seed_major_order():
    config = sweep.SweepConfig(entries=[
        sweep.SweepEntry("reference", weight=0.0, train=False),
        sweep.SweepEntry("a", seeds=[0, 1, 2]), sweep.SweepEntry("b", seeds=[5]),
        sweep.SweepEntry("c", reference=False, seeds=[3, 4])])
    names = [sweep.run_name(e, s) for e, s in sweep.expand(config)]
    assert names == ["reference", "a-seed0", "b-seed5", "c-seed3", "a-seed1", "c-seed4",
                     "a-seed2"]


def _write_grid(path: Path, grid: dict) -> Path:
    path.write_text(yaml.safe_dump(grid))
    return path


@pytest.mark.parametrize(("grid", "args", "message"), [
    ({"entries": [{"name": "a", "wieght": 0.2}]}, [], "unknown config field entries[0].wieght"),
    ({"entries": [{"name": "a", "weight": 1.5}]}, [], "weight must be in [0, 1], got 1.5"),
    ({"entries": [{"name": "a", "seeds": []}]}, [], "entry 'a': seeds must not be empty"),
    ({"entries": [{"name": "a"}, {"name": "a"}]}, [], "entry names repeat: a"),
    ({"entries": [{"name": "r", "train": False, "weight": 0.2}]}, [], "the reference alone"),
    ({"entries": [{"name": "a", "task": "run"}]}, [], "task must be walk or stairs"),
    ({"entries": []}, [], "the grid has no entries"),
    ({"gait": "/nonexistent.yaml"}, [], "the grid's gait /nonexistent.yaml does not exist"),
    ({}, ["--timesteps", "0"], "timesteps must be > 0, got 0"),
    ({}, ["--parallel", "0"], "parallel must be >= 1, got 0"),
    ({"crash_retries": -1}, [], "crash_retries must be >= 0, got -1"),
    ({"entries": [{"name": "a", "config": "/nonexistent.yaml"}]}, [],
     "entry 'a': config /nonexistent.yaml does not exist"),
    ({}, ["--only", "ferl-w0.3"], "--only ferl-w0.3: no such entry"),
    ({}, ["--address", "127.0.0.1:1"], "--address needs --backend ray"),
    ({}, ["--backend", "ray", "--address", "127.0.0.1:1"], "127.0.0.1:1"),
])
def test_bad_input_is_named_with_exit_status_two(tmp_path, capsys, grid, args, message):
    path = _write_grid(tmp_path / "grid.yaml", grid)
    code = sweep.main(["--grid", str(path), "--out", str(tmp_path / "out"), "--status", *args])
    assert code == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def _job(tmp_path: Path, train_command: tuple[str, ...], retries: int) -> sweep.Job:
    return sweep.Job("a-seed0", str(tmp_path / "run"), train_command, (), 1000,
                     str(tmp_path / "a.log"), retries)


def test_a_crashed_training_is_resumed_from_its_checkpoint(tmp_path, monkeypatch):
    run = tmp_path / "run"
    run.mkdir()
    (run / "model.zip").write_bytes(b"")
    (run / "state.json").write_text(json.dumps({"env_steps": 512, "finished": False}))
    codes = iter([-signal.SIGSEGV, -signal.SIGABRT, 0])
    commands = []

    def fake_run(command, log_path):
        commands.append(command)
        return next(codes)

    monkeypatch.setattr(jobs, "_run_logged", fake_run)
    first = ("{python}", "-m", "drake_ferl.train", "--run-dir", str(run))
    assert jobs._train_with_retries(_job(tmp_path, first, 2), tmp_path / "a.log") == (0, 2)
    resume = tuple(sweep.resume_command(run, 1000))
    assert commands == [first, resume, resume]
    assert "died from signal 11; retry 1 of 2 from 512 steps" in (tmp_path / "a.log").read_text()


def test_retries_end_and_our_own_sigterm_is_no_crash(tmp_path, monkeypatch):
    codes = iter([-signal.SIGSEGV, -signal.SIGSEGV, -signal.SIGSEGV])
    monkeypatch.setattr(jobs, "_run_logged", lambda command, log_path: next(codes))
    first = ("{python}", "-m", "drake_ferl.train", "--run-dir", str(tmp_path / "run"))
    assert jobs._train_with_retries(_job(tmp_path, first, 1), tmp_path / "a.log") == (
        -signal.SIGSEGV, 1)
    assert not sweep.crashed(-signal.SIGTERM) and not sweep.crashed(130)
    assert not sweep.crashed(1)  # a Python error is not retried: it would fail the same way


def test_a_real_segfault_is_seen_and_retried_with_force(tmp_path):
    """A child that dies from SIGSEGV before any checkpoint: started again with --force."""
    crash = ("{python}", "-c", "import faulthandler, os, signal, sys; "
             "print(sys.argv[1:], flush=True); os.kill(os.getpid(), signal.SIGSEGV)")
    result = sweep.execute(_job(tmp_path, crash, 1))
    assert result["status"] == "failed" and result["returncode"] == -signal.SIGSEGV
    assert result["crash_retries"] == 1
    log = (tmp_path / "a.log").read_text()
    assert "['--force']" in log and "Fatal Python error: Segmentation fault" in log


def test_missing_grid_file(tmp_path, capsys):
    assert sweep.main(["--grid", str(tmp_path / "none.yaml"), "--status"]) == 2
    assert "none.yaml does not exist" in capsys.readouterr().err


def _tiny_grid(tmp_path: Path, timesteps: int = 64, weight: float = 0.2,
               extras: bool = True) -> Path:
    """Three runs of a 64-step PPO; ``extras``: also the pushed evaluation and gait quality."""
    base = _write_grid(tmp_path / "small_ppo.yaml", SMALL_PPO)
    return _write_grid(tmp_path / "tiny_grid.yaml", {
        "entries": [{"name": "reference", "weight": 0.0, "train": False},
                    {"name": "ferl", "weight": weight, "seeds": [0]},
                    {"name": "plain", "reference": False, "seeds": [1]}],
        "timesteps": timesteps, "base_config": str(base), "evaluate_episodes": 1,
        "evaluate_pushes": extras, "gait_quality": extras})


@pytest.fixture(scope="module")
def tiny_sweep(tmp_path_factory):
    """The tiny grid run once by the local backend (2 runs at once)."""
    tmp_path = tmp_path_factory.mktemp("sweep")
    grid = _tiny_grid(tmp_path)
    out = tmp_path / "out"
    assert sweep.main(["--grid", str(grid), "--out", str(out)]) == 0
    return grid, out


@pytest.mark.slow  # about 75 s: the tiny grid, trained and evaluated once for these
def test_a_sweep_trains_and_evaluates_every_run(tiny_sweep):
    grid, out = tiny_sweep
    for name in ("ferl-seed0", "plain-seed1"):
        run = out / name
        for file in ("config.yaml", "model.zip", "vecnormalize.pkl", "progress.csv",
                     "evaluation.json", "evaluation_push.json"):
            assert (run / file).is_file(), f"{name}/{file}"
        assert "drake_ferl.train" in (out / "logs" / f"{name}.log").read_text()
        assert read_state(run) == pytest.approx({**read_state(run), "env_steps": 64,
                                                 "finished": True})
    assert yaml.safe_load((out / "plain-seed1" / "config.yaml").read_text())["scenario"][
        "control"]["reference"] is False
    reference = json.loads((out / "reference" / "evaluation.json").read_text())
    assert reference["settings"]["run_dir"] == "reference-only"
    assert reference["settings"]["weight"] == 0.0 and len(reference["episodes"]) == 1
    for name in ("reference", "ferl-seed0", "plain-seed1"):
        gait = out / name / "gait"
        assert json.loads((gait / "gait_quality.json").read_text())["policies"].keys() == {name}
        assert (gait / name / "strip.png").is_file() and (gait / name / "replay.html").is_file()
    pushed = json.loads((out / "ferl-seed0" / "evaluation_push.json").read_text())
    assert pushed["settings"]["perturbation"]["enabled"] is True
    status = json.loads((out / "sweep.json").read_text())
    assert {r["name"]: r["status"] for r in status["runs"]} == {
        "reference": "complete", "ferl-seed0": "complete", "plain-seed1": "complete"}


@pytest.mark.slow  # about 75 s: the tiny grid, trained and evaluated once for these
def test_a_complete_sweep_runs_nothing_again(tiny_sweep, capsys):
    grid, out = tiny_sweep
    before = {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()}
    assert sweep.main(["--grid", str(grid), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert printed.count("complete") >= 3
    assert re.search(r"^ferl-seed0 +complete +64 / 64 env steps$", printed, re.MULTILINE)
    assert re.search(r"^reference +complete$", printed, re.MULTILINE)  # not trained
    after = {p: p.stat().st_mtime_ns for p in before}
    changed = [p.name for p in before if after[p] != before[p] and p.name != "sweep.json"]
    assert changed == []


def test_only_selects_one_seed_of_an_entry_by_its_run_name(tmp_path):
    grid = _write_grid(tmp_path / "grid.yaml", {"entries": [
        {"name": "ferl", "weight": 0.2, "seeds": [0, 1, 2]}, {"name": "plain", "reference": False}]})
    config = sweep.load_grid(grid)
    names = [job.name for job in sweep.plan(config, tmp_path / "out", ["ferl-seed1", "plain"])]
    assert names == ["plain-seed0", "ferl-seed1"]


@pytest.mark.slow  # about 75 s: the tiny grid, trained and evaluated once for these
def test_a_folder_of_other_settings_is_refused(tiny_sweep, tmp_path, capsys):
    _, out = tiny_sweep
    other = _tiny_grid(tmp_path, weight=0.4)
    assert sweep.main(["--grid", str(other), "--out", str(out), "--status"]) == 2
    error = capsys.readouterr().err
    assert ("ferl-seed0 was made with other settings: scenario.control.weight 0.2 "
            "(the grid: 0.4)") in error


@pytest.mark.slow  # about 35 s: trains the tiny grid twice (resuming is covered fast above)
def test_more_timesteps_continue_the_runs_and_redo_their_evaluations(tmp_path):
    grid = _tiny_grid(tmp_path, extras=False)
    out = tmp_path / "out"
    assert sweep.main(["--grid", str(grid), "--out", str(out), "--only", "ferl"]) == 0
    evaluated = (out / "ferl-seed0" / "evaluation.json").stat().st_mtime_ns
    assert not (out / "plain-seed1").exists()
    assert sweep.main(["--grid", str(grid), "--out", str(out), "--only", "ferl",
                       "--timesteps", "128"]) == 0
    run = out / "ferl-seed0"
    assert read_state(run)["env_steps"] == 128
    assert [r["env_steps"] for r in read_progress(run)] == [64, 128]
    assert (run / "evaluation.json").stat().st_mtime_ns > evaluated
    assert "--resume" in (run / "command.txt").read_text()


@pytest.mark.slow  # about 35 s: trains in a subprocess until it is stopped, then resumes it
def test_sigterm_checkpoints_the_trainings_and_the_same_command_resumes(tmp_path):
    grid = _tiny_grid(tmp_path, timesteps=20_000, extras=False)
    out = tmp_path / "out"
    command = [sys.executable, "-m", "drake_ferl.sweep", "--grid", str(grid), "--out", str(out),
               "--only", "ferl"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    progress = out / "ferl-seed0" / "progress.csv"
    deadline = time.monotonic() + 240
    while not (progress.is_file() and len(progress.read_text().splitlines()) >= 3):
        assert process.poll() is None and time.monotonic() < deadline, process.communicate()
        time.sleep(0.5)
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130, err
    assert "run the same command to resume" in err
    run = out / "ferl-seed0"
    stopped = read_state(run)
    assert not stopped["finished"] and 0 < stopped["env_steps"] < 20_000
    assert not (run / "evaluation.json").exists()
    resumed = subprocess.run([*command, "--timesteps", str(stopped["env_steps"] + 128)],
                             capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    steps = [r["env_steps"] for r in read_progress(run)]
    done_before = [s for s in steps if s <= stopped["env_steps"]]
    assert done_before == list(range(64, 64 * len(done_before) + 1, 64))  # kept as they were
    assert steps == sorted(set(steps)) and steps[-1] >= stopped["env_steps"] + 128
    assert read_state(run)["finished"]
    assert (run / "evaluation.json").is_file()


@pytest.mark.slow  # about 90 s: a real Ray instance runs the tiny grid again
def test_ray_backend_writes_the_same_runs(tiny_sweep, tmp_path):
    ray = pytest.importorskip("ray")
    grid, local_out = tiny_sweep
    ray.init(num_cpus=2, include_dashboard=False)
    try:
        out = tmp_path / "ray"
        assert sweep.main(["--grid", str(grid), "--out", str(out), "--backend", "ray"]) == 0
    finally:
        ray.shutdown()
    for name in ("ferl-seed0", "plain-seed1"):
        local, remote = read_progress(local_out / name), read_progress(out / name)
        for column in ("env_steps", "mean_episode_reward", "mean_episode_seconds"):
            np.testing.assert_array_equal([r[column] for r in remote],  # nan: no episode ended
                                          [r[column] for r in local], err_msg=f"{name} {column}")
    for name in ("reference", "ferl-seed0", "plain-seed1"):
        local = json.loads((local_out / name / "evaluation.json").read_text())["episodes"]
        remote = json.loads((out / name / "evaluation.json").read_text())["episodes"]
        assert remote == local, name


def _fake_run(run_dir: Path, rewards: list[float], survived: float, finished: bool = True,
              goal: list[float] | None = None, rise: list[float] | None = None):
    """A run folder with a hand-written learning curve (updates of 81,920 paper steps) and
    evaluation means, as train and evaluate would write them; ``goal``: the stairs' column
    of training episodes reaching the top; ``rise``: the step height each update trained on."""
    run_dir.mkdir(parents=True)
    lines = ["env_steps,simulated_seconds,paper_steps,wall_seconds,episodes,"
             "mean_episode_reward,mean_episode_seconds,mean_forward_speed,full_length_fraction"
             + (",reached_goal_fraction" if goal else "") + (",stairs_rise" if rise else "")]
    for k, reward in enumerate(rewards, start=1):
        lines.append(f"{20480 * k},{409.6 * k},{81920 * k},{60.0 * k},10,{reward},20,0.1,0.5"
                     + (f",{goal[k - 1]}" if goal else "") + (f",{rise[k - 1]}" if rise else ""))
    (run_dir / "progress.csv").write_text("\n".join(lines) + "\n")
    (run_dir / "state.json").write_text(json.dumps(
        {"env_steps": 20480 * len(rewards), "finished": finished}))
    mean = {"survived_fraction": survived, "survival_time": 25.0 * survived, "mean_vx": 0.1,
            "lateral_drift": 0.2, "return": 1000.0}
    (run_dir / "evaluation.json").write_text(json.dumps({"mean": mean, "episodes": [{}] * 10}))


def test_the_report_aggregates_seeds_by_hand(tmp_path):
    from drake_ferl import sweep_report

    grid = _write_grid(tmp_path / "grid.yaml", {"entries": [
        {"name": "ferl", "weight": 0.2, "seeds": [0, 1]}], "timesteps": 81920})
    runs = tmp_path / "runs"
    _fake_run(runs / "ferl-seed0", [0, 100, 200, 150], survived=1.0)
    _fake_run(runs / "ferl-seed1", [0, 300, 150, 0], survived=0.5)
    out = tmp_path / "report"
    assert sweep_report.main(["--grid", str(grid), "--runs", str(runs), "--out", str(out)]) == 0
    (row,) = json.loads((out / "report.json").read_text())["rows"]
    # Trailing means over 3 updates. Seed 0 smooths to [0, 50, 100, 150]: max 150, 95 % first
    # at update 4 (327,680 steps); seed 1 to [0, 150, 150, 150]: update 2 (163,840 steps).
    assert row["paper_steps_to_95pct_of_max"] == [327680, 163840]
    assert row["paper_steps_to_95pct_mean"] == pytest.approx(245760)
    assert row["paper_steps_to_95pct_sd"] == pytest.approx(np.std([327680, 163840], ddof=1))
    assert row["final_reward"] == [150, 150] and row["eval_survived"] == pytest.approx(0.75)
    table = (out / "efficiency.md").read_text()
    assert "| ferl | 2 / 2 | 0.25 | 0.12 | 150 | 75% |" in table
    assert (out / "learning_curves.png").stat().st_size > 10_000
    assert "ferl,0 1,245760," in (out / "efficiency.csv").read_text()


def test_every_configuration_is_timed_to_plain_rls_best_reward(tmp_path):
    """One level for all: the mean over plain RL's seeds of their best smoothed reward."""
    from drake_ferl import sweep_report

    grid = _write_grid(tmp_path / "grid.yaml", {"entries": [
        {"name": "ferl", "weight": 0.2, "seeds": [0, 1]},
        {"name": "plain", "reference": False, "seeds": [0, 1]}], "timesteps": 81920})
    runs = tmp_path / "runs"
    _fake_run(runs / "ferl-seed0", [0, 100, 200, 150], survived=1.0)  # smoothed 0 50 100 150
    _fake_run(runs / "ferl-seed1", [0, 30, 30, 30], survived=1.0)  # 0 15 20 30
    _fake_run(runs / "plain-seed0", [0, 40, 80, 120], survived=1.0)  # 0 20 40 80: best 80
    _fake_run(runs / "plain-seed1", [0, 60, 60, 60], survived=1.0)  # 0 30 40 60: best 60
    out = tmp_path / "report"
    assert sweep_report.main(["--grid", str(grid), "--runs", str(runs), "--out", str(out)]) == 0
    ferl, plain = json.loads((out / "report.json").read_text())["rows"]
    assert ferl["baseline_reward"] == pytest.approx(70) == plain["baseline_reward"]
    assert ferl["paper_steps_to_baseline"] == [3 * 81920, None]
    assert plain["paper_steps_to_baseline"] == [4 * 81920, None]
    table = (out / "efficiency.md").read_text()
    assert "| 0.25 (1/2) |" in table and "| 0.33 (1/2) |" in table
    entry = sweep.SweepEntry("ferl", weight=0.2, seeds=[0, 1])
    fig = sweep_report.plot_learning_curves(
        [(entry, [sweep_report.read_run(runs, entry, s) for s in (0, 1)])], None, "t",
        baseline=70.0)
    level = [ln for ln in fig.axes[0].get_lines() if ln.get_label() == "plain RL's best (70)"]
    assert len(level) == 1 and list(level[0].get_ydata()) == [70.0, 70.0]
    group = [(sweep.SweepEntry("ferl"), []), (sweep.SweepEntry("new"), [])]
    in_training = {"entry": "new"}  # no finished seed yet: no level of its own
    assert sweep_report.figure_baseline([ferl, in_training], group) == pytest.approx(70)
    assert sweep_report.figure_baseline([{**ferl, "baseline_reward": 50.0}, ferl], [
        (sweep.SweepEntry("ferl"), [])]) is None  # two levels: draw none


def test_a_seed_still_training_does_not_cut_the_mean_curve_short(tmp_path):
    from drake_ferl import sweep_report

    runs = tmp_path / "runs"
    _fake_run(runs / "ferl-seed0", [0, 100, 200, 300], survived=1.0)
    _fake_run(runs / "ferl-seed1", [0, 900], survived=1.0, finished=False)
    entry = sweep.SweepEntry("ferl", weight=0.2, seeds=[0, 1])
    done, training = (sweep_report.read_run(runs, entry, s) for s in (0, 1))
    fig = sweep_report.plot_learning_curves([(entry, [done, training])], None, "t")
    (line,) = fig.axes[0].get_lines()
    assert list(line.get_xdata()) == pytest.approx([0.08192, 0.16384, 0.24576, 0.32768])
    assert fig.axes[0].get_legend_handles_labels()[1] == ["ferl (1 seed)"]
    fig = sweep_report.plot_learning_curves([(entry, [training])], None, "t")
    assert fig.axes[0].get_legend_handles_labels()[1] == ["ferl (1 seed, in training)"]


def test_the_report_plots_the_stairs_episodes_reaching_the_top(tmp_path):
    from drake_ferl import sweep_report

    grid = _write_grid(tmp_path / "grid.yaml", {"entries": [
        {"name": "walker", "weight": 0.2},
        {"name": "climber", "weight": 0.2, "task": "stairs"}], "timesteps": 81920})
    runs = tmp_path / "runs"
    _fake_run(runs / "walker-seed0", [0, 100, 200], survived=1.0)
    _fake_run(runs / "climber-seed0", [-900, -500, -100], survived=1.0, goal=[0.0, 0.2, 0.6])
    out = tmp_path / "report"
    assert sweep_report.main(["--grid", str(grid), "--runs", str(runs), "--out", str(out)]) == 0
    assert (out / "learning_curves_stairs_top.png").stat().st_size > 10_000
    assert not (out / "learning_curves_stairs_rise.png").exists()  # no stairs_rise column
    _fake_run(runs / "curriculum-seed0", [-900, -500], survived=1.0, goal=[0.4, 0.1],
              rise=[0.002, 0.003])
    grid = _write_grid(tmp_path / "grid.yaml", {"entries": [
        {"name": "climber", "weight": 0.2, "task": "stairs"},
        {"name": "curriculum", "weight": 0.2, "task": "stairs"}], "timesteps": 81920})
    assert sweep_report.main(["--grid", str(grid), "--runs", str(runs), "--out", str(out)]) == 0
    assert (out / "learning_curves_stairs_rise.png").stat().st_size > 10_000
    curriculum = sweep_report.read_run(runs, sweep.SweepEntry("curriculum", task="stairs"), 0)
    assert list(curriculum.rise_curve.reward) == [0.002, 0.003]
    assert not (out / "learning_curves_top.png").exists()  # walking has no top
    run = sweep_report.read_run(runs, sweep.SweepEntry("climber", task="stairs"), 0)
    assert list(run.goal_curve.reward) == [0.0, 0.2, 0.6]


def test_the_report_needs_the_runs_folder(tmp_path, capsys):
    from drake_ferl import sweep_report

    assert sweep_report.main(["--runs", str(tmp_path / "none"), "--out", str(tmp_path)]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_the_paper_grid_holds_the_weight_sweep_and_every_experiment():
    from drake_ferl.config import PACKAGE_ROOT

    paper = sweep.load_grid(PACKAGE_ROOT / "drake_ferl" / "configs" / "sweep_paper.yaml")
    entries = {e.name: e for e in paper.entries}
    for entry in sweep.SweepConfig().entries:  # the default grid, unchanged
        assert entries[entry.name] == entry
    kinds = {(e.task, e.perturb, e.reference) for e in paper.entries if e.train}
    assert {("walk", True, True), ("walk", True, False), ("stairs", False, True),
            ("stairs", False, False)} <= kinds
    assert [e.weight for e in paper.entries if e.train and (e.perturb or e.task == "stairs")
            and e.reference] == [0.2, 0.2, 0.2]
    curriculum = [e for e in paper.entries if e.name.endswith("stairs-curriculum")]
    assert {e.reference for e in curriculum} == {True, False}
    for entry in curriculum:  # the same task and PPO as the plain stairs entries, plus the risers
        trained = sweep.expected_train_config(paper, entry)
        assert trained.stairs_curriculum.enabled and trained.ppo.normalize_rewards
    assert paper.timesteps == sweep.PAPER_BUDGET_ENV_STEPS
    first_round = [sweep.run_name(e, s) for e, s in sweep.expand(paper)][:8]
    assert first_round[:3] == ["reference", "ferl-w0.2-seed0", "plain-seed0"]


@pytest.mark.slow  # about 75 s: the tiny grid, trained and evaluated once for these
def test_a_folder_trained_with_another_gait_is_refused(tiny_sweep, tmp_path, capsys):
    _, out = tiny_sweep
    gait = tmp_path / "gait.yaml"
    gait.write_text(yaml.safe_dump({"period": 0.8}))
    grid = yaml.safe_load(_tiny_grid(tmp_path).read_text())
    grid["gait"] = str(gait)
    other = _write_grid(tmp_path / "other_gait.yaml", grid)
    assert sweep.main(["--grid", str(other), "--out", str(out), "--status"]) == 2
    assert re.search(r"ferl-seed0 was made with other settings: scenario\.gait\.period [\d.]+ "
                     r"\(the grid: 0\.8\);", capsys.readouterr().err)


@pytest.mark.slow  # about 75 s: the tiny grid, trained and evaluated once for these
def test_an_entry_config_is_used_and_a_folder_of_other_rules_refused(tiny_sweep, tmp_path,
                                                                    capsys):
    """An entry's own config replaces base_config in its training command, and a folder
    trained under other episode rules or reward normalisation is refused."""
    _, out = tiny_sweep
    rules = tmp_path / "rules.yaml"
    rules.write_text(yaml.safe_dump({**SMALL_PPO, "env": {"charge_falls": False},
                                     "ppo": {**SMALL_PPO["ppo"], "normalize_rewards": True}}))
    grid = yaml.safe_load(_tiny_grid(tmp_path).read_text())
    grid["entries"][1]["config"] = str(rules)
    config = sweep.load_grid(_write_grid(tmp_path / "rules_grid.yaml", grid))
    entry = config.entries[1]
    trained = sweep.entry_train_config(config, entry, 0)
    assert not trained.env.charge_falls and trained.ppo.normalize_rewards  # rules.yaml's
    (job,) = [j for j in sweep.plan(config, tmp_path / "fresh") if j.name == "ferl-seed0"]
    path, text = job.train_config
    assert job.train_command[job.train_command.index("--config") + 1] == path
    assert from_dict(TrainConfig, yaml.safe_load(text)) == trained  # the YAML the child reads
    assert sweep.main(["--grid", str(tmp_path / "rules_grid.yaml"), "--out", str(out),
                       "--status"]) == 2
    error = capsys.readouterr().err
    assert ("ferl-seed0 was made with other settings: env.charge_falls True (the grid: False), "
            "ppo.normalize_rewards False (the grid: True);") in error


def _paper_grid_folder(tmp_path: Path, entry_name: str, **changes):
    """A run folder whose config.yaml is what the paper grid's entry trains with, changed by
    ``changes`` (dotted TrainConfig field: value); no training."""
    from drake_ferl.config import PACKAGE_ROOT
    from drake_ferl.config_io import save_yaml

    paper = sweep.load_grid(PACKAGE_ROOT / "drake_ferl" / "configs" / "sweep_paper.yaml")
    entries = {e.name: e for e in paper.entries}
    run = tmp_path / entry_name
    run.mkdir(parents=True)
    made = sweep.entry_train_config(paper, entries[entry_name], 0)

    def replaced(config, path: list[str], value):  # configs are frozen: copy down the path
        head, *rest = path
        inner = replaced(getattr(config, head), rest, value) if rest else value
        return dataclasses.replace(config, **{head: inner})

    for dotted, value in changes.items():
        made = replaced(made, dotted.split("."), value)
    save_yaml(run / "config.yaml", made)
    return paper, entries, run


def test_a_stairs_folder_trained_without_the_curriculum_is_refused(tmp_path):
    """The curriculum entry must not adopt the plain stairs run's folder, or the reverse."""
    from drake_ferl.cli import UsageError
    from drake_ferl.config import TrainConfig
    from drake_ferl.config_io import load_config

    paper, entries, run = _paper_grid_folder(tmp_path, "ferl-w0.2-stairs")
    sweep.check_run_folder(run, paper, entries["ferl-w0.2-stairs"], 0)  # its own entry: fine
    made = load_config(TrainConfig, run / "config.yaml")
    wanted = sweep.entry_train_config(paper, entries["ferl-w0.2-stairs-curriculum"], 0)
    assert ("stairs_curriculum.enabled", False, True) in sweep.differing_settings(made, wanted)
    with pytest.raises(UsageError, match="was made with other settings"):
        sweep.check_run_folder(run, paper, entries["ferl-w0.2-stairs-curriculum"], 0)


def test_any_other_training_setting_is_refused_but_a_longer_budget_is_not(tmp_path):
    """Every TrainConfig field counts, not a chosen few: a folder trained with another PPO
    exploration noise is refused, while one with a smaller budget is extended."""
    from drake_ferl.cli import UsageError

    paper, entries, run = _paper_grid_folder(tmp_path / "a", "ferl-w0.2",
                                             **{"ppo.log_std_init": -2.0})
    with pytest.raises(UsageError, match=r"ppo\.log_std_init -2\.0 \(the grid: -?[\d.]+\)"):
        sweep.check_run_folder(run, paper, entries["ferl-w0.2"], 0)
    paper, entries, run = _paper_grid_folder(tmp_path / "b", "ferl-w0.2", timesteps=1000)
    sweep.check_run_folder(run, paper, entries["ferl-w0.2"], 0)
