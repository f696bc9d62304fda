"""The learning-curve figures: the 95 %-of-maximum point on hand-made curves."""

from __future__ import annotations

import json

import numpy as np
import pytest

from drake_ferl import curves
from drake_ferl.curves import Curve, steps_to_fraction_of_max, steps_to_reward


def _curve(rewards):
    n = len(rewards)
    steps = np.arange(1, n + 1) * 81920.0
    return Curve("c", steps, steps / 1000, np.array(rewards, dtype=float), np.ones(n))


def test_95_percent_point_without_smoothing():
    curve = _curve([10, 50, 90, 96, 100, 99])
    at, best = steps_to_fraction_of_max(curve, 0.95, window=1)
    assert best == 100 and at == 4 * 81920.0  # 96 >= 95 is the first


def test_smoothing_delays_the_point_and_skips_nans():
    curve = _curve([10, np.nan, 100, 100, 100])
    at, best = steps_to_fraction_of_max(curve, 0.95, window=2)
    # smoothed: 10, 10, 100, 100, 100 -> first >= 95 at the third update
    assert best == 100 and at == 3 * 81920.0


def test_a_curve_that_never_rises_has_no_point():
    assert steps_to_fraction_of_max(_curve([-5, -3, -4]))[0] is None


def test_steps_to_a_fixed_reward():
    curve = _curve([10, 60, 40, 90])
    assert steps_to_reward(curve, 55, window=1) == 2 * 81920.0
    assert steps_to_reward(curve, 55, window=2) == 4 * 81920.0  # smoothed: 10 35 50 65
    assert steps_to_reward(curve, 100, window=1) is None
    assert steps_to_reward(_curve([np.nan, 70]), 50, window=1) == 2 * 81920.0


def test_cli_on_a_progress_file(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    header = ("env_steps,simulated_seconds,paper_steps,wall_seconds,episodes,mean_episode_reward,"
              "mean_episode_seconds,mean_forward_speed,full_length_fraction")
    rows = [f"{k * 20480},{k * 409.6},{k * 81920},{k * 30},5,{r},3,0.2,0" for k, r in
            enumerate([100, 400, 900, 1000], start=1)]
    (run / "progress.csv").write_text("\n".join([header, *rows]) + "\n")
    out = tmp_path / "fig.png"
    assert curves.main([str(run), "--window", "1", "--out", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    assert curves.main([str(tmp_path / "none")]) == 2
    # another metric, cut at a common budget: episode length 3 s in every kept update
    summary = tmp_path / "s.json"
    assert curves.main([str(run), "--window", "1", "--metric", "episode_seconds",
                        "--max-paper-steps", "163840", "--json", str(summary)]) == 0
    data = json.loads(summary.read_text())["run"]
    assert data["paper_steps_total"] == 163840 and data["max_reward"] == 3
    assert curves.main([str(run), "--max-paper-steps", "1"]) == 2


@pytest.mark.parametrize("fraction", [0.5, 0.95])
def test_fraction_is_monotone(fraction):
    curve = _curve(np.linspace(0, 100, 20))
    at, _ = steps_to_fraction_of_max(curve, fraction, window=1)
    assert curve.reward[list(curve.paper_steps).index(at)] >= fraction * 100


def test_95_percent_of_final():
    from drake_ferl.curves import steps_to_fraction_of_final

    curve = _curve([10, 120, 80, 100])  # final 100; 120 >= 95 first, at the second update
    at, final = steps_to_fraction_of_final(curve, 0.95, window=1)
    assert final == 100 and at == 2 * 81920.0


def _progress(folder, rewards):
    folder.mkdir()
    header = ("env_steps,simulated_seconds,paper_steps,wall_seconds,episodes,mean_episode_reward,"
              "mean_episode_seconds,mean_forward_speed,full_length_fraction")
    rows = [f"{k * 20480},{k * 409.6},{k * 81920},{k * 30},5,{r},3,0.2,0" for k, r in
            enumerate(rewards, start=1)]
    (folder / "progress.csv").write_text("\n".join([header, *rows]) + "\n")
    return folder


def test_level_of_one_curve_is_reached_by_the_others(tmp_path, capsys):
    fast = _progress(tmp_path / "fast", [50, 120, 300, 900])
    slow = _progress(tmp_path / "slow", [10, 60, 100, 110])  # its best, unsmoothed: 110
    summary = tmp_path / "s.json"
    assert curves.main([str(fast), str(slow), "--window", "1", "--level-of", "slow",
                        "--json", str(summary)]) == 0
    data = json.loads(summary.read_text())
    assert data["fast"]["level"] == 110 and data["fast"]["level_of"] == "slow"
    assert data["fast"]["paper_steps_to_level"] == 2 * 81920  # 120 >= 110 at the second update
    assert data["slow"]["paper_steps_to_level"] == 4 * 81920
    assert curves.main([str(fast), "--level-of", "nobody"]) == 2
    assert "--level-of nobody: no such curve" in capsys.readouterr().err
