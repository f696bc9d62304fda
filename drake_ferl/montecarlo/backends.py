"""Where the trials run: a local pool of spawned processes, or Ray tasks.

Both hand each finished record to ``on_record`` in finishing order; the records do not depend
on the order (see ``sampling``).
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed

from drake_ferl.montecarlo.settings import MonteCarloConfig, PolicySpec
from drake_ferl.montecarlo.trials import run_trial
from drake_ferl.ray_backend import THREAD_VARIABLES, run_ray_tasks

Task = tuple[PolicySpec, int]


@contextlib.contextmanager
def _single_threaded_children() -> Iterator[None]:
    """OMP_NUM_THREADS=1 (and the BLAS equivalents) in the environment workers start with."""
    saved = {name: os.environ.get(name) for name in THREAD_VARIABLES}
    os.environ.update(dict.fromkeys(THREAD_VARIABLES, "1"))
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def _init_worker() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle


def run_local(tasks: Sequence[Task], settings: MonteCarloConfig,
              on_record: Callable[[dict], None]) -> None:
    """Run ``tasks`` in a pool of spawned worker processes, reporting records as they finish."""
    if not tasks:
        return
    context = multiprocessing.get_context("spawn")
    with _single_threaded_children():
        pool = ProcessPoolExecutor(max_workers=min(settings.workers, len(tasks)),
                                   mp_context=context, initializer=_init_worker)
        try:
            futures = [pool.submit(run_trial, policy, settings, index) for policy, index in tasks]
            for future in as_completed(futures):
                on_record(future.result())
        except BaseException:
            # Stop the workers too: shutdown alone lets the running trials finish, and a
            # parent killed meanwhile leaves them orphaned.
            workers = list(getattr(pool, "_processes", {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for worker in workers:
                worker.terminate()
            for worker in workers:
                worker.join(timeout=10)
            raise
        pool.shutdown(wait=True)


def run_ray(tasks: Sequence[Task], settings: MonteCarloConfig, on_record: Callable[[dict], None],
            address: str | None = None) -> None:
    """Run ``tasks`` as Ray tasks (one CPU each) on ``address``, or on a local instance of
    ``workers`` CPUs."""
    run_ray_tasks(run_trial, [(policy, settings, index) for policy, index in tasks], num_cpus=1,
                  on_result=on_record, address=address, local_cpus=settings.workers)
