"""Train and evaluate a grid of FERL / plain-RL runs (``python -m drake_ferl.sweep``).

The package's modules: ``grid`` (the entries and settings, and each run's TrainConfig), ``plan``
(what each run still needs), ``jobs`` (running one run's commands), ``backends`` (local or
Ray, and the progress bar) and ``command`` (the CLI).

Usage::

    python -m drake_ferl.sweep [--grid FILE.yaml] [--out DIR] [--only NAME ...]
        [--timesteps N] [--parallel K] [--backend {local,ray}] [--address ADDR] [--status]

The default grid is the paper's weight sweep (section III-A/B): the reference alone (w = 0,
evaluated, not trained), FERL with w = 0.2 (3 seeds), 0.4, 0.6, 0.8, 1.0 (1 seed each) and
plain RL (3 seeds), each trained for the paper's budget of 4 M paper-equivalent 5 ms steps
(1 M env steps of 20 ms) with Table I's PPO and Table III's reward on the default gait.
``drake_ferl/configs/sweep_paper.yaml`` adds the other experiments to it: training with
pushes (III-C) and the stairs task (III-D), for FERL w = 0.2 and plain RL.

Every run is a folder ``OUT/<entry>-seed<k>`` made by ``python -m drake_ferl.train --config
OUT/configs/<entry>-seed<k>.yaml`` (the TrainConfig the sweep builds from the grid; the
reference alone: ``OUT/<entry>``; every command's output goes to ``OUT/logs/<run>.log``), then
evaluated by ``python -m drake_ferl.evaluate`` on flat ground (``evaluation.json``) and with
the paper's pushes (``evaluation_push.json``), and measured by ``python -m
drake_ferl.gait_quality`` (``gait/``: gait metrics, a snapshot strip and a Meshcat replay). Runs go
in seed-major order (every entry's first seed, then the second seeds, ...), so a partial sweep
already covers every configuration once. Re-running the command skips what is complete,
resumes interrupted trainings from their last checkpoint (``train --resume``), continues
finished ones when ``--timesteps`` grew, and redoes an evaluation older than its model. A
folder made with other settings than the grid's is refused, never overwritten.

Backends. ``local`` runs ``--parallel`` runs at once, each in its own process with
``workers`` rollout processes (by default one run at a time with two: faster on 2 cores than
two runs of one process each, see the README's speed section). ``--backend ray [--address
ADDR]`` sends each run out as one Ray task of ``workers`` CPUs; the task runs the same
commands on whichever node takes it, so OUT must be a folder every node can reach under the
same path (a shared file system), and drake_ferl must be installed on every node.

Ctrl-C or SIGTERM stops the running trainings, each with a checkpoint (they get SIGTERM
once, from here), and exits 130; the same command then resumes. A training that dies from a
signal the sweep did not send (a segfault, an abort, the OOM killer) is resumed from its last
checkpoint up to ``crash_retries`` times (a grid field, default 2); a Python error is not
retried, since it would fail the same way.
"""

from drake_ferl.sweep.command import main
from drake_ferl.sweep.grid import (
    PAPER_BUDGET_ENV_STEPS,
    SweepConfig,
    SweepEntry,
    entry_train_config,
    expand,
    expected_train_config,
    load_grid,
    run_name,
)
from drake_ferl.sweep.jobs import crashed, execute
from drake_ferl.sweep.plan import (
    EVALUATION_FILE,
    GAIT_DIR,
    PUSH_EVALUATION_FILE,
    Job,
    check_run_folder,
    differing_settings,
    plan,
    resume_command,
)

__all__ = [
    "EVALUATION_FILE", "GAIT_DIR", "PAPER_BUDGET_ENV_STEPS", "PUSH_EVALUATION_FILE", "Job",
    "SweepConfig", "SweepEntry", "check_run_folder", "crashed", "differing_settings",
    "entry_train_config", "execute", "expand", "expected_train_config", "load_grid", "main",
    "plan", "resume_command", "run_name",
]
