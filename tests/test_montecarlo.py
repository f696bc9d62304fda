"""The Monte Carlo push analysis: sampling, statistics, determinism, resume, physics, CLI errors."""

from __future__ import annotations

import importlib.util
import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from drake_ferl.config import GaitConfig, Scenario
from drake_ferl.config_io import ConfigError, to_dict
from drake_ferl.montecarlo import (
    AXIS_DIRECTIONS,
    RECORDS_FILE,
    SETTINGS_FILE,
    SUMMARY_FILE,
    MonteCarloConfig,
    PolicySpec,
    direction_vector,
    main,
    push_cycle,
    read_records,
    recover_time,
    run_trial,
    sample_trial,
    trial_rng,
)
from drake_ferl.statistics import wilson_interval

POLICY_DIR = Path(__file__).resolve().parent.parent / "analysis" / "policies" / "ferl_walk_w0.2"
TRIALS = 4
BASE_ARGS = ["--reference-only", "--trials", str(TRIALS), "--horizon", "1.5", "--seed", "7"]
# Per-trial fields that must not depend on scheduling (all of them: records hold no timings).
TRIAL_KEYS = ("policy", "index", "force", "magnitude", "duration", "impulse", "direction", "phase",
              "time", "survived", "fall_time", "recover_time", "distance_x", "lateral_drift",
              "peak_tilt", "pushes")


def _records(out: Path) -> list[dict]:
    return sorted(read_records(out / RECORDS_FILE), key=lambda r: (r["policy"], r["index"]))


@pytest.fixture(scope="module")
def baseline(tmp_path_factory) -> Path:
    """An uninterrupted run of the reference with one worker."""
    out = tmp_path_factory.mktemp("mc") / "one_worker"
    assert main([*BASE_ARGS, "--workers", "1", "--out", str(out)]) == 0
    return out


def test_sampling_stays_in_ranges():
    settings = MonteCarloConfig(force_min=20.0, force_max=250.0, duration_min=0.004,
                                duration_max=0.012, pushes_min=1, pushes_max=3,
                                directions=("x+", "y-", "z+"))
    gait = GaitConfig(period=0.6, ramp_time=0.8)
    cycle = push_cycle(gait)
    assert cycle == 2  # the first whole cycle after a 0.8 s ramp of 0.6 s cycles
    assert push_cycle(GaitConfig()) == 1  # default: ramp = one period, so the second cycle
    counts = set()
    for index in range(200):
        pushes = sample_trial(trial_rng(3, index), settings, gait)
        counts.add(len(pushes))
        for s in pushes:
            assert 20.0 <= s.magnitude <= 250.0
            assert 0.004 <= s.push.duration <= 0.012
            assert 0.0 <= s.phase < 1.0
            assert s.direction in settings.directions
            assert math.isclose(s.push.time, (cycle + s.phase) * gait.period)
            assert cycle * gait.period <= s.push.time < (cycle + 1) * gait.period
            np.testing.assert_allclose(s.push.force, s.magnitude * direction_vector(s.direction))
            assert math.isclose(s.push.impulse, s.magnitude * s.push.duration, rel_tol=1e-12)
    assert counts == {1, 2, 3}
    again = sample_trial(trial_rng(3, 17), settings, gait)
    assert again == sample_trial(trial_rng(3, 17), settings, gait)  # replayable alone
    assert again != sample_trial(trial_rng(3, 18), settings, gait)
    for d in AXIS_DIRECTIONS:
        vector = direction_vector(d)
        assert np.linalg.norm(vector) == 1.0 and vector.sum() in (1.0, -1.0)


def test_wilson_interval_against_the_formula():
    z = 1.959963984540054
    n = 10
    for k in (0, 5, 10):  # closed form: (k + z^2/2 -+ z sqrt(k (n - k) / n + z^2 / 4)) / (n + z^2)
        root = z * math.sqrt(k * (n - k) / n + z * z / 4)
        expected = ((k + z * z / 2 - root) / (n + z * z), (k + z * z / 2 + root) / (n + z * z))
        np.testing.assert_allclose(wilson_interval(k, n), expected, atol=1e-12)
    # Published values: 0/10 -> [0, 0.2775], 5/10 -> [0.2366, 0.7634], 10/10 -> [0.7225, 1].
    np.testing.assert_allclose(wilson_interval(0, 10), (0.0, 0.2775), atol=1e-4)
    np.testing.assert_allclose(wilson_interval(5, 10), (0.2366, 0.7634), atol=1e-4)
    np.testing.assert_allclose(wilson_interval(10, 10), (0.7225, 1.0), atol=1e-4)
    assert wilson_interval(0, 0) is None


def test_recover_time():
    times = np.arange(11) * 0.1
    tilt = np.array([0, 0, 0, 5, 20, 30, 12, 4, 3, 2, 1], dtype=float)
    # last above the threshold at 0.6 s, back under at 0.7 s
    assert recover_time(times, tilt, 0.25, 10.0, fell=False) == pytest.approx(0.7 - 0.25)
    assert recover_time(times, np.zeros(11), 0.25, 10.0, fell=False) == 0.0
    assert recover_time(times, tilt, 0.25, 10.0, fell=True) is None
    assert recover_time(times, np.r_[tilt[:-1], 11.0], 0.25, 10.0, fell=False) is None


def test_same_records_with_one_and_two_workers(baseline, tmp_path):
    out = tmp_path / "two_workers"
    assert main([*BASE_ARGS, "--workers", "2", "--out", str(out)]) == 0
    one, two = _records(baseline), _records(out)
    assert [r["index"] for r in one] == list(range(TRIALS))
    assert [{k: r[k] for k in TRIAL_KEYS} for r in one] == [{k: r[k] for k in TRIAL_KEYS} for r in two]
    assert one == two
    summary = json.loads((baseline / SUMMARY_FILE).read_text())
    stats = summary["policies"]["reference"]["survival"]
    assert stats["n"] == TRIALS and stats["survived"] == sum(r["survived"] for r in one)
    assert sum(b["n"] for b in summary["policies"]["reference"]["by_impulse"]) == TRIALS
    bounds = summary["push_bounds"]  # the ideal controller's, drawn on the impulse plot
    assert bounds["gait"] == to_dict(GaitConfig())  # the reference's own gait
    assert 0 < bounds["bounds"]["forward"]["impulse_Ns"]["0"] < bounds["bounds"]["forward"]["impulse_Ns"]["1"]
    assert (baseline / "survival_vs_impulse.png").stat().st_size > 0
    assert (baseline / "survival_vs_phase_direction.png").stat().st_size > 0


def test_resume_after_a_truncated_file(baseline, tmp_path):
    out = tmp_path / "resumed"
    out.mkdir()
    shutil.copy(baseline / SETTINGS_FILE, out / SETTINGS_FILE)
    lines = (baseline / RECORDS_FILE).read_text().splitlines(keepends=True)
    kept = lines[0]
    (out / RECORDS_FILE).write_text(kept + lines[1][: len(lines[1]) // 2])  # killed mid-write
    assert main([*BASE_ARGS, "--out", str(out)]) == 2  # refused without --resume or --force
    assert main(["--reference-only", "--resume", "--workers", "1", "--out", str(out)]) == 0
    text = (out / RECORDS_FILE).read_text()
    assert text.startswith(kept) and text.count("\n") == TRIALS  # the missing trials only
    assert _records(out) == _records(baseline)
    # Changing what a trial is, on resume, is refused.
    assert main(["--reference-only", "--resume", "--force-range", "5", "50", "--out", str(out)]) == 2


def test_replay_reproduces_a_record(baseline, tmp_path, capsys):
    target = _records(baseline)[2]
    html = tmp_path / "replay.html"
    assert main(["--reference-only", "--replay", "2", "--out", str(baseline), "--html", str(html)]) == 0
    printed = json.loads(capsys.readouterr().out.splitlines()[0])
    for key in ("survived", "fall_time", "distance_x", "lateral_drift", "recover_time", "force"):
        assert printed[key] == target[key], key
    assert "<html" in html.read_text()[:2000].lower()


def test_push_strength_decides_survival():
    """Physical ground truth: a 1-2 N push is nothing, 2000 N sideways for 10 ms is 20 N s on
    a robot of about 1.5 kg."""
    reference = PolicySpec("reference")
    weak = MonteCarloConfig(force_min=1.0, force_max=2.0, horizon=2.0)
    huge = MonteCarloConfig(force_min=2000.0, force_max=2000.0, duration_min=0.01,
                            duration_max=0.01, directions=("y+", "y-"), horizon=2.0)
    for index in range(2):
        calm = run_trial(reference, weak, index)
        assert calm["survived"] and calm["fall_time"] is None and calm["recover_time"] == 0.0
        hit = run_trial(reference, huge, index)
        assert hit["simulator_error"] is None
        assert not hit["survived"] and hit["time"] < hit["fall_time"] <= 2.0
        assert hit["impulse"] == pytest.approx(20.0)


def test_shipped_policy_walks_through_a_weak_push():
    policy = PolicySpec("ferl_walk_w0.2", str(POLICY_DIR))
    record = run_trial(policy, MonteCarloConfig(force_min=1.0, force_max=2.0, horizon=2.0), 0)
    assert record["cycle"] == 2  # its gait: 0.6 s cycles after a 0.8 s ramp
    assert record["survived"] and record["distance_x"] > 0.2


def _config_only_run_folder(path: Path) -> Path:
    path.mkdir()
    (path / "config.yaml").write_text(yaml.safe_dump({"scenario": to_dict(Scenario())}))
    return path


@pytest.mark.parametrize(("extra", "named"), [
    (["--force-range", "300", "10"], "300 10"),
    (["--force-range", "0", "0"], "0 0"),
    (["--trials", "0"], "--trials"),
    (["--horizon", "0"], "--horizon"),
    (["--horizon", "-1"], "-1"),
    (["--duration", "0.01", "0.005"], "--duration"),
    (["--backend", "ray", "--address", "127.0.0.1:1"], None),
])
def test_bad_input_exits_2(tmp_path, capsys, extra, named):
    out = tmp_path / "out"
    assert main(["--reference-only", "--out", str(out), *extra]) == 2
    error = capsys.readouterr().err
    if named is None:  # Ray: unreachable, or (checked first when missing) not installed
        assert "127.0.0.1:1" in error or "pip install drake_ferl[ray]" in error
    else:
        assert named in error
    assert not (out / RECORDS_FILE).exists()


def test_bad_run_folder_and_missing_ray(tmp_path, capsys):
    folder = _config_only_run_folder(tmp_path / "no_model")
    assert main([str(folder), "--out", str(tmp_path / "out")]) == 2
    assert "policy.pt" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_info:  # argparse: --force-range without values
        main(["--reference-only", "--out", str(tmp_path / "out"), "--force-range"])
    assert exit_info.value.code == 2
    if importlib.util.find_spec("ray") is None:
        assert main(["--reference-only", "--backend", "ray", "--out", str(tmp_path / "out")]) == 2
        assert "pip install drake_ferl[ray]" in capsys.readouterr().err


@pytest.mark.slow  # about 15 s: starts a real Ray instance (an optional backend)
def test_ray_backend_matches_local(baseline, tmp_path):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False)
    try:
        out = tmp_path / "ray"
        assert main([*BASE_ARGS, "--backend", "ray", "--out", str(out)]) == 0
    finally:
        ray.shutdown()
    local, remote = _records(baseline), _records(out)
    assert [{k: r[k] for k in TRIAL_KEYS} for r in remote] == [{k: r[k] for k in TRIAL_KEYS} for r in local]


def test_reference_gait_option(tmp_path, capsys):
    from drake_ferl.montecarlo import policy_scenario

    fast = "drake_ferl/configs/gait_fast.yaml"
    assert policy_scenario(PolicySpec("reference", gait=fast)).gait.period == 0.6
    assert policy_scenario(PolicySpec("reference")).gait == GaitConfig()
    assert policy_scenario(PolicySpec("reference", gait=fast)).control.weight == 0.0
    bad = tmp_path / "bad.yaml"
    bad.write_text("perod: 0.6\n")
    assert main(["--reference-only", "--gait", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "perod" in capsys.readouterr().err
    assert main([str(POLICY_DIR), "--gait", fast, "--out", str(tmp_path / "p")]) == 2
    assert "goes with --reference-only" in capsys.readouterr().err


@pytest.mark.parametrize("n", [1, 3, 7, 60, 97])
def test_wilson_ends_are_exact(n):
    """All-fall and all-survive bins: the bound at p must be p itself (the plots draw p - low
    and high - p as error bars, which must not be negative)."""
    assert wilson_interval(0, n)[0] == 0.0 and wilson_interval(n, n)[1] == 1.0
    for k in range(n + 1):
        low, high = wilson_interval(k, n)
        assert low <= k / n <= high


def _children(pid: int) -> set[int]:
    """The processes whose parent is ``pid`` (from /proc)."""
    found = set()
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.add(int(stat.parent.name))
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.parametrize("how", ["SIGTERM", "SIGINT in the background"])
def test_a_stopped_run_leaves_no_worker_behind(tmp_path, how):
    """SIGTERM, or SIGINT to a run that inherited SIGINT ignored (started with & from a
    script), ends the run with its records kept, and its pool workers with it."""
    import signal
    import subprocess
    import sys
    import time

    ignore_sigint = (lambda: signal.signal(signal.SIGINT, signal.SIG_IGN)) if "SIGINT" in how \
        else None
    out = tmp_path / "mc"
    process = subprocess.Popen([sys.executable, "-m", "drake_ferl.montecarlo", "--reference-only",
                                "--trials", "150", "--workers", "2", "--out", str(out)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=ignore_sigint)
    deadline = time.time() + 240
    workers: set[int] = set()
    while time.time() < deadline and not ((out / "records.jsonl").is_file()
                                          and (out / "records.jsonl").stat().st_size > 0):
        workers |= _children(process.pid)
        time.sleep(0.2)
    workers |= _children(process.pid)
    assert workers, "no worker processes seen"
    process.send_signal(signal.SIGTERM if how == "SIGTERM" else signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err[-2000:]
    time.sleep(1.0)
    assert not [pid for pid in workers if _alive(pid)]
    assert (out / "records.jsonl").read_text().count("\n") >= 1


def test_a_later_pushed_cycle_moves_every_push_by_whole_periods():
    """--cycles-after-ramp N draws the same trial N periods later: same phases, forces and
    directions, and the record names the later cycle."""
    gait = GaitConfig(period=0.6, ramp_time=0.8)
    assert push_cycle(gait, 3) == 5
    early = sample_trial(trial_rng(4, 7), MonteCarloConfig(pushes_max=3), gait)
    late = sample_trial(trial_rng(4, 7), MonteCarloConfig(pushes_max=3, cycles_after_ramp=3),
                        gait)
    assert [s.phase for s in late] == [s.phase for s in early]
    assert [s.push.force for s in late] == [s.push.force for s in early]
    for a, b in zip(early, late, strict=True):
        assert abs(b.push.time - a.push.time - 3 * 0.6) < 1e-12
    with pytest.raises(ConfigError, match="--cycles-after-ramp must be >= 0, got -1"):
        MonteCarloConfig(cycles_after_ramp=-1)
