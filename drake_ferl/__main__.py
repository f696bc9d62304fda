"""``drake-ferl VERB ...`` (or ``python -m drake_ferl VERB ...``): one entry point for every CLI."""

from __future__ import annotations

import importlib
import sys

VERBS = ("train", "evaluate", "promote", "play", "diagram", "plot_gait", "curves", "bench",
         "feasibility", "optimize_gait", "gait_screen", "montecarlo", "sweep", "sweep_report",
         "gait_quality", "push_ceiling", "push_bounds", "verify", "export", "mujoco_model",
         "sim2sim", "convert_run", "rise_plot")


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else list(argv)
    if not args or args[0] not in VERBS:
        given = f" (got {args[0]!r})" if args else ""
        print(f"usage: drake-ferl {{{','.join(VERBS)}}} [options]{given}", file=sys.stderr)
        return 2
    return importlib.import_module(f"drake_ferl.{args[0]}").main(args[1:])


if __name__ == "__main__":
    sys.exit(main())
