"""Where the jobs run (a local thread pool of child processes, or Ray tasks), and the progress
bar over every training's env steps."""

from __future__ import annotations

import concurrent.futures
import sys
import threading
from pathlib import Path

from drake_ferl.runs import read_progress
from drake_ferl.sweep.grid import SweepConfig
from drake_ferl.sweep.jobs import execute, stop_children
from drake_ferl.sweep.plan import Job


def run_local(jobs: list[Job], parallel: int, on_result) -> None:
    pool = concurrent.futures.ThreadPoolExecutor(max_workers=parallel)
    futures = [pool.submit(execute, job) for job in jobs]
    try:
        for future in concurrent.futures.as_completed(futures):
            on_result(future.result())
    except BaseException:
        for future in futures:
            future.cancel()
        stop_children()
        pool.shutdown(wait=True)
        raise
    pool.shutdown(wait=True)


def run_ray(jobs: list[Job], config: SweepConfig, on_result, address: str | None) -> None:
    from drake_ferl.ray_backend import run_ray_tasks

    run_ray_tasks(execute, [(job,) for job in jobs], num_cpus=config.workers,
                  on_result=on_result, address=address, local_cpus=config.parallel * config.workers)


class ProgressPoller:
    """A tqdm bar over the env steps of every training job, read from the run folders."""

    def __init__(self, jobs: list[Job]) -> None:
        from tqdm import tqdm

        self.jobs = [j for j in jobs if j.train_command is not None]
        self.start = {j.name: self._steps(j) for j in self.jobs}
        total = sum(j.steps_target - self.start[j.name] for j in self.jobs)
        self.bar = tqdm(total=max(total, 0), unit="step", unit_scale=True, desc="sweep",
                        mininterval=2.0, smoothing=0.05)
        # A log file (no terminal) gets a line a minute, not one per poll.
        self.poll_seconds = 5.0 if sys.stderr.isatty() else 60.0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)

    @staticmethod
    def _steps(job: Job) -> int:
        rows = read_progress(Path(job.run_dir))
        return int(rows[-1]["env_steps"]) if rows else 0

    def _loop(self) -> None:
        while not self._stop.wait(self.poll_seconds):
            self.refresh()

    def refresh(self) -> None:
        done = sum(min(self._steps(j), j.steps_target) - self.start[j.name] for j in self.jobs)
        if max(done, 0) != self.bar.n:
            self.bar.n = max(done, 0)
            self.bar.refresh()

    def write(self, line: str) -> None:
        self.bar.write(line)

    def __enter__(self) -> ProgressPoller:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()
        self.refresh()
        self.bar.close()


def describe_result(result: dict) -> str:
    line = f"{result['name']}: {result['status']} in {result['seconds'] / 60:.1f} min"
    if "step" in result:
        line += f" ({result['step']} exited {result['returncode']}; see {result['log']})"
    if result.get("crash_retries"):
        line += f" after {result['crash_retries']} resume(s) from a crash"
    if "evaluation" in result:
        mean = result["evaluation"]
        line += (f"; evaluation: survived {mean['survived_fraction']:.0%}, "
                 f"{mean['mean_vx']:.3f} m/s, drift {mean['lateral_drift']:.2f} m")
        if "reached_top_fraction" in mean:
            line += f", reached the top {mean['reached_top_fraction']:.0%}"
    return line
