"""scripts/targets_summary.py: its table row against counts made here from the raw records of
a committed targets folder (the shipped push walker on the torque-speed servo)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TARGETS = ROOT / "analysis" / "pushes" / "recovery_shipped" / "targets_torque_speed_servo"


@pytest.fixture(scope="module")
def summary():
    spec = importlib.util.spec_from_file_location("targets_summary",
                                                  ROOT / "scripts" / "targets_summary.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _percent_survived(records: Path, direction: str | None = None) -> int:
    rows = [json.loads(line) for line in records.read_text().splitlines() if line.strip()]
    rows = [r for r in rows if direction is None or r["direction"] == direction]
    return round(100 * sum(r["survived"] for r in rows) / len(rows))


def test_a_row_holds_what_the_raw_records_count(summary):
    cells = [c.strip() for c in summary.row(TARGETS).strip("|").split("|")]
    forward_backward, sideways, schedule, flat, quality = cells[1:]
    records = TARGETS / "forward_backward" / "records.jsonl"
    assert forward_backward.startswith(f"{_percent_survived(records)} % [")
    assert f"x- {_percent_survived(records, 'x-')} %" in forward_backward
    assert sideways.startswith(f"{_percent_survived(TARGETS / 'sideways' / 'records.jsonl')} % [")
    episodes = json.loads((TARGETS / "flat.json").read_text())["episodes"]
    whole = sum(not e["fell"] for e in episodes)
    mean_vx = sum(e["mean_vx"] for e in episodes) / len(episodes)
    assert flat.startswith(f"{whole}/{len(episodes)}, {mean_vx:.3f} m/s")
    (ceiling,) = json.loads((TARGETS / "ceiling_100" / "summary.json").read_text())[
        "policies"]["ferl_push_recovery"]
    assert schedule == f"{ceiling['survived']}/{ceiling['n']}"
    assert quality.startswith("0.9")  # correlation, then the saturated share
    assert quality.endswith(" %")


def test_missing_results_show_as_a_dash_and_a_missing_folder_exits_2(summary, tmp_path, capsys):
    assert summary.row(tmp_path).count("| -") == 5
    assert summary.main([str(tmp_path / "nowhere")]) == 2
    error = capsys.readouterr().err
    assert "not a folder" in error and "nowhere" in error
    assert summary.main([]) == 2
