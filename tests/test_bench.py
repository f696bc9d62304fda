"""The bench's command line: bad input is named before anything is measured (its figures are
measured by running it, never in the tests)."""

from __future__ import annotations

import pytest

from drake_ferl import bench


@pytest.mark.parametrize(("argv", "message"), [
    (["--train-timesteps", "0"], "--train-timesteps must be >= 1, got 0"),
    (["--repeats", "0"], "--repeats >= 1"),
    (["--baseline-tree", "/nonexistent"], "--baseline-tree /nonexistent has no drake_ferl/train.py"),
    (["--json", "/sys/b.json"], "output folder /sys is not writable"),
])
def test_bad_bench_arguments_exit_2(argv, message, capsys):
    assert bench.main(argv) == 2
    assert message in capsys.readouterr().err


def test_a_tree_whose_code_python_does_not_import_is_refused(tmp_path, capsys):
    """A folder with a drake_ferl/train.py that is no package: the bench would otherwise time
    the installed code under the baseline's name."""
    (tmp_path / "drake_ferl").mkdir()
    (tmp_path / "drake_ferl" / "train.py").write_text("")
    assert bench.main(["--baseline-tree", str(tmp_path)]) == 2
    assert "does not import drake_ferl from it" in capsys.readouterr().err
