"""Throwaway-sized measurement of the step-timing option of control.capture_step (issue 18):
the reference alone on trials START..STOP of the III-C forward/backward Monte Carlo
(seed 8000, 10-175 N). Usage: python analysis/pushes/capture_step/timing_mc.py GAIN MAX START
STOP [DEADBAND], GAIN < 0 for the paper's reference without capture steps, DEADBAND in m/s
(default 0.1; 0: none)."""
import dataclasses
import sys

from drake_ferl.evaluate import reference_scenario
from drake_ferl.config_io import with_overrides
from drake_ferl.diagram import build_closed_loop
from drake_ferl.rollout import Rollout
from drake_ferl.montecarlo.settings import MonteCarloConfig, PolicySpec
from drake_ferl.montecarlo.trials import TrialSimulation, simulate_trial
gain, maxs, start, stop = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
deadband = float(sys.argv[5]) if len(sys.argv) > 5 else 0.1
capture = gain >= 0
sc = reference_scenario(None, capture)
if capture:
    sc = dataclasses.replace(sc, control=dataclasses.replace(sc.control, capture_step=with_overrides(
        sc.control.capture_step, timing_gain=gain, max_speedup=maxs, timing_deadband=deadband)))
ferl = build_closed_loop(sc, None, include_phase=False, include_pusher=True)
sim = TrialSimulation(ferl, Rollout(ferl), sc)
settings = MonteCarloConfig(trials=100, seed=8000, force_min=10, force_max=175, directions=("x+", "x-"), horizon=5.0)
spec = PolicySpec("reference_capture_step" if capture else "reference", capture_step=capture)
surv = [simulate_trial(sim, spec, settings, i)["survived"] for i in range(start, stop)]
print(sys.argv[1:], sum(surv), len(surv))
