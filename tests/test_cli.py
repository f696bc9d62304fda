"""The command lines: outputs on good input, exit status 2 and a named value on bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from helpers import make_run_folder

from drake_ferl import diagram, play, plot_gait
from drake_ferl.robot import load_robot


def test_play_writes_trace_json_and_html(tmp_path):
    trace, summary, html = tmp_path / "t.csv", tmp_path / "s.json", tmp_path / "r.html"
    assert play.main(["--seconds", "1", "--trace", str(trace), "--json", str(summary),
                      "--html", str(html)]) == 0
    data = json.loads(summary.read_text())
    for key in ("seconds_simulated", "fell", "fall_time", "distance_x", "mean_vx"):
        assert key in data
    assert data["seconds_simulated"] == pytest.approx(1.0)
    header = trace.read_text().splitlines()[0].split(",")
    names = load_robot().joint_names
    expected = (["time"] + [f"ref_{n}" for n in names] + [f"q_{n}" for n in names]
                + "base_x base_y base_z base_qw base_qx base_qy base_qz".split()
                + "base_vx base_vy base_vz".split())
    assert set(expected) <= set(header)
    rows = np.loadtxt(trace, delimiter=",", skiprows=1)
    assert rows.shape[0] == 51  # t = 0 and 50 control steps of 20 ms
    assert np.allclose(np.diff(rows[:, header.index("time")]), 0.02)
    text = html.read_text()
    assert text.startswith("<!DOCTYPE html>") or "<html" in text[:200]
    # Self-contained: the scripts are inline, nothing is loaded from a URL.
    assert "<script src=" not in text and "<link href=\"http" not in text
    assert len(text) > 500_000


def test_play_with_a_policy_run_folder(tmp_path):
    run = make_run_folder(tmp_path / "run")
    summary = tmp_path / "s.json"
    assert play.main(["--policy", str(run), "--seconds", "0.5", "--json", str(summary)]) == 0
    assert json.loads(summary.read_text())["policy"] == str(run)


def test_play_stairs_terrain(tmp_path):
    summary = tmp_path / "s.json"
    assert play.main(["--terrain", "stairs", "--seconds", "0.5", "--json", str(summary)]) == 0
    assert json.loads(summary.read_text())["terrain"] == "stairs"


@pytest.mark.parametrize(("argv", "message"), [
    (["--weight", "1.5"], "--weight must be in [0, 1], got 1.5"),
    (["--weight", "-0.1"], "got -0.1"),
    (["--weight", "0.2"], "needs --policy"),
    (["--seconds", "0"], "--seconds must be a finite number > 0"),
    (["--sdf", "/nonexistent/robot.sdf"], "robot model /nonexistent/robot.sdf does not exist"),
    (["--policy", "/nonexistent/run"], "run folder /nonexistent/run does not exist"),
])
def test_play_bad_arguments_exit_2(argv, message, capsys):
    assert play.main(argv) == 2
    assert message in capsys.readouterr().err


def test_play_malformed_sdf_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.sdf"
    bad.write_text("<sdf version='1.9'><model name='x'><link name='a'>")
    assert play.main(["--sdf", str(bad), "--seconds", "0.1"]) == 2
    assert f"robot SDF {bad} could not be parsed" in capsys.readouterr().err


@pytest.mark.parametrize(("yaml_text", "message"), [
    ("step_length: 0.4\n", "step_length=0.4"),
    ("period: 0\n", "gait.period must be > 0 s, got 0.0"),
    ("step_lenght: 0.05\n", "unknown config field step_lenght"),
    ("period: fast\n", "config field period must be a number, got 'fast'"),
    ("period: [0.8\n", "not valid YAML"),
])
def test_play_bad_gait_file_exits_2(tmp_path, yaml_text, message, capsys):
    gait = tmp_path / "gait.yaml"
    gait.write_text(yaml_text)
    assert play.main(["--gait", str(gait), "--seconds", "0.1"]) == 2
    assert message in capsys.readouterr().err


def test_play_leaves_no_half_written_file_on_error(tmp_path):
    out = tmp_path / "s.json"
    assert play.main(["--seconds", "-1", "--json", str(out)]) == 2
    assert list(tmp_path.iterdir()) == []


def test_argparse_errors_exit_2():
    with pytest.raises(SystemExit) as exit_info:
        play.main(["--terrain", "moon"])
    assert exit_info.value.code == 2


def test_diagram_writes_dot_and_svg(tmp_path):
    import shutil

    assert diagram.main(["--out", str(tmp_path)]) == 0
    dot = (tmp_path / "ferl_closed_loop.dot").read_text()
    for name in ("reference_gait", "weighted_adder", "observer", "policy", "plant"):
        assert name in dot
    assert "action" in (tmp_path / "ferl_training.dot").read_text()
    if shutil.which("dot"):
        assert (tmp_path / "ferl_training.svg").read_text().lstrip().startswith("<?xml")


def test_plot_gait_writes_png(tmp_path):
    out = tmp_path / "fig.png"
    assert plot_gait.main(["--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_console_entry_point_dispatches_verbs(tmp_path, capsys):
    from drake_ferl.__main__ import main

    assert main(["nonsense"]) == 2
    assert "usage: drake-ferl" in capsys.readouterr().err
    assert main(["plot_gait", "--out", str(tmp_path / "g.png")]) == 0


def test_no_command_prints_drakes_deformable_half_space_note():
    """Drake warns at every rigid half-space that deformable contact ignores it; the terrain
    filters exactly that note (other Drake warnings still pass)."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "drake_ferl.play", "--seconds", "0.1"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "deformable" not in done.stderr


def test_the_half_space_filter_keeps_other_drake_warnings():
    import logging

    from drake_ferl.terrain import _DeformableHalfSpaceNote

    note = _DeformableHalfSpaceNote()
    make = lambda text: logging.LogRecord("drake", logging.WARNING, "", 0, text, None, None)  # noqa: E731
    assert not note.filter(make("Rigid (non-deformable) half spaces are not currently supported "
                                "for deformable contact; registration is allowed"))
    assert note.filter(make("something else went wrong"))


def test_play_scores_the_walk_as_evaluate_does(tmp_path):
    """play --json's return is evaluate's for the same policy and seed (it was 0.0)."""
    import json

    from drake_ferl import evaluate, play
    from drake_ferl.config import PACKAGE_ROOT

    walker = str(PACKAGE_ROOT / "analysis" / "policies" / "ferl_walk_w0.2")
    assert play.main(["--policy", walker, "--seconds", "25", "--seed", "1000", "--stop-on-fall",
                      "--json", str(tmp_path / "play.json")]) == 0
    assert evaluate.main([walker, "--episodes", "1", "--seed", "1000",
                          "--json", str(tmp_path / "evaluate.json")]) == 0
    played = json.loads((tmp_path / "play.json").read_text())
    scored = json.loads((tmp_path / "evaluate.json").read_text())["episodes"][0]
    assert played["episode_return"] == scored["return"] and played["episode_return"] > 1000
    assert played["reward_terms"] == scored["reward_terms"]


@pytest.mark.parametrize(("argv", "message"), [
    (["diagram", "--out", "/sys/x"], "output folder /sys/x is not writable"),
    (["play", "--html", "/sys/x.html"], "output folder /sys is not writable"),
    (["play", "--html", "/tmp"], "output /tmp is a directory, not a file"),
    (["play", "--seed", "-1"], "--seed must be >= 0, got -1"),
    (["play", "--seconds", "inf"], "--seconds must be a finite number > 0, got inf"),
    (["evaluate", "--reference-only", "--seed", "-1"], "--seed must be >= 0, got -1"),
    (["evaluate", "--reference-only", "--json", "/sys/x.json"], "output folder /sys is not writable"),
    (["train", "--seed", "-1"], "seed must be >= 0, got -1"),
    (["feasibility", "--plots", "/sys/plots"], "output folder /sys/plots is not writable"),
])
def test_bad_outputs_and_values_exit_2_before_any_work(argv, message, capsys, tmp_path):
    import importlib

    module = importlib.import_module(f"drake_ferl.{argv[0]}")
    assert module.main(argv[1:]) == 2
    assert message in capsys.readouterr().err


def test_montecarlo_out_under_a_file_exits_2(tmp_path, capsys):
    from drake_ferl import montecarlo

    afile = tmp_path / "a_file"
    afile.write_text("")
    assert montecarlo.main(["--reference-only", "--trials", "1", "--out", str(afile / "mc")]) == 2
    assert "is a file, not a folder" in capsys.readouterr().err


def test_train_with_a_bad_seed_leaves_no_run_folder(tmp_path):
    from drake_ferl import train

    run = tmp_path / "run"
    assert train.main(["--seed", "-1", "--run-dir", str(run)]) == 2
    assert not run.exists()


def test_the_drake_ferl_entry_point_knows_every_command():
    """``drake-ferl VERB`` reaches every ``python -m drake_ferl.VERB`` command."""
    import drake_ferl.__main__ as entry

    package = Path(entry.__file__).parent
    commands = {p.stem for p in package.glob("*.py")
                if "``python -m drake_ferl." + p.stem in p.read_text()[:400]}
    commands |= {p.parent.name for p in package.glob("*/__main__.py")}
    assert commands and commands <= set(entry.VERBS)
    assert entry.main(["nonsense"]) == 2
