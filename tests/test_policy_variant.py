"""scripts/policy_variant.py: a policy folder copied with settings changed, and typos refused."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
from helpers import make_run_folder

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "policy_variant.py"


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True,
                          cwd=ROOT)


def test_the_copy_plays_the_same_policy_on_the_changed_scenario(tmp_path):
    from drake_ferl.policy_io import load_policy

    source = make_run_folder(tmp_path / "source")
    out = tmp_path / "variant"
    done = _run(str(source), str(out), "scenario.control.capture_step.reverse_gain=6",
                "scenario.sim.servo_torque_speed=true")
    assert done.returncode == 0, done.stderr
    original, variant = load_policy(source), load_policy(out)
    assert variant.scenario.control.capture_step.reverse_gain == 6.0
    assert variant.scenario.sim.servo_torque_speed is True
    assert original.scenario.gait == variant.scenario.gait
    obs = np.linspace(-1, 1, 20)
    np.testing.assert_array_equal(original.act(obs), variant.act(obs))


def test_bad_settings_exit_2_and_leave_nothing(tmp_path):
    source = make_run_folder(tmp_path / "source")
    for setting, named in (("scenario.control.capture_step.revers_gain=6", "revers_gain"),
                           ("scenario.contrl.weight=0.4", "'contrl'"),
                           ("scenario.control.capture_step.reverse_gain=-1", "-1.0"),
                           ("reverse_gain", "KEY=VALUE")):
        out = tmp_path / "variant"
        done = _run(str(source), str(out), setting)
        assert done.returncode == 2 and named in done.stderr, (setting, done.stderr)
        assert not out.exists()
