"""Gait parameters chosen by a search: the most balance and torque margin at a given speed.

``python -m drake_ferl.optimize_gait`` is its command line.

The decision variables are GaitConfig fields (``FREE_PARAMETERS``, each inside its interval of
``GaitBounds``). The speed is not a variable: at a requested nominal speed V the step length is
``V * period / 2`` (``GaitConfig.nominal_speed``), so every candidate walks exactly at V and the
speed needs no equality constraint. Each candidate is judged by the feasibility pass
(``feasibility.check_gait``): its six checks are the constraints, each check's worst margin
minus a small required slack (``RequiredMargins``) must stay >= 0. The needed friction ratio,
which the pass reports but leaves out of its verdict, is a seventh constraint by default: a
reference whose stance sole would have to slip is no use in the simulator.

Objective: the worse of the two normalised margins that the issue names, balance (ZMP distance
to the support polygon's edge, as a fraction of half the sole's width: the most a ZMP on one
foot can have) and torque (as a fraction of the servo's effort limit), plus ``tie_break`` times
their mean, so that the larger one still improves once the smaller is at its best.

Method: COBYLA (scipy), a derivative-free trust-region method with linear models, in the unit
box. A check's margin is a minimum over the samples of a cycle, with kinks wherever the worst
sample moves, and the stance flags of the fixed sample grid flip as ``double_support_ratio``
changes; finite-difference gradients (SLSQP) see those as noise. So the constraints are handed
to COBYLA per sample (each sample's margin is smooth in the parameters), and the max-min terms
are written in epigraph form (an extra variable s with ``margin_i - s >= 0``). Two phases per
start: phase 1 maximises the worst normalised constraint margin (always well posed; an optimum
< 0 says "infeasible" and by how much); phase 2, from phase 1's point, maximises the objective
subject to all constraints. The max-min margins have many local maxima in distinct basins, so
the starts are the best points of a cheap screening (Latin-hypercube points of the box, the
base gait and any warm starts), drawn from one seeded ``numpy.random.Generator``. This is a
multi-start local search: it does not prove global optimality.

The search samples ``samples`` points per cycle (fewer than the feasibility CLI's 400, for speed);
the chosen gait is rounded as it will be written to YAML and checked again at ``verify_samples``
with no slack, so a "feasible" result is exactly what ``python -m drake_ferl.feasibility --gait``
says of the written file.

The modules: ``problem`` (the bounds, settings and the problem the search sees), ``multistart``
(the two-phase COBYLA search from several starts at one speed) and ``speeds`` (over several
speeds, and the fastest feasible one).
"""

from drake_ferl.gait_search.multistart import describe, latin_hypercube, optimize_at_speed, start_points
from drake_ferl.gait_search.problem import (
    CONSTRAINTS,
    FREE_PARAMETERS,
    GaitBounds,
    GaitProblem,
    OptimizationResult,
    RequiredMargins,
    SearchSettings,
    margin_scales,
    sample_margins,
)
from drake_ferl.gait_search.speeds import SpeedSearch, fastest_feasible, optimize_speeds

__all__ = [
    "CONSTRAINTS", "FREE_PARAMETERS", "GaitBounds", "GaitProblem", "OptimizationResult",
    "RequiredMargins", "SearchSettings", "SpeedSearch", "describe", "fastest_feasible",
    "latin_hypercube", "margin_scales", "optimize_at_speed", "optimize_speeds", "sample_margins",
    "start_points",
]
