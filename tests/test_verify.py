"""python -m drake_ferl.verify: the headline figures file, REPORT.md's copy of it, the shipped
folders it names, and the exit status when a figure falls outside its interval."""

import shlex
from pathlib import Path

import pytest
import yaml

from drake_ferl import verify
from drake_ferl.policy_files import POLICY_FILE, STATISTICS_FILE

POLICIES = verify.REPOSITORY / "analysis" / "policies"
MAX_FOLDER_BYTES = 5 * 1024 * 1024


def test_report_shows_the_figures_files_table():
    assert verify.report_table_problem(verify.REPORT_FILE, verify.load_figures()) is None


def test_every_figure_runs_on_a_shipped_slim_folder():
    named = set()
    for figure in verify.load_figures().figures:
        for word in shlex.split(figure.command):
            if word.startswith("analysis/policies/"):
                named.add(word)
    assert named, "no figure runs a shipped policy"
    for folder in sorted(named):
        path = verify.REPOSITORY / folder
        assert (path / POLICY_FILE).is_file() and (path / STATISTICS_FILE).is_file(), folder


def test_shipped_policy_folders_are_slim_and_safe():
    folders = [p for p in POLICIES.iterdir() if p.is_dir()]
    assert folders
    for folder in folders:
        size = sum(f.stat().st_size for f in folder.rglob("*") if f.is_file())
        assert size <= MAX_FOLDER_BYTES, f"{folder.name}: {size / 1e6:.1f} MB"
        assert not list(folder.rglob("*.pkl")) and not list(folder.rglob("*.zip")), folder.name


def _strings(value) -> list[str]:
    if isinstance(value, dict):
        return [s for v in value.values() for s in _strings(v)]
    if isinstance(value, list):
        return [s for v in value for s in _strings(v)]
    return [value] if isinstance(value, str) else []


def test_shipped_policy_configs_name_no_path_of_the_machine_that_trained_them():
    """A shipped folder must load, and its warm start and robot model be found, on any
    machine: no absolute path in its config (init_from, sim.sdf, ...)."""
    for config in sorted(POLICIES.glob("*/config.yaml")):
        absolute = [s for s in _strings(yaml.safe_load(config.read_text())) if s.startswith("/")]
        assert not absolute, f"{config.parent.name}: {absolute}"


def _figures(tmp_path: Path, low: float, high: float, stated: float) -> Path:
    path = tmp_path / "figures.yaml"
    path.write_text(yaml.safe_dump({"date": "2026-12-17", "commit": "test", "figures": [{
        "claim": "T", "what": "the reference alone stays up one 25 s episode",
        "command": "evaluate --reference-only --episodes 1 --seed 1000",
        "value": ["mean", "survived_fraction"], "stated": stated, "interval": [low, high]}]}))
    return path


def test_a_figure_inside_its_interval_passes_and_outside_it_exits_1(tmp_path, capsys):
    assert verify.main(["--figures", str(_figures(tmp_path, 0.9, 1.0, 1.0)),
                        "--json", str(tmp_path / "ok.json")]) == 0
    assert "1 of 1 figures within" in capsys.readouterr().out
    # the reference alone walks the whole episode (REPORT: 10/10), so 0 is out of reach
    assert verify.main(["--figures", str(_figures(tmp_path, 0.0, 0.0, 0.0))]) == 1
    out = capsys.readouterr().out
    assert "OUTSIDE" in out and "0 of 1 figures within" in out


@pytest.mark.parametrize(("args", "figure", "message"), [
    (["--workers", "0"], {}, "--workers must be >= 1, got 0"),
    (["--only", "III-Z"], {}, "--only III-Z: no such claim"),
    ([], {"stated": 2.0}, "stated 2.0 is outside its interval"),
    ([], {"command": "train --timesteps 1"}, "command must start with one of"),
    ([], {"value": None}, "value"),
])
def test_bad_input_is_named_with_exit_status_two(tmp_path, capsys, args, figure, message):
    path = _figures(tmp_path, 0.9, 1.0, 1.0)
    data = yaml.safe_load(path.read_text())
    data["figures"][0].update(figure)
    data["figures"][0] = {k: v for k, v in data["figures"][0].items() if v is not None}
    path.write_text(yaml.safe_dump(data))
    assert verify.main(["--figures", str(path), *args]) == 2
    assert message in capsys.readouterr().err


def test_a_missing_figures_file_is_named(tmp_path, capsys):
    assert verify.main(["--figures", str(tmp_path / "none.yaml"), "--table"]) == 2
    assert "none.yaml does not exist" in capsys.readouterr().err


def test_a_figure_measured_at_another_commit_names_it_in_the_table(tmp_path):
    path = _figures(tmp_path, 0.0, 1.0, 1.0)
    data = yaml.safe_load(path.read_text())
    data["figures"].append({**data["figures"][0], "what": "later", "commit": "abc1234"})
    path.write_text(yaml.safe_dump(data))
    rows = [line for line in verify.table(verify.load_figures(path)).splitlines()
            if line.startswith("| T |")]
    assert len(rows) == 2
    assert "(at abc1234)" in rows[1] and "(at " not in rows[0]
