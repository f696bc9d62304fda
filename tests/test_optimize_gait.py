"""The gait optimiser: its result passes the feasibility pass at the requested speed, it improves
on its starting point, and bad or impossible requests give the promised exit statuses.

Independent truths used here: the feasibility pass itself (``check_gait`` and its CLI, run on the
written YAML), the objective recomputed from the pass's reported worst margins and the sole's
contact points, and the definition of the nominal speed (2 * step_length / period).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from drake_ferl import feasibility, optimize_gait, play
from drake_ferl.config import GaitConfig
from drake_ferl.config_io import ConfigError, load_config
from drake_ferl.feasibility import check_gait
from drake_ferl.feasibility_checks import CHECKS
from drake_ferl.gait_search import (
    CONSTRAINTS,
    FREE_PARAMETERS,
    GaitBounds,
    GaitProblem,
    SearchSettings,
    latin_hypercube,
    margin_scales,
    sample_margins,
    start_points,
)
from drake_ferl.whole_body import whole_body_model

# A small search budget: enough to find a feasible gait at 0.125 m/s, a few seconds of work.
# At 120 samples per cycle numpy 2.5 led the search to a gait that passed at that sampling
# and missed the 400-sample verification by 1.3 mm of balance (numpy 2.4 did not); 160
# samples pass with both.
FAST = ["--starts", "2", "--screen", "32", "--max-evals", "80", "--samples", "160"]
SPEED = 0.125  # m/s: the hand-set gait's nominal speed, so the optimiser's start is that gait
HAND_GAIT = "drake_ferl/configs/gait_hand.yaml"  # infeasible: a start the optimiser must improve


@pytest.fixture(scope="module")
def model():
    return whole_body_model()


@pytest.fixture(scope="module")
def optimised(tmp_path_factory):
    """One optimisation through the CLI, shared by the tests that read its outputs."""
    folder = tmp_path_factory.mktemp("opt")
    out, report = folder / "gait.yaml", folder / "result.json"
    status = optimize_gait.main(["--speed", str(SPEED), *FAST, "--base", HAND_GAIT,
                                 "--walk-seconds", "3", "--walk-seeds", "1",
                                 "--out", str(out), "--json", str(report)])
    return status, out, json.loads(report.read_text())


def _objective(report, scales: dict[str, float]) -> float:
    """min(balance / half sole width, torque margin / effort limit) + 0.1 * their mean."""
    b = report.checks["balance"].worst_margin / scales["balance"]
    e = report.checks["effort"].worst_margin / scales["effort"]
    return min(b, e) + 0.1 * (b + e) / 2


def test_result_passes_check_gait_at_the_requested_speed(optimised, model):
    status, out, data = optimised
    assert data["feasible"], data["message"]
    assert status == (0 if data["walks"] else 1)  # exit 0 only when it also walks alone
    config = load_config(GaitConfig, out)
    assert config.nominal_speed == pytest.approx(SPEED, abs=1e-4)
    assert 2 * config.step_length / config.period == pytest.approx(SPEED, abs=1e-4)
    report = check_gait(config, model=model)  # the pass's own default sampling (400)
    assert report.feasible, report.summary()
    bounds = GaitBounds()
    for name in FREE_PARAMETERS:
        lo, hi = bounds.interval(name)
        assert lo - 1e-9 <= getattr(config, name) <= hi + 1e-9, name
    # The required friction is met too (the optimiser's extra constraint).
    contact = report.checks["contact"].extra
    assert contact["max_friction_ratio"] <= contact["sole_friction"]


def test_result_improves_the_objective_over_its_start(optimised, model):
    status, out, data = optimised
    start = GaitConfig(**data["start"]["gait"])
    assert start == load_config(GaitConfig, HAND_GAIT)  # --base, already at SPEED
    scales = margin_scales(model)
    assert scales["balance"] == pytest.approx(24.5)  # half of the 49 mm between contact points
    start_report = check_gait(start, model=model)
    result_report = check_gait(load_config(GaitConfig, out), model=model)
    before, after = _objective(start_report, scales), _objective(result_report, scales)
    assert data["start"]["objective"] == pytest.approx(before, abs=1e-9)
    assert data["objective"] == pytest.approx(after, abs=1e-9)
    assert after > before + 0.5  # from about -0.97 (the hand gait's ZMP leaves the foot) to > 0
    assert not start_report.feasible and result_report.feasible
    assert result_report.checks["balance"].worst_margin > 0 > start_report.checks["balance"].worst_margin


def test_json_has_parameters_margins_speed_and_optimizer_status(optimised):
    _, _, data = optimised
    assert data["speed"] == SPEED and data["mode"] == "speed"
    assert set(data["parameters"]) == {"step_length", *FREE_PARAMETERS}
    for name in CHECKS:
        assert data["margins"][name]["feasible"] is True
        assert isinstance(data["margins"][name]["worst_margin"], float)
    assert data["margins"]["friction"]["feasible"] is True
    opt = data["optimizer"]
    assert opt["method"] == "COBYLA" and opt["status"] == "feasible"
    assert opt["iterations"] > 0 and opt["evaluations"] >= opt["iterations"]
    assert {p["phase"] for p in opt["phases"]} == {1, 2}
    assert all(isinstance(p["message"], str) for p in opt["phases"])


def test_written_yaml_round_trips_into_the_feasibility_cli_and_play(optimised, tmp_path):
    _, out, data = optimised
    config = load_config(GaitConfig, out)
    assert GaitConfig(**data["gait"]) == config
    report = tmp_path / "feasibility.json"
    walks = data["walks_alone"]["feasible"]  # the simulated check, on 1 seed for 3 s
    assert data["walks"] is walks and data["walks_alone"]["seconds"] == 3.0
    assert feasibility.main(["--gait", str(out), "--json", str(report), "--walk-seconds", "3",
                             "--walk-seeds", "1"]) == (0 if walks else 1)
    checked = json.loads(report.read_text())
    assert checked["walks_alone"]["feasible"] is walks  # the same rollout, the same verdict
    checked["feasible"] = all(checked[name]["feasible"] for name in CHECKS)
    assert checked["feasible"] is True
    for name in CHECKS:
        assert checked[name]["worst_margin"] == pytest.approx(data["margins"][name]["worst_margin"])
    summary = tmp_path / "play.json"
    assert play.main(["--gait", str(out), "--seconds", "0.2", "--json", str(summary)]) == 0
    assert json.loads(summary.read_text())["nominal_speed"] == pytest.approx(SPEED, abs=1e-4)


def test_an_impossible_speed_is_infeasible_with_the_best_margin(tmp_path, capsys):
    report = tmp_path / "r.json"
    out = tmp_path / "never.yaml"
    status = optimize_gait.main(["--speed", "2", *FAST, "--json", str(report), "--out", str(out)])
    assert status == 1
    text = capsys.readouterr().out
    assert "infeasible: no gait within the bounds reaches 2 m/s" in text
    assert "worst normalised margin of -" in text and "reach" in text
    assert not out.exists()  # an infeasible gait is not written as a gait file
    data = json.loads(report.read_text())
    assert data["feasible"] is False and data["optimizer"]["status"] == "infeasible"
    assert data["worst_normalized_margin"] < 0
    assert data["margins"]["reach"]["worst_margin"] < 0  # steps of 0.5 m or more: out of reach
    assert "reach" in data["failed"]


@pytest.mark.parametrize(("argv", "message"), [
    (["--speed", "-0.1"], "--speed must be a finite speed > 0 m/s, got -0.1"),
    (["--speed", "0"], "got 0.0"),
    (["--speed", "nan"], "got nan"),
    (["--speeds", "0.1", "-1"], "--speeds must be a finite speed > 0 m/s, got -1.0"),
    (["--speed", "0.1", "--starts", "0"], "starts must be >= 1, got 0"),
    (["--speed", "0.1", "--samples", "10"], "samples must be >= 40, got 10"),
    (["--speed", "0.1", "--free", "period", "bogus"], "bogus"),
    (["--speed", "0.1", "--out", "gait.txt"], "--out must name a .yaml file, got gait.txt"),
    (["--max-speed", "--speed-range", "0.3", "0.1"], "LOW < HIGH, got 0.3 0.1"),
    (["--max-speed", "--speed-tol", "0"], "--speed-tol must be > 0 m/s, got 0.0"),
    (["--speed", "0.1", "--speed-tol", "0.01"], "go with --max-speed"),
    (["--speed", "0.1", "--base", "/nonexistent/gait.yaml"], "/nonexistent/gait.yaml does not exist"),
    (["--speed", "0.1", "--bound", "perod", "0", "1"], "--bound: unknown parameter 'perod'"),
    (["--speed", "0.1", "--bound", "period", "1", "0.5"], "lower < upper, got (1.0, 0.5)"),
    (["--speed", "0.1", "--bound", "period", "0.5", "x"], "LOW and HIGH must be numbers, got '0.5' 'x'"),
    (["--speed", "0.1", "--walk-seconds", "-2"], "--walk-seeds >= 1, got -2.0 and 3"),
    (["--speed", "0.1", "--walk-seconds", "0", "--mujoco-walk"], "it needs --walk-seconds > 0"),
])
def test_bad_input_exits_2_naming_the_value(argv, message, capsys):
    assert optimize_gait.main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_malformed_base_yaml_names_the_field(tmp_path, capsys):
    base = tmp_path / "base.yaml"
    base.write_text("period: fast\n")
    assert optimize_gait.main(["--speed", "0.1", "--base", str(base)]) == 2
    assert "config field period must be a number, got 'fast'" in capsys.readouterr().err
    base.write_text("perod: 1.0\n")
    assert optimize_gait.main(["--speed", "0.1", "--base", str(base)]) == 2
    assert "unknown config field perod" in capsys.readouterr().err
    base.write_text("period: [1.0\n")
    assert optimize_gait.main(["--speed", "0.1", "--base", str(base)]) == 2
    assert "is not valid YAML" in capsys.readouterr().err


def test_argparse_rejects_a_non_number_speed():
    with pytest.raises(SystemExit) as exit_info:
        optimize_gait.main(["--speed", "fast"])
    assert exit_info.value.code == 2


# --- the pieces ------------------------------------------------------------------------------

def test_sample_margins_agree_with_the_checks(model):
    """The per-sample constraints the optimiser uses have the pass's worst margins as minima."""
    for config in (GaitConfig(), GaitConfig(period=0.6, step_length=0.08, sway_amplitude=0.01)):
        report = check_gait(config, samples=120, model=model)
        per_sample = sample_margins(report)
        for name in CHECKS:
            assert per_sample[name].shape == (120,)
            assert per_sample[name].min() == pytest.approx(report.checks[name].worst_margin, abs=1e-9)
        contact = report.checks["contact"].extra
        assert per_sample["friction"].min() == pytest.approx(
            contact["sole_friction"] - contact["max_friction_ratio"], abs=1e-9)


def test_unreachable_gait_has_no_sample_margins(model):
    report = check_gait(GaitConfig(step_length=0.3), samples=40, model=model)
    assert sample_margins(report) is None


def test_the_speed_fixes_the_step_length(model):
    problem = GaitProblem(0.2, GaitConfig(), SearchSettings(), model)
    for z in latin_hypercube(5, len(problem.free), np.random.default_rng(3)):
        config = problem.config_at(z)
        assert config.nominal_speed == pytest.approx(0.2, abs=2e-5)
        assert problem.to_unit(config) == pytest.approx(z, abs=1e-3)  # rounded to the YAML's digits


def test_latin_hypercube_fills_every_slice():
    points = latin_hypercube(16, 3, np.random.default_rng(0))
    assert points.shape == (16, 3) and (0 <= points).all() and (points < 1).all()
    for axis in range(3):
        assert sorted(np.floor(points[:, axis] * 16).astype(int)) == list(range(16))


def test_starts_come_from_the_seeded_generator_only(model):
    settings = SearchSettings(starts=3, screen=8, screen_samples=40)

    def starts(seed: int) -> list[np.ndarray]:
        problem = GaitProblem(0.1, GaitConfig(), settings, model)
        return start_points(problem, (), np.random.default_rng(seed))

    first, again, other = starts(5), starts(5), starts(6)
    assert len(first) == 3
    assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))
    assert not all(np.array_equal(a, b) for a, b in zip(first, other, strict=True))
    for a in first:
        assert all(np.linalg.norm(a - b) >= settings.start_spacing for b in first if b is not a)


def test_bound_flags_replace_only_the_named_intervals():
    bounds = optimize_gait._bounds([["sway_amplitude", "0", "0.025"], ["period", "0.5", "0.8"]])
    assert bounds.sway_amplitude == (0.0, 0.025) and bounds.period == (0.5, 0.8)
    assert bounds.stance_width == GaitBounds().stance_width


@pytest.mark.parametrize("bad", [dict(period=(1.0, 0.5)), dict(period=(0.0, 1.0)),
                                 dict(double_support_ratio=(0.2, 1.0))])
def test_bad_bounds_are_refused(bad):
    with pytest.raises(ConfigError):
        GaitBounds(**bad)


def test_bad_settings_are_refused():
    with pytest.raises(ConfigError, match="free parameters"):
        SearchSettings(free=("period", "period"))
    with pytest.raises(ConfigError, match="rhoend"):
        SearchSettings(rhobeg=0.01, rhoend=0.1)
    with pytest.raises(ConfigError, match="speed must be a finite number > 0 m/s, got -1"):
        from drake_ferl.gait_search import optimize_at_speed

        optimize_at_speed(-1.0)
    assert math.isfinite(SearchSettings().rhobeg)


# --- slower: several speeds and the fastest-speed search -------------------------------------------

@pytest.mark.slow
def test_speeds_writes_gaits_table_json_and_plot(tmp_path):
    out = tmp_path / "speeds"
    status = optimize_gait.main(["--speeds", "0.1", "2", *FAST, "--out-dir", str(out)])
    assert status == 0  # 0.1 m/s is feasible, 2 m/s is not
    data = json.loads((out / "speeds.json").read_text())
    assert data["feasible"] == [True, False] and data["fastest_feasible"] == 0.1
    assert load_config(GaitConfig, out / "gait_v0.100.yaml").nominal_speed == pytest.approx(0.1, abs=1e-4)
    assert not (out / "gait_v2.000.yaml").exists()
    table = (out / "speeds.md").read_text()
    assert "| 0.1 | yes |" in table and "| 2 | **no** |" in table
    assert (out / "margins_vs_speed.png").stat().st_size > 10_000


@pytest.mark.slow
def test_max_speed_bisection_brackets_the_fastest_feasible_speed(tmp_path):
    report = tmp_path / "fastest.json"
    status = optimize_gait.main(["--max-speed", "--speed-range", "0.1", "1.0", "--speed-tol", "0.05",
                                 *FAST, "--walk-seconds", "0", "--json", str(report)])
    data = json.loads(report.read_text())
    assert status == 0 and data["feasible"] and "walks_alone" not in data
    fastest, above = data["fastest_feasible"], data["first_infeasible"]
    assert 0.1 <= fastest < above <= 1.0 and above - fastest <= 0.05 + 1e-9
    assert data["nominal_speed"] == pytest.approx(fastest, abs=1e-4)


def test_a_gait_at_the_edge_of_reach_does_not_crash_the_search(model):
    """A step length whose ankle targets are just reachable at every sample can be out of reach
    at the rates' central-difference stencil (t +- 10 us), where ``check_gait`` raises; the
    optimiser counts such a gait as out of reach by a hair instead of crashing."""
    from drake_ferl.gait import SinusoidalGait
    from drake_ferl.gait_posing import reach_margin

    robot = model.robot

    def worst_reach(step: float) -> float:
        gait = SinusoidalGait(GaitConfig(step_length=step), robot, validate=False)
        paths = gait.foot_paths(gait.sample_cycle(40))
        return min(reach_margin(paths.left, robot.legs["left"]).min(),
                   reach_margin(paths.right, robot.legs["right"]).min())

    lo, hi = 0.05, 0.3  # reachable, unreachable
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if worst_reach(mid) > 0 else (lo, mid)
    problem = GaitProblem(0.1, GaitConfig(), SearchSettings(), model)
    report, evaluation = problem.evaluate_config(GaitConfig(step_length=lo), samples=40)
    if report is None:
        assert evaluation.margins["reach"] < 0 and evaluation.worst < -1.0
    else:
        assert report.checks["reach"].worst_margin >= 0


def test_an_unreachable_gait_with_the_zmp_trunk_plan_counts_as_out_of_reach(model):
    """The ZMP trunk plan poses the robot when it is planned, so an out-of-reach gait raises
    there too; the search scores it by the reach margin of its feet without the plan's shift."""
    gait = GaitConfig(trunk_plan="zmp", step_length=0.09, period=0.6, ramp_time=0.6)
    with pytest.raises(ValueError, match="out of reach"):
        check_gait(gait, model=model, samples=40)
    problem = GaitProblem(0.3, GaitConfig(), SearchSettings(), model)
    report, evaluation = problem.evaluate_config(gait, samples=40)
    assert report is None and evaluation.margins["reach"] < 0 and evaluation.worst < -1.0


def test_the_bisection_counts_a_speed_out_of_reach_as_infeasible(monkeypatch):
    """A speed at which every gait found is out of reach (optimize_at_speed raises) is an
    infeasible speed of the bisection, not the end of the search."""
    from types import SimpleNamespace

    from drake_ferl.gait_search import speeds

    def fake(v, *args, **kwargs):
        if v > 0.25:
            raise RuntimeError(f"check_gait failed on every gait found at {v} m/s")
        return SimpleNamespace(feasible=v <= 0.2, worst_margin=0.2 - v, config=GaitConfig(),
                               speed=v)

    monkeypatch.setattr(speeds, "optimize_at_speed", fake)
    search = speeds.fastest_feasible(0.1, 0.4, 0.01)
    assert (0.4, False, -math.inf) in search.tried
    assert 0.19 <= search.fastest.speed <= 0.2 < search.first_infeasible <= 0.21


def test_the_clearance_constraint_is_kept_for_the_joint_space_swing_only(model):
    """The paper's swing keeps its sole level above its lifted ankle (clearance ~0 by
    construction, which COBYLA would treat as an active constraint); the joint swing does not."""
    paper = GaitProblem(0.2, GaitConfig(), SearchSettings(), model)
    joint = GaitProblem(0.2, GaitConfig(swing_space="joint"), SearchSettings(friction=False), model)
    assert "clearance" not in paper.constraint_names and "friction" in paper.constraint_names
    assert "clearance" in joint.constraint_names and "friction" not in joint.constraint_names
    assert set(paper.constraint_names) | {"clearance"} == set(CONSTRAINTS)


def test_the_walk_check_in_both_simulators_needs_both(monkeypatch):
    """--mujoco-walk: the chosen gait walks only when it walks in Drake and in MuJoCo. The
    default gait walks in both (analysis/gait_walk_0.3/mujoco_walk/); with MuJoCo's verdict
    turned to a fall, the result no longer walks, and both verdicts are in the JSON."""
    import argparse
    import dataclasses
    import types

    from drake_ferl import walk_alone_mujoco

    args = argparse.Namespace(walk_seconds=2.0, walk_seeds=1, mujoco_walk=True)
    result = types.SimpleNamespace(config=GaitConfig(), feasible=True)
    both = optimize_gait._walk_check(args, result)
    assert both["walks"] is True
    assert both["walks_alone"]["feasible"] and both["walks_alone_mujoco"]["feasible"]
    run = walk_alone_mujoco.WalksAloneMujoco.run
    monkeypatch.setattr(walk_alone_mujoco.WalksAloneMujoco, "run",
                        lambda self, *a, **k: dataclasses.replace(run(self, *a, **k),
                                                                  feasible=False))
    drake_only = optimize_gait._walk_check(args, result)
    assert drake_only["walks"] is False and drake_only["walks_alone"]["feasible"] is True
    assert optimize_gait._walk_check(argparse.Namespace(walk_seconds=2.0, walk_seeds=1,
                                                        mujoco_walk=False), result) == {
        "walks": True, "walks_alone": both["walks_alone"]}
