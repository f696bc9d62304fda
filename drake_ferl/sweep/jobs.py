"""Running one job: its training (resumed after a crash), then its evaluations, each as a
child process whose output goes to the run's log."""

from __future__ import annotations

import json
import os
import shlex
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from drake_ferl.config_io import atomic_write_text
from drake_ferl.sweep.plan import EVALUATION_FILE, PYTHON, Job, resume_command, trained_steps

_children: set[subprocess.Popen] = set()
_children_lock = threading.Lock()
_stopping = threading.Event()  # set on Ctrl-C / SIGTERM: start no new child


def _run_logged(command: tuple[str, ...], log_path: Path) -> int:
    """Run ``command`` in its own session with output appended to ``log_path``. On Ctrl-C in
    this process (or Ray's cancel), the child gets SIGTERM and time to save a checkpoint."""
    argv = [sys.executable if part == PYTHON else part for part in command]
    # PYTHONFAULTHANDLER: a crash in native code leaves the Python stack in the log.
    env = dict(os.environ, OMP_NUM_THREADS="1", PYTHONUNBUFFERED="1", PYTHONFAULTHANDLER="1")
    if _stopping.is_set():
        return 130
    with open(log_path, "a") as log:
        log.write(f"\n$ {shlex.join(argv)}\n")
        log.flush()
        child = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=env,
                                 start_new_session=True)
        with _children_lock:
            _children.add(child)
        try:
            return child.wait()
        except BaseException:
            child.send_signal(signal.SIGTERM)
            child.wait()
            raise
        finally:
            with _children_lock:
                _children.discard(child)


def stop_children() -> None:
    """SIGTERM to every running child (trainings checkpoint and exit), and start no more."""
    _stopping.set()
    with _children_lock:
        for child in _children:
            if child.poll() is None:
                child.send_signal(signal.SIGTERM)


def crashed(returncode: int) -> bool:
    """Killed by a signal that the sweep did not send (a segfault, an abort, the OOM killer),
    or stopped because one of its rollout workers was."""
    from drake_ferl.rollout_workers import WORKER_DIED_EXIT

    return ((returncode < 0 and returncode not in (-signal.SIGTERM, -signal.SIGINT))
            or returncode == WORKER_DIED_EXIT) and not _stopping.is_set()


def _train_with_retries(job: Job, log: Path) -> tuple[int, int]:
    """Run the job's training; after a crash, resume it from its last checkpoint (or start it
    again if it died before the first one). Returns (exit code, retries used)."""
    code = _run_logged(job.train_command, log)
    retries = 0
    while crashed(code) and retries < job.crash_retries:
        retries += 1
        run_dir = Path(job.run_dir)
        if trained_steps(run_dir) > 0:
            command = tuple(resume_command(run_dir, job.steps_target))
        else:
            command = tuple(part for part in job.train_command if part != "--force") + ("--force",)
        with open(log, "a") as stream:
            stream.write(f"\n# sweep: the training died from signal {-code}; retry {retries} of "
                         f"{job.crash_retries} from {trained_steps(run_dir):,} steps\n")
        code = _run_logged(command, log)
    return code, retries


def execute(job: Job) -> dict:
    """Train (or resume) the run, then evaluate it. Returns what happened, for the status."""
    run_dir = Path(job.run_dir)
    log = Path(job.log)
    log.parent.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    result = {"name": job.name, "run_dir": job.run_dir, "log": job.log, "status": "complete"}
    steps = [("train", job.train_command)] if job.train_command else []
    steps += [(f"evaluate {name}", command) for name, command in job.evaluations]
    if job.train_config is not None and job.train_command is not None:
        path, text = job.train_config
        atomic_write_text(path, text)
    for what, command in steps:
        if what == "train":
            code, retries = _train_with_retries(job, log)
            if retries:
                result["crash_retries"] = retries
        else:
            code = _run_logged(command, log)
        if code != 0:
            result.update(status="interrupted" if code in (130, -signal.SIGTERM) else "failed",
                          step=what, returncode=code)
            break
    result["seconds"] = time.monotonic() - start
    evaluation = run_dir / EVALUATION_FILE
    if result["status"] == "complete" and evaluation.is_file():
        result["evaluation"] = json.loads(evaluation.read_text())["mean"]
    return result
