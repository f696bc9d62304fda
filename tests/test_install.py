"""The package works installed from its wheel (not editable), run from outside the checkout:
the robot model ships inside it, and a shipped policy plays and evaluates."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from drake_ferl.config import PACKAGE_ROOT

WALKER = PACKAGE_ROOT / "analysis" / "policies" / "ferl_walk_w0.2"


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> dict:
    """The environment of a Python that imports drake_ferl from a wheel installed into a
    temporary folder (its dependencies from this venv)."""
    import shutil

    root = tmp_path_factory.mktemp("wheel")
    had_build = (PACKAGE_ROOT / "build").exists()
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                    "-q", "-w", str(root / "dist"), str(PACKAGE_ROOT)], check=True,
                   capture_output=True, cwd=root)
    if not had_build:  # setuptools builds in the source tree; leave it as it was
        shutil.rmtree(PACKAGE_ROOT / "build", ignore_errors=True)
    wheel = next((root / "dist").glob("drake_ferl-*.whl"))
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target",
                    str(root / "site"), str(wheel)], check=True, capture_output=True, cwd=root)
    env = {**os.environ, "PYTHONPATH": str(root / "site")}
    return {"env": env, "cwd": root, "site": root / "site"}


def run(installed: dict, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *args], env=installed["env"], cwd=installed["cwd"],
                          capture_output=True, text=True, timeout=600)


def test_the_wheel_carries_the_robot_model(installed):
    done = run(installed, "-c", "import drake_ferl.config as c; print(c.__file__); "
               "print(c.DEFAULT_SDF)")
    assert done.returncode == 0, done.stderr[-2000:]
    module, sdf = done.stdout.split()
    assert Path(module).is_relative_to(installed["site"])  # not the checkout
    assert Path(sdf) == installed["site"] / "drake_ferl" / "sdf" / "khr3hv.sdf"


def test_the_installed_package_plays_and_evaluates_a_shipped_policy(installed):
    summary = installed["cwd"] / "play.json"
    done = run(installed, "-m", "drake_ferl.play", "--policy", str(WALKER), "--seconds", "2",
               "--json", str(summary))
    assert done.returncode == 0, done.stderr[-2000:]
    assert json.loads(summary.read_text())["fell"] is False
    out = installed["cwd"] / "evaluation.json"
    done = run(installed, "-m", "drake_ferl.evaluate", str(WALKER), "--episodes", "1",
               "--json", str(out))
    assert done.returncode == 0, done.stderr[-2000:]
    assert json.loads(out.read_text())["mean"]["survived_fraction"] == 1.0


def test_the_wheel_carries_every_module_of_the_checkout(installed):
    """Each .py of the package (subpackages included) is in the installed wheel, and a
    subpackage's command runs from it."""
    checkout = Path(PACKAGE_ROOT) / "drake_ferl"
    wanted = {p.relative_to(checkout) for p in checkout.rglob("*.py")}
    site = installed["site"] / "drake_ferl"
    missing = sorted(str(p) for p in wanted if not (site / p).is_file())
    assert not missing, f"not in the wheel: {missing}"
    done = run(installed, "-m", "drake_ferl.montecarlo", "--help")
    assert done.returncode == 0 and "monte carlo" in done.stdout.lower(), done.stderr[-2000:]
