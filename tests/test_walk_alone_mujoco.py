"""walks_alone_mujoco: the reference gait played alone in MuJoCo, as a feasibility check."""

from __future__ import annotations

import json

from helpers import EXACT_CYCLE

from drake_ferl import feasibility
from drake_ferl.config import CaptureStepConfig, GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.walk_alone import WalksAlone, walking_scenario
from drake_ferl.walk_alone_mujoco import WalksAloneMujoco

STEP_72_5 = EXACT_CYCLE / "step_length" / "step72.5.yaml"
ROLL_LIFT = EXACT_CYCLE / "capture_step_roll_lift.yaml"


def test_the_default_gait_walks_alone_in_mujoco():
    """Ground truth from MuJoCo itself: the paper's default reference walks 25 s alone there
    at every step from 1 ms down (analysis/sim2sim/step_convergence/)."""
    check = WalksAloneMujoco().run(GaitConfig(), seconds=3.0, seeds=(0,))
    assert check.feasible and check.worst_margin == 0.0
    assert check.extra["survived"] == 1 and check.extra["per_seed"][0]["survival_time"] == 3.0
    assert check.extra["mean_distance_x"] > 0.15  # it went forward, about the plan's 0.136 m/s


def test_a_reference_that_walks_in_drake_only_fails_in_mujoco():
    """The 72.5 mm roll-lift reference passes Drake's walking check (10 s from seeds 0-2), and
    in MuJoCo seed 0 falls after 3.3 s (both measured with --mujoco-walk,
    analysis/gait_walk_0.3/mujoco_walk/): the two checks see different simulators."""
    gait = load_config(GaitConfig, STEP_72_5)
    scenario = walking_scenario(load_config(CaptureStepConfig, ROLL_LIFT))
    assert WalksAlone().run(gait, seconds=4.0, seeds=(0,), scenario=scenario).feasible
    mujoco = WalksAloneMujoco().run(gait, seconds=4.0, seeds=(0,), scenario=scenario)
    assert not mujoco.feasible and mujoco.extra["survived"] == 0
    fell_at = mujoco.extra["per_seed"][0]["survival_time"]
    assert 1.0 < fell_at < 4.0 and mujoco.worst_margin == fell_at - 4.0
    assert "fell at" in mujoco.where


def test_cli_mujoco_walk_joins_the_verdict_and_needs_the_walk(tmp_path, capsys):
    out = tmp_path / "report.json"
    argv = ["--gait", str(STEP_72_5), "--capture-step", str(ROLL_LIFT), "--samples", "80",
            "--walk-seconds", "4", "--walk-seeds", "1"]
    assert feasibility.main([*argv, "--json", str(out)]) == 0  # Drake's walk alone passes
    assert feasibility.main([*argv, "--mujoco-walk", "--json", str(out)]) == 1
    data = json.loads(out.read_text())
    assert data["walks_alone"]["feasible"] is True
    assert data["walks_alone_mujoco"]["feasible"] is False
    assert data["failed"] == ["walks_alone_mujoco"]
    assert data["walks_alone_mujoco"]["capture_step"]["roll_lift_gain"] == 1.5
    assert "walks_alone_mujoco FAIL" in capsys.readouterr().out
    assert feasibility.main(["--walk-seconds", "0", "--mujoco-walk"]) == 2
    assert "--mujoco-walk plays the walking check in MuJoCo too" in capsys.readouterr().err
