"""Which readings of the paper's PPR would make PI-R beat PI-R-NOPPR and UQL (Mountain Car)?

Runs PI-R, PI-R-NOPPR and UQL (realistic informative user) under several readings of the
paper's method and prints mean steps per episode over the last 10 episodes. The readings
that rdrkit does not offer as spec fields (per-step decay, reuse only while exploring,
another Q initialisation) are made by patching a copy of the batch engine's loop in this
process only; rdrkit's code and defaults are untouched.

    python benchmarks/ppr_readings.py            # 20 runs per setting (about 2-3 CPU minutes)
    python benchmarks/ppr_readings.py --runs 10
"""

from __future__ import annotations

import argparse
import inspect
import sys
import textwrap
import time

import numpy as np

from rdrkit.agents import ExperimentSpec, batch
from rdrkit.agents.batch import run_batches  # the NumPy engine: its select phase is patched below

MC = "rdrkit/MountainCar-v0"

# -- a patched copy of the engine's loop: module globals pick the reading --------------------
_src = textwrap.dedent(inspect.getsource(batch._Batch.select))
_patches = [
    # reuse probability and branch (PI-R-NOPPR rows have p = 1 throughout)
    (
        "(advice[rows] >= 0) & (u[rows, 3] < p[rows])",
        (
            "(advice[rows] >= 0) & (u[rows, 3] < _p_reuse(p[rows], st.ep_step[rows]))"
            " & _branch_ok(u[rows, 0], eps[rows], p[rows])"
        ),
    ),
]
for old, new in _patches:
    assert _src.count(old) == 1, old
    _src = _src.replace(old, new)
_ns = dict(vars(batch))
_ns["_STEP_DECAY"] = False
_ns["_EXPLORE_ONLY"] = False


def _p_reuse(p, ep_step):
    # per-step reading (Fernandez & Veloso's pi-reuse): p0 * 0.95**t within each episode, reset
    # at each episode's start; PI-R-NOPPR (p == 1) keeps 1.
    if _ns["_STEP_DECAY"]:
        return np.where(p < 1.0, 0.8 * 0.95**ep_step, p)
    return p


def _branch_ok(u0, eps, p):
    # explore-only reading: advice replaces the random action only (PI-R-NOPPR unaffected)
    if _ns["_EXPLORE_ONLY"]:
        return (u0 < eps) | (p >= 1.0)
    return np.ones(len(u0), dtype=bool)


_ns["_p_reuse"], _ns["_branch_ok"] = _p_reuse, _branch_ok
exec(compile(_src, batch.__file__, "exec"), _ns)
batch._Batch.select = _ns["select"]

# -- the readings -----------------------------------------------------------------------------
READINGS = [
    # (label, episodes, schedule, step decay, explore only, Q0)
    ("as implemented: 0.8*0.95^episode, Q0=0", 100, "multiplicative", False, False, 0.0),
    ("linear 0.8-0.05*episode", 100, "linear", False, False, 0.0),
    ("per step within episode 0.8*0.95^t", 100, "multiplicative", True, False, 0.0),
    ("explore branch only, 0.8*0.95^episode", 100, "multiplicative", False, True, 0.0),
    ("explore branch only, per step", 100, "multiplicative", True, True, 0.0),
    ("300 episodes, 0.8*0.95^episode", 300, "multiplicative", False, False, 0.0),
    ("Q0=-10 (=-1/(1-gamma)), 0.8*0.95^episode", 100, "multiplicative", False, False, -10.0),
    ("Q0=-10, linear", 100, "linear", False, False, -10.0),
    ("300 episodes, explore branch only, per step", 300, "multiplicative", True, True, 0.0),
    ("300 episodes, Q0=-10, 0.8*0.95^episode", 300, "multiplicative", False, False, -10.0),
]


def run_reading(episodes, schedule, step_decay, explore_only, q0, runs):
    _ns["_STEP_DECAY"], _ns["_EXPLORE_ONLY"] = step_decay, explore_only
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
    for i, (label, episodes, schedule, step_decay, explore_only, q0) in enumerate(READINGS):
        if args.only is not None and i not in args.only:
            continue
        t = time.process_time()
        last, first = run_reading(episodes, schedule, step_decay, explore_only, q0, args.runs)
        cells = " | ".join(f"{m:.0f} ± {se:.0f}" for m, se in last)
        print(f"| {label} | {cells} | {first[0]:.0f} | {args.runs} | {episodes} |", flush=True)
        print(f"  ({time.process_time() - t:.0f} s CPU)", file=sys.stderr, flush=True)


if __name__ == "__main__":
    main()
