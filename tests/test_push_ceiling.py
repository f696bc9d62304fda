"""push_ceiling: its summary by hand, bad input, and a small run that resumes."""

from __future__ import annotations

import json

import pytest

from drake_ferl import push_ceiling
from drake_ferl.statistics import wilson_interval


def test_summary_counts_survivors_per_ceiling():
    def episodes(fell: list[bool]) -> dict:
        return {"episodes": [{"fell": f, "survival_time": 5.0 if f else 25.0, "mean_vx": 0.1}
                             for f in fell]}

    table = push_ceiling.summarize({"a": {100.0: episodes([True, True, False, True]),
                                          50.0: episodes([False, False, True, False])}})
    low, high = table["a"]
    assert (low["ceiling"], low["survived"], low["n"]) == (50.0, 3, 4)
    assert high["p"] == 0.25 and high["mean_survival_time"] == pytest.approx(10.0)
    assert low["ci95"] == pytest.approx(wilson_interval(3, 4))


@pytest.mark.parametrize(("args", "message"), [
    ([], "give RUN_DIR(s), --reference-only, or both"),
    (["--reference-only", "--episodes", "0"], "--episodes must be >= 1, got 0"),
    (["--reference-only", "--ceilings", "5"], "--ceilings 5 is below --force-min 10"),
    (["--gait", "g.yaml", "/nonexistent"], "--gait needs --reference-only"),
    (["/nonexistent/run"], "run folder /nonexistent/run does not exist"),
])
def test_bad_input_exits_two(tmp_path, capsys, args, message):
    assert push_ceiling.main([*args, "--out", str(tmp_path / "out")]) == 2
    assert message in capsys.readouterr().err


def test_a_small_run_writes_its_results_and_resumes(tmp_path, capsys):
    out = tmp_path / "out"
    argv = ["--reference-only", "--ceilings", "15", "300", "--episodes", "1", "--out", str(out)]
    assert push_ceiling.main(argv) == 0
    first = (out / "reference" / "ceiling_300.json").read_text()
    assert json.loads(first)["settings"]["perturbation"]["force_max"] == 300.0
    rows = json.loads((out / "summary.json").read_text())["policies"]["reference"]
    assert [r["ceiling"] for r in rows] == [15.0, 300.0] and all(r["n"] == 1 for r in rows)
    assert (out / "survival_vs_ceiling.png").is_file()
    capsys.readouterr()
    assert push_ceiling.main(argv) == 0  # everything is there: nothing is simulated again
    assert "ceiling" not in capsys.readouterr().out.split("wrote")[0]
    assert (out / "reference" / "ceiling_300.json").read_text() == first
    assert push_ceiling.main([*argv[:-4], "--episodes", "2", "--out", str(out)]) == 2
