"""Throwaway driver of drake_ferl.stairs_probe: print what the feet did at the risers.

    PYTHONPATH=. python analysis/stairs_reference/probe.py [--gait G.yaml] [--plan [--speed-ratio R]
        | --plan-file P.yaml]
        [--rise 0.015] [--seed 7000] [--episodes 3] [--json OUT.json] [--set key=value ...]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

import numpy as np

from drake_ferl.config import GaitConfig, Scenario
from drake_ferl.config_io import load_config, with_overrides
from drake_ferl.stairs_probe import probe_episode


def scenario_from(args) -> Scenario:
    s = Scenario()
    if args.gait:
        s = dataclasses.replace(s, gait=load_config(GaitConfig, args.gait))
    if getattr(args, "plan_file", None):
        from drake_ferl.config import StairsPlanConfig

        plan = with_overrides(load_config(StairsPlanConfig, args.plan_file), enabled=True)
    else:
        plan = with_overrides(s.control.stairs_plan, enabled=args.plan,
                              speed_ratio=args.speed_ratio)
    extra = {}
    for item in args.set or []:
        key, value = item.split("=")
        extra[key] = float(value)
    if extra:
        plan = with_overrides(plan, **extra)
    control = dataclasses.replace(s.control, weight=0.0, stairs_plan=plan)
    sim = with_overrides(s.sim, terrain="stairs", stairs=with_overrides(s.sim.stairs, rise=args.rise))
    return dataclasses.replace(s, control=control, sim=sim)


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--gait", type=Path)
    p.add_argument("--plan", action="store_true")
    p.add_argument("--plan-file", type=Path, help="a control.stairs_plan YAML (enables it)")
    p.add_argument("--speed-ratio", type=float, default=1.0)
    p.add_argument("--rise", type=float, default=0.015)
    p.add_argument("--seed", type=int, default=7000)
    p.add_argument("--episodes", type=int, default=3)
    p.add_argument("--seconds", type=float, default=25.0)
    p.add_argument("--json", type=Path)
    p.add_argument("--set", nargs="*")
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args()
    scenario = scenario_from(args)
    out = []
    for i in range(args.episodes):
        r = probe_episode(scenario, args.seed + i, args.seconds)
        out.append(r)
        print(f"=== seed {r['seed']}: fall {r['fall']}")
        if args.quiet:
            continue
        events = []
        for side, f in r["feet"].items():
            for td, sw in zip(f["touchdowns"], f["swings"], strict=True):
                events.append((td["time"], side, td, sw))
        for t, side, td, sw in sorted(events, key=lambda e: e[0]):
            clear = " ".join(f"e{k}:{v:+.1f}" for k, v in sw["edge_clearance_mm"].items())
            print(f"  {t:6.3f} {side:5s} heel {td['heel_x']:.3f} toe {td['toe_x']:.3f} "
                  f"tread {td['heel_tread']}/{td['toe_tread']}{' STRADDLE' if td['straddles'] else ''}"
                  f" toe->riser {1e3*td['to_next_riser']:6.1f} mm"
                  f" | swing clear [{clear}] {'STUB' if sw['stubbed_riser'] else ''}"
                  f" | trunk x {td['trunk_x']:.3f} plan {td['plan_trunk_x']:.3f}"
                  + (f" plan tread {td['plan_tread']}" if td['plan_tread'] is not None else ""))
        tr = r["trunk"]
        tt = np.array(tr["time"])
        for t in (2.0, 3.0, 4.0, 5.0):
            if t <= tt[-1]:
                i = int(np.argmin(abs(tt - t)))
                print(f"  t={t}: trunk x {tr['x'][i]:.3f} plan {tr['plan_x'][i]:.3f} "
                      f"z {tr['z'][i]:.3f} pitch {np.degrees(tr['pitch'][i]):+.1f}")
    print(json.dumps(summarize(out, scenario.sim.stairs.start_x)))
    if args.json:
        args.json.write_text(json.dumps(out))



def summarize(records: list[dict], start_x: float = 0.25) -> dict:
    """Per-variant numbers over episodes: touchdowns at the flight (toe past the first riser
    less 10 mm), straddles, riser stubs, edge clearances of swings, plan lag, fall posture."""
    at_flight = straddle = full = stubs = swings_over = 0
    clear, lag, falls, rolls, pitches, treads = [], [], [], [], [], []
    for r in records:
        best = 0
        for f in r["feet"].values():
            for td, sw in zip(f["touchdowns"], f["swings"], strict=True):
                if td["toe_x"] < start_x - 0.01:
                    continue
                at_flight += 1
                straddle += td["straddles"]
                full += (not td["straddles"]) and td["heel_tread"] >= 1
                if not td["straddles"]:
                    best = max(best, td["heel_tread"])
                lag.append(td["plan_trunk_x"] - td["trunk_x"])
                if sw["edge_clearance_mm"]:
                    swings_over += 1
                    clear.append(min(sw["edge_clearance_mm"].values()))
                    stubs += sw["stubbed_riser"]
        treads.append(best)
        if r["fall"]:
            falls.append(r["fall"]["time"])
            rolls.append(r["fall"].get("roll_deg", np.nan))
            pitches.append(r["fall"].get("pitch_deg", np.nan))
    return {"episodes": len(records), "touchdowns_at_flight": at_flight,
            "straddling": straddle, "whole_sole_on_a_step": full,
            "swings_over_an_edge": swings_over, "stubbed_riser": stubs,
            "edge_clearance_mm_median": float(np.median(clear)) if clear else None,
            "edge_clearance_mm_min": float(np.min(clear)) if clear else None,
            "plan_minus_trunk_x_mm_median": 1e3 * float(np.median(lag)) if lag else None,
            "highest_tread_whole_sole": treads,
            "falls": len(falls), "fall_time_mean": float(np.mean(falls)) if falls else None,
            "fall_roll_deg": [round(v, 1) for v in rolls],
            "fall_pitch_deg": [round(v, 1) for v in pitches]}


if __name__ == "__main__":
    main()
