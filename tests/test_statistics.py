"""The survival statistics against known truth: a logistic fit recovers the curve that
generated the data, and fractions of the push bound are the fit over the bound's numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from drake_ferl.montecarlo.report import fractions_of_bound, ideal_survival
from drake_ferl.statistics import logistic_survival_fit


def test_logistic_fit_recovers_the_generating_curve():
    rng = np.random.default_rng(4)
    x50, scale = 0.55, 0.05  # N s
    x = rng.uniform(0.05, 1.0, 4000)
    survived = rng.random(x.size) < 1.0 / (1.0 + np.exp((x - x50) / scale))
    fit = logistic_survival_fit(x, survived)
    assert fit["x50"] == pytest.approx(x50, abs=0.01)
    assert fit["scale"] == pytest.approx(scale, rel=0.15)
    assert fit["x90"] == pytest.approx(fit["x50"] - fit["scale"] * math.log(9.0))


def test_no_crossing_no_fit():
    assert logistic_survival_fit([0.1, 0.2], [True, True]) is None
    assert logistic_survival_fit([], []) is None


def test_fractions_of_the_bound_by_hand():
    summary = {"settings": {"directions": ["x-", "x+"]},
               "push_bounds": {"bounds": {"forward": {"impulse_Ns": {"0": 0.5, "1": 0.8}}}},
               "policies": {"a": {"impulse_fit": {"x50": 0.4, "x90": 0.3, "scale": 0.1}},
                            "b": {"impulse_fit": None}}}
    out = fractions_of_bound(summary)
    assert list(out) == ["a"] and out["a"].pop("bound") == "forward"
    assert out["a"] == pytest.approx({"x50_over_ankle": 0.8, "x50_over_one_step": 0.5,
                                      "x90_over_ankle": 0.6, "x90_over_one_step": 0.375})
    summary["settings"]["directions"] = ["x+", "y+"]  # mixed: no single bound applies
    assert fractions_of_bound(summary) == {}


def test_an_ideal_controllers_survival_counts_each_trial_against_its_own_direction():
    bounds = {"bounds": {name: {"impulse_Ns": {"0": a, "1": b, "2": c, "inf": d}}
                         for name, (a, b, c, d) in {"forward": (0.5, 0.8, 0.9, 1.0),
                                                    "backward": (0.5, 0.85, 0.95, 1.1),
                                                    "sideways": (0.3, 1.0, 1.5, 2.0)}.items()}}

    def trial(index, direction, impulse, policy="a"):
        return {"index": index, "policy": policy, "direction": direction, "impulse": impulse,
                "pushes": [{}]}

    trials = [trial(0, "x+", 0.82), trial(1, "x-", 0.82), trial(2, "y+", 0.4),
              trial(3, "x+", 0.95)]
    records = trials + [dict(r, policy="b") for r in trials]  # two policies, the same trials
    out = ideal_survival(records, bounds)
    # ankle: none of them; one step: the backward 0.82 and the sideways 0.4; two steps: also
    # the forward 0.82; any: also the forward 0.95.
    assert out == pytest.approx({"trials": 4, "ankle": 0.0, "one_step": 0.5, "two_steps": 0.75,
                                 "any_steps": 1.0})
    assert ideal_survival(records + [trial(4, "z+", 0.1)], bounds) == {}  # no bound upward
    assert ideal_survival(records, None) == {}
