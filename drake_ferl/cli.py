"""Shared plumbing of the ``python -m drake_ferl.<verb>`` commands."""

from __future__ import annotations

import argparse
import io
import json
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

from drake_ferl.config_io import ConfigError, atomic_write_text
from drake_ferl.policy_files import RunFolderError
from drake_ferl.robot import ModelError

USAGE_ERROR = 2


class UsageError(ValueError):
    """A bad command-line argument or input file; reported with exit status 2."""



# The --torque-speed-servo flag of every command that runs policies (sim.servo_torque_speed).
TORQUE_SPEED_SERVO_HELP = ("the servos held to their torque-speed line (sim.servo_torque_speed, "
                           "a variant), whatever the run trained on")

def raise_keyboard_interrupt(signum, frame):
    """A signal handler that turns SIGTERM (or an inherited-ignored SIGINT) into Ctrl-C."""
    raise KeyboardInterrupt


def describe(doc: str) -> str:
    """A command's ``--help`` description: the first paragraph of its module docstring, whole
    (a first line alone can stop mid-sentence), without reST markup."""
    return " ".join(doc.split("\n\n")[0].replace("``", "").split())


def run_main(body: Callable[[argparse.Namespace], int], parser: argparse.ArgumentParser,
             argv: list[str] | None) -> int:
    """Parse ``argv`` and run ``body``; bad input prints one clear line and returns 2.

    ``args.argv`` keeps the arguments as given (for the command line a result records)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser.parse_args(argv)  # argparse itself exits with status 2 on bad syntax
    args.argv = argv
    try:
        return body(args)
    except (UsageError, ConfigError, ModelError, RunFolderError) as error:
        print(f"{parser.prog}: error: {error}", file=sys.stderr)
        return USAGE_ERROR


def check_writable(path: str | Path) -> None:
    """Refuse an output file that cannot be written, before any work starts: the path must not
    be a folder, and its folder must exist or be makeable, and be writable."""
    import os

    path = Path(path)
    if path.is_dir():
        raise UsageError(f"output {path} is a directory, not a file")
    if path.exists() and not os.access(path, os.W_OK):  # a read-only file of another user
        raise UsageError(f"output {path} is not writable")
    check_output_dir(path.parent if str(path.parent) else Path("."))


def check_writable_outputs(*paths: str | Path | None) -> None:
    """``check_writable`` for every output that was asked for (None: not asked for)."""
    for path in paths:
        if path is not None:
            check_writable(path)


def require_at_least(value: float, low: float, flag: str) -> None:
    """Refuse a command-line value below ``low``, in one line that names the flag."""
    if not value >= low:
        raise UsageError(f"{flag} must be >= {low:g}, got {value}")


def check_output_dir(path: str | Path) -> None:
    """Refuse an output folder that cannot be made or written, before any work starts. It
    probes with a temporary file, since ``os.access`` says yes to root even on /sys."""
    import tempfile

    path = Path(path)
    existing = path
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        raise UsageError(f"output folder {path}: {existing} is a file, not a folder")
    try:
        with tempfile.NamedTemporaryFile(dir=existing, prefix=".drake_ferl_probe"):
            pass
    except OSError as error:
        raise UsageError(f"output folder {path} is not writable ({existing}: "
                         f"{error.strerror})") from None


def write_json(path: str | Path, data: dict) -> None:
    atomic_write_text(path, json.dumps(data, indent=2, default=_jsonable) + "\n")


def _jsonable(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def write_csv(path: str | Path, columns: dict[str, np.ndarray]) -> None:
    """Write equal-length columns as CSV with a header, atomically."""
    names = list(columns)
    table = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    buffer = io.StringIO()
    np.savetxt(buffer, table, delimiter=",", header=",".join(names), comments="", fmt="%.9g")
    atomic_write_text(path, buffer.getvalue())
