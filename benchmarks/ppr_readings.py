"""Which readings of the paper's PPR would make PI-R beat PI-R-NOPPR and UQL (Mountain Car)?

Runs PI-R, PI-R-NOPPR and UQL (realistic informative user) under several readings of the
paper's method and prints mean steps per episode over the last 10 episodes. Each reading is
a setting of ``ExperimentSpec``'s fields (schedule, episodes, Q initialisation) run by the
engine as it is. Two readings that are not spec fields (per-step decay, reuse only while
exploring) were measured in 0.2 by patching the NumPy lockstep engine's loop; that engine
is retired (the compiled kernel is the one batched form, and patching source text is no
way to vary it), so their rows in REPRODUCTION.md are 0.2's figures and are not re-run here.

    python benchmarks/ppr_readings.py            # 20 runs per setting
    python benchmarks/ppr_readings.py --runs 10
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from rdrkit.agents import ExperimentSpec, run_batches

MC = "rdrkit/MountainCar-v0"

# -- the readings -----------------------------------------------------------------------------
READINGS = [
    # (label, episodes, schedule, Q0)
    ("as implemented: 0.8*0.95^episode, Q0=0", 100, "multiplicative", 0.0),
    ("linear 0.8-0.05*episode", 100, "linear", 0.0),
    ("300 episodes, 0.8*0.95^episode", 300, "multiplicative", 0.0),
    ("Q0=-10 (=-1/(1-gamma)), 0.8*0.95^episode", 100, "multiplicative", -10.0),
    ("Q0=-10, linear", 100, "linear", -10.0),
    ("300 episodes, Q0=-10, 0.8*0.95^episode", 300, "multiplicative", -10.0),
]


def run_reading(episodes, schedule, q0, runs):
    user = "informative-realistic"
    specs = [
        ExperimentSpec(
            "PI-R", MC, "pi", user, runs=runs, episodes=episodes, ppr_schedule=schedule, q_init=q0
        ),
        ExperimentSpec("PI-R-NOPPR", MC, "pi-noppr", user, runs=runs, episodes=episodes, q_init=q0),
        ExperimentSpec("UQL", MC, "q", runs=runs, episodes=episodes, q_init=q0),
    ]
    results = run_batches([(s, range(runs)) for s in specs])
    # mean over the last 10 episodes, and the standard error of that mean over runs
    last = [
        (float(r.steps[:, -10:].mean()), float(r.steps[:, -10:].mean(axis=1).std(ddof=1) / np.sqrt(runs)))
        for r in results
    ]
    return last, [float(r.steps[:, :10].mean()) for r in results]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--only", type=int, nargs="*", help="indices of READINGS to run (default: all)")
    args = ap.parse_args()
    print(
        "| reading | PI-R, last 10 | PI-R-NOPPR, last 10 | UQL, last 10 | PI-R, first 10 | runs | episodes |"
    )
    print("|---|---|---|---|---|---|---|")
    for i, (label, episodes, schedule, q0) in enumerate(READINGS):
        if args.only is not None and i not in args.only:
            continue
        t = time.process_time()
        last, first = run_reading(episodes, schedule, q0, args.runs)
        cells = " | ".join(f"{m:.0f} ± {se:.0f}" for m, se in last)
        print(f"| {label} | {cells} | {first[0]:.0f} | {args.runs} | {episodes} |", flush=True)
        print(f"  ({time.process_time() - t:.0f} s CPU)", file=sys.stderr, flush=True)


if __name__ == "__main__":
    main()
