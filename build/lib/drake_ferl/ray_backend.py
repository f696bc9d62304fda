"""Ray, for the commands that can send their work out as Ray tasks (montecarlo, sweep).

Ray is an optional extra (``pip install drake_ferl[ray]``). Both commands check the address
before they start, so an unreachable cluster or a missing Ray is one clear error (exit 2), not a
traceback after minutes of set-up.
"""

from __future__ import annotations

import contextlib
import importlib.util
import socket
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from drake_ferl.cli import UsageError

RAY_INSTALL_HINT = "pip install drake_ferl[ray]"
THREAD_VARIABLES = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")


def check_ray(address: str | None) -> None:
    """Refuse early: Ray missing, or an address nothing listens on."""
    if address is not None and address != "auto":
        host_port = address.removeprefix("ray://")
        host, _, port = host_port.rpartition(":")
        if not host or not port.isdigit():
            raise UsageError(f"--address {address!r} is not HOST:PORT (or ray://HOST:PORT, auto)")
        try:
            socket.create_connection((host, int(port)), timeout=5.0).close()
        except OSError as error:
            raise UsageError(f"Ray address {address} is unreachable: {error}") from None
    if importlib.util.find_spec("ray") is None:
        raise UsageError(f"--backend ray needs Ray, which is not installed: {RAY_INSTALL_HINT}")


@contextlib.contextmanager
def ray_session(address: str | None, local_cpus: int) -> Iterator[Any]:
    """The ``ray`` module, connected: the running connection if there is one, else ``address``,
    else a new local instance of ``local_cpus`` CPUs. Shuts down only what it started. Tasks
    run with one BLAS/OpenMP thread (the work is parallel across tasks, not inside them)."""
    import ray

    started = False
    if not ray.is_initialized():
        runtime_env = {"env_vars": dict.fromkeys(THREAD_VARIABLES, "1")}
        try:
            if address is None:
                ray.init(num_cpus=local_cpus, include_dashboard=False, runtime_env=runtime_env)
            else:
                ray.init(address=address, runtime_env=runtime_env)
        except Exception as error:  # Ray raises ConnectionError, RuntimeError, TimeoutError...
            where = f"at {address}" if address else "locally"
            raise UsageError(f"cannot start or reach Ray {where}: {error}") from None
        started = True
    try:
        yield ray
    finally:
        if started:
            ray.shutdown()


def run_ray_tasks(function: Callable[..., Any], calls: Sequence[tuple], *, num_cpus: float,
                  on_result: Callable[[Any], None], address: str | None = None,
                  local_cpus: int = 2) -> None:
    """Run ``function(*args)`` for every ``args`` in ``calls`` as Ray tasks of ``num_cpus``
    CPUs each, and hand each result to ``on_result`` as it finishes (in finishing order). On an
    error or Ctrl-C, the tasks still pending are cancelled."""
    with ray_session(address, local_cpus) as ray:
        if not calls:
            return
        remote = ray.remote(num_cpus=num_cpus)(function)
        pending = [remote.remote(*args) for args in calls]
        try:
            while pending:
                done, pending = ray.wait(pending, num_returns=1)
                for ref in done:
                    on_result(ray.get(ref))
        except BaseException:
            for ref in pending:
                ray.cancel(ref)
            raise
