"""A copy of a policy folder whose scenario has some settings changed, to play a trained walker
on another reference or simulation without retraining it.

    python scripts/policy_variant.py SOURCE OUT scenario.control.capture_step.reverse_gain=6 ...

Copies the safe files (``policy.pt``, ``normalization.json``) and ``config.yaml``, then sets
each dotted KEY to VALUE (read as YAML: 6, 0.5, true, null) in the copy's ``config.yaml``. Its
sections must exist there, and the copy is loaded as a policy, which refuses a field the
configuration does not have, so a typo is refused rather than ignored. Exit status 2 on bad
input.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

import yaml

from drake_ferl.cli import UsageError, run_main

COPIED = ("policy.pt", "normalization.json", "config.yaml")


def set_dotted(data: dict, key: str, value) -> None:
    """data[a][b][c] = value for key "a.b.c"; the sections a, a.b must exist already."""
    *parents, leaf = key.split(".")
    node = data
    for part in parents:
        if not isinstance(node, dict) or part not in node:
            raise UsageError(f"{key}: the config has no {part!r} there")
        node = node[part]
    if not isinstance(node, dict):
        raise UsageError(f"{key}: {'.'.join(parents)} is not a section")
    node[leaf] = value  # a new name is checked when the copy is loaded


def _main(args: argparse.Namespace) -> int:
    from drake_ferl.policy_files import RunFolderError
    from drake_ferl.policy_io import load_policy

    missing = [name for name in COPIED if not (args.source / name).is_file()]
    if missing:
        raise UsageError(f"{args.source} lacks {', '.join(missing)}")
    if args.out.exists():
        raise UsageError(f"{args.out} exists; remove it first")
    config = yaml.safe_load((args.source / "config.yaml").read_text())
    for setting in args.settings:
        key, sep, text = setting.partition("=")
        if not sep or not key:
            raise UsageError(f"settings are KEY=VALUE, got {setting!r}")
        set_dotted(config, key, yaml.safe_load(text))
    args.out.mkdir(parents=True)
    for name in COPIED[:2]:
        shutil.copy2(args.source / name, args.out / name)
    (args.out / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    try:
        load_policy(args.out)
    except RunFolderError as error:
        shutil.rmtree(args.out)
        raise UsageError(str(error)) from None
    print(f"wrote {args.out}")
    return 0


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python scripts/policy_variant.py",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("source", type=Path, help="a policy folder (slim or a run)")
    p.add_argument("out", type=Path, help="the new folder (must not exist)")
    p.add_argument("settings", nargs="+", metavar="KEY=VALUE")
    return p


if __name__ == "__main__":
    sys.exit(run_main(_main, _parser(), None))
