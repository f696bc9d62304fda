"""The gait screen: draws inside its box, the rounding it writes, a small run end to end."""

from __future__ import annotations

import csv
import dataclasses
import json

import numpy as np
import pytest

from drake_ferl import gait_screen
from drake_ferl.config import GaitConfig
from drake_ferl.config_io import load_config
from drake_ferl.feasibility import check_gait


def test_draws_lie_in_the_box_at_the_drawn_speed():
    box = gait_screen.ScreenBox()
    rng = np.random.default_rng(0)
    for _ in range(50):
        config = gait_screen.draw_gait(rng, box)
        assert box.speed[0] <= config.nominal_speed <= box.speed[1]
        for field in dataclasses.fields(box):
            if field.name != "speed":
                low, high = getattr(box, field.name)
                assert low <= getattr(config, field.name) <= high, field.name
        assert config.ramp_time == config.period  # the ramp lasts one cycle


def test_same_seed_same_draws():
    box = gait_screen.ScreenBox()
    a = [gait_screen.draw_gait(np.random.default_rng(3), box) for _ in range(2)]
    assert a[0] == a[1]


def test_draws_keep_the_base_outside_the_box():
    """A base's fields outside the box survive every draw; the box's are drawn as without it
    (the same seed gives the same numbers); the settings' trunk plan and ramp replace the base's."""
    box = gait_screen.ScreenBox()
    base = GaitConfig(trunk_plan="zmp", zmp_corrections=2, zmp_cycle="exact", swing_space="joint",
                      swing_ramp=0.15, double_support_ratio=0.0)
    plain = gait_screen.draw_gait(np.random.default_rng(5), box)
    drawn = gait_screen.draw_gait(np.random.default_rng(5), box, base)
    assert (drawn.trunk_plan, drawn.zmp_corrections, drawn.zmp_cycle, drawn.swing_space,
            drawn.swing_ramp) == ("zmp", 2, "exact", "joint", 0.15)
    assert (drawn.period, drawn.step_length, drawn.double_support_ratio) == (
        plain.period, plain.step_length, plain.double_support_ratio)
    settings = gait_screen.ScreenSettings(swing_ramp=0.25)
    assert gait_screen.screen_base(settings, base).swing_ramp == 0.25
    assert gait_screen.screen_base(settings, base).zmp_cycle == "exact"
    assert gait_screen.screen_base(gait_screen.ScreenSettings()).trunk_plan == "sinusoid"


def test_the_walking_stages_play_the_capture_step_when_asked(monkeypatch):
    """Stages 2 and 3 hand the walking check a scenario with the feedback enabled (whatever
    the file said) and the file's fields; without it, the time-based reference."""
    from drake_ferl.config import CaptureStepConfig
    from drake_ferl.walk_alone import WalksAlone

    seen = []

    def record(self, config, seconds, seeds, scenario=None):
        seen.append(scenario.control.capture_step)
        return type("Check", (), {"feasible": False, "extra": {"worst_margin_deg": -1.0}})()

    monkeypatch.setattr(WalksAlone, "run", record)
    settings = gait_screen.ScreenSettings(draws=60, seed=1, samples=40)
    capture = CaptureStepConfig(gain=0.5, nominal_velocity="plan")
    gait_screen.screen(gait_screen.ScreenBox(), settings, progress=lambda _: None,
                       capture_step=capture)
    assert seen and all(c.enabled and c.gain == 0.5 and c.nominal_velocity == "plan"
                        for c in seen)
    seen.clear()
    gait_screen.screen(gait_screen.ScreenBox(), settings, progress=lambda _: None)
    assert seen and not any(c.enabled for c in seen)


def test_with_mujoco_walk_a_walker_must_walk_in_both_simulators(monkeypatch):
    """--mujoco-walk: stage 2 plays MuJoCo only for Drake's walkers, and keeps none that falls
    there; without it, MuJoCo is never played."""
    from drake_ferl.walk_alone import WalksAlone
    from drake_ferl.walk_alone_mujoco import WalksAloneMujoco

    played = {"drake": 0, "mujoco": 0}

    def check(engine, feasible):
        def run(self, config, seconds, seeds, scenario=None):
            played[engine] += 1
            return type("Check", (), {"feasible": feasible,
                                      "extra": {"worst_margin_deg": 10.0, "survived": 0}})()
        return run

    monkeypatch.setattr(WalksAlone, "run", check("drake", True))
    monkeypatch.setattr(WalksAloneMujoco, "run", check("mujoco", False))
    quiet = {"progress": lambda _: None}
    both = gait_screen.ScreenSettings(draws=60, seed=1, samples=40, mujoco_walk=True)
    result = gait_screen.screen(gait_screen.ScreenBox(), both, **quiet)
    feasible = sum(r["feasible"] for r in result["rows"])
    assert feasible > 0 and played == {"drake": feasible, "mujoco": feasible}
    assert result["walkers"] == [] and result["best"] is None
    played.update(drake=0, mujoco=0)
    drake_only = gait_screen.ScreenSettings(draws=60, seed=1, samples=40, min_balance=1e9)
    result = gait_screen.screen(gait_screen.ScreenBox(), drake_only, **quiet)
    assert played["mujoco"] == 0 and len(result["walkers"]) == feasible


def test_rounding_keeps_four_significant_digits():
    config = GaitConfig(period=0.693512, step_length=0.0472391)
    r = gait_screen.rounded(config)
    assert (r.period, r.step_length) == (0.6935, 0.04724)


@pytest.mark.slow  # about 17 s: a whole screen, walking and verifying
def test_a_small_screen_writes_its_records_and_a_verified_walker(tmp_path):
    """120 draws of seed 1 hold a few feasible gaits; stage 3 re-checks the walkers at 400
    samples after rounding (one of them fails there) and keeps the fastest that passes."""
    out = tmp_path / "screen"
    status = gait_screen.main(["--out", str(out), "--draws", "120", "--seed", "1",
                               "--walk-seconds", "2", "--walk-seeds", "1", "--verify", "3",
                               "--verify-seconds", "3", "--verify-seeds", "1",
                               "--min-balance", "0"])
    assert status == 0
    rows = list(csv.DictReader((out / "screen.csv").open()))
    assert len(rows) == 120
    data = json.loads((out / "walkers.json").read_text())
    assert data["feasible"] == sum(r["feasible"] == "True" for r in rows) > 0
    assert data["settings"]["draws"] == 120 and "--draws 120" in data["command"]
    best = load_config(GaitConfig, out / "best.yaml")
    assert check_gait(best).feasible  # independent of the screen's own records
    assert data["best"]["survived"] == data["best"]["rollouts"] == 1
    speeds = [v["nominal_speed"] for v in data["verified"] if v["feasible"] and v["survived"]]
    assert data["best"]["nominal_speed"] == max(speeds)


@pytest.mark.parametrize(("argv", "message"), [
    (["--draws", "0"], "--draws, --walk-seeds, --verify and --verify-seeds must be >= 1"),
    (["--walk-seconds", "0"], "--walk-seconds and --verify-seconds must be > 0"),
    (["--box", "period", "0.9", "0.5"], "box period needs finite LOW < HIGH, got 0.9 0.5"),
    (["--box", "perod", "0.5", "0.9"], "perod"),
    (["--trunk-plan", "spline"], "--trunk-plan must be one of sinusoid, zmp, got 'spline'"),
    (["--swing-ramp", "0.7"], "--swing-ramp must be in (0, 0.5], got 0.7"),
    (["--base", "no_such_gait.yaml"], "no_such_gait.yaml"),
    (["--capture-step", "no_such_feedback.yaml"], "no_such_feedback.yaml"),
])
def test_bad_input_exits_2(tmp_path, argv, message, capsys):
    assert gait_screen.main(["--out", str(tmp_path / "x"), *argv]) == 2
    assert message in capsys.readouterr().err
