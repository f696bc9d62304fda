"""Monte Carlo push-recovery analysis of walking policies (``python -m drake_ferl.montecarlo``).

The package's modules, in the order a trial flows through them: ``settings`` (the analysis's
settings and the policies under test), ``sampling`` (what trial i is), ``trials`` (one trial in
the closed-loop diagram), ``backends`` (a local process pool or Ray), ``records`` (the JSON-lines
file that ``--resume`` reads back), ``report`` (summary and plots) and ``command`` (the CLI).

Trial design. Every trial walks one policy (a run folder, or the reference gait alone with
w = 0) in the closed-loop Drake diagram for ``--horizon`` seconds from rest, and pushes it in
ONE gait cycle: the first whole cycle after the start-up ramp (cycle
``ceil(ramp_time / period)``, at least 1: the second cycle for the default gait), or
``--cycles-after-ramp N`` cycles later, when the walker has settled further. The trial's
*primary* push starts at a gait phase drawn uniformly in [0, 1) of that cycle, with a
magnitude uniform in ``--force-range`` (default the paper's 10-300 N), a duration uniform in
``--duration`` (default 5 ms) and a direction drawn uniformly from ``--directions``: the six
world axis directions x+, x-, y+, y-, z+, z- (Drake's world: x forward, y left, z up), as in
the paper's schedule, so survival can be binned by axis. With ``--pushes-per-cycle MIN MAX``
the trial draws k in [MIN, MAX] and adds k - 1 further pushes in the same cycle, each drawn
like the primary one. The record's headline fields (force, magnitude, duration, impulse,
direction, phase, time) describe the primary push, and the summary bins survival against it;
every push is listed under ``pushes``. Impulse = magnitude * duration; ``impulse_applied``
is what the discrete plant delivers (it samples the force at its 5 ms steps).

A trial survives when it does not fall within the horizon (the fall test of
``rollout.is_fallen``). ``recover_time`` is the time from the start of the primary push until
the trunk tilt (angle of its z axis from world z) is back under ``--recover-tilt`` and stays
under it to the horizon: 0 if it never went above, None after a fall or when it is still above
at the horizon. The default threshold is 15 degrees, not 10: the unperturbed reference gait
sways to about 11 degrees.

Seeding. Trial i draws everything from its own generator,
``np.random.default_rng(np.random.SeedSequence([seed, i]))``: first k, then for each push its
phase, magnitude, duration and direction, then the initial joint noise (the scenario's
``initial_joint_noise``). Trial i is the same for every policy (common random numbers, so
policies compare pair by pair) and does not depend on the worker that runs it, so the results
are the same for any ``--workers`` and either backend, and ``--replay i`` re-runs it alone.

Output in ``--out``: ``records.jsonl`` (one JSON object per trial, appended and flushed as each
trial finishes), ``settings.json`` (the trial settings, checked on ``--resume``),
``summary.json`` (survival with Wilson 95 % intervals per policy: overall and against impulse,
direction and phase) and two PNG plots.
"""

from drake_ferl.montecarlo.command import main
from drake_ferl.montecarlo.records import RECORDS_FILE, SETTINGS_FILE, SUMMARY_FILE, read_records
from drake_ferl.montecarlo.report import summarize, write_plots
from drake_ferl.montecarlo.sampling import direction_vector, push_cycle, sample_trial, trial_rng
from drake_ferl.montecarlo.settings import AXIS_DIRECTIONS, MonteCarloConfig, PolicySpec
from drake_ferl.montecarlo.trials import policy_scenario, recover_time, run_trial

__all__ = [
    "AXIS_DIRECTIONS", "RECORDS_FILE", "SETTINGS_FILE", "SUMMARY_FILE", "MonteCarloConfig",
    "PolicySpec", "direction_vector", "main", "policy_scenario", "push_cycle", "read_records",
    "recover_time", "run_trial", "sample_trial", "summarize", "trial_rng", "write_plots",
]
