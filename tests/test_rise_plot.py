"""The success-against-rise plot: its points from evaluation files, pooled per rise, with
Wilson intervals, and clear errors for files that are not stairs evaluations."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from drake_ferl import rise_plot

SHIPPED = Path(__file__).resolve().parents[1] / "analysis" / "stairs_levers"


def _evaluation(path: Path, rise: float, reached: list[bool], task: str = "stairs",
                direction: str | None = None) -> Path:
    episodes = [{"seed": 1000 + i, "reached_top": r, "steps_climbed": 5 if r else 1}
                for i, r in enumerate(reached)]
    settings = {"task": task, "stairs_rise": rise,
                **({"stairs_direction": direction} if direction else {})}
    path.write_text(json.dumps({"episodes": episodes, "mean": {}, "settings": settings}))
    return path


def test_a_shipped_evaluation_reads_as_its_report_row():
    # REPORT.md III-D: the stairs reference's FERL reached the top of 10 mm steps 7/10 times,
    # 3.9 of 5 steps climbed on average.
    point = rise_plot.read_point(SHIPPED / "high_lift_1M_rise0.010.json")
    assert (point.rise_mm, point.reached, point.episodes) == (10.0, 7, 10)
    assert point.steps_climbed == pytest.approx(3.9)
    low, high = point.interval  # Wilson 95 % of 7/10, by hand: (0.3968, 0.8922)
    assert low == pytest.approx(0.3968, abs=1e-4) and high == pytest.approx(0.8922, abs=1e-4)


def test_files_at_one_rise_are_pooled_and_points_sorted(tmp_path):
    files = [_evaluation(tmp_path / "a.json", 0.015, [True, False]),
             _evaluation(tmp_path / "b.json", 0.006, [True] * 3),
             _evaluation(tmp_path / "c.json", 0.015, [True, True, False])]
    points = rise_plot.series_points(files)
    assert [(p.rise_mm, p.reached, p.episodes) for p in points] == [(6.0, 3, 3), (15.0, 3, 5)]
    assert points[1].steps_climbed == pytest.approx((5 + 1 + 5 + 5 + 1) / 5)


def test_a_series_does_not_pool_the_flight_down_with_the_flight_up(tmp_path, capsys):
    up = _evaluation(tmp_path / "up.json", 0.015, [True], direction="up")
    old = _evaluation(tmp_path / "old.json", 0.015, [True])  # before the flight down: up
    down = _evaluation(tmp_path / "down.json", 0.015, [False], direction="down")
    assert len(rise_plot.series_points([up, old])) == 1
    assert rise_plot.main(["--series", "x", str(up), str(down), "--out",
                           str(tmp_path / "p.png")]) == 2
    assert "down.json" in capsys.readouterr().err


def test_the_command_writes_the_plot_and_points(tmp_path, capsys):
    a = _evaluation(tmp_path / "a.json", 0.01, [True, False, False, False])
    out, points = tmp_path / "rise.png", tmp_path / "rise.json"
    assert rise_plot.main(["--series", "FERL", str(a), "--series", "reference", str(a),
                           "--out", str(out), "--json", str(points)]) == 0
    assert out.stat().st_size > 0
    written = json.loads(points.read_text())
    assert written["FERL"][0]["fraction"] == 0.25 and set(written) == {"FERL", "reference"}
    assert "10 mm 1/4" in capsys.readouterr().out


def test_bad_files_exit_2_naming_them(tmp_path, capsys):
    flat = _evaluation(tmp_path / "flat.json", None, [True], task="walk")
    broken = tmp_path / "broken.json"
    broken.write_text("{")
    for bad in (flat, broken, tmp_path / "missing.json"):
        assert rise_plot.main(["--series", "x", str(bad), "--out", str(tmp_path / "p.png")]) == 2
        assert bad.name in capsys.readouterr().err
    assert not (tmp_path / "p.png").exists()
    assert rise_plot.main(["--series", "only-a-label", "--out", str(tmp_path / "p.png")]) == 2
