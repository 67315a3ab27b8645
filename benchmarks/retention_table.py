"""REPRODUCTION.md's retention table: every agent that keeps advice, under each retention.

For each of the paper's experiments whose agent keeps advice (PE-*, PI-*, MCP-*, MCRDR-*,
SC-STATE, SC-RDR) and the retention study's two users (MCRDR-REVERSED, MCRDR-MIXED), the mean
steps per episode over the first fifth and the last tenth of the episodes, with 95% intervals
(Student's t over runs), under each retention; UQL and SC-UQL beside them. Runs are paired
(run ``i`` of every experiment has the same streams), so a paired difference against PPR is
printed too for the last tenth: its 95% interval says whether the retention is better (below
0 in Mountain Car, above 0 in the car) or worse than the paper's PPR for that agent.

    python benchmarks/retention_table.py                    # 100 runs, ppr, floor and trial
    python benchmarks/retention_table.py --runs 20 --retention ppr,trial
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install needed

from benchmarks.retention_bar import MC, last_tenth, mean_interval

KEEPERS = ("pe", "pi", "state", "rdr")


def cell(x: np.ndarray) -> str:
    m, lo, hi = mean_interval(x)
    return f"{m:.0f} [{lo:.0f}, {hi:.0f}]"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--retention", default="ppr,floor,trial")
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    from rdrkit.agents import ExperimentSpec, run_batches
    from rdrkit.experiments.paper import paper_specs

    base = dict(runs=args.runs, episodes=args.episodes, seed=args.seed)
    paper = [replace(s, **base) for s in paper_specs()]
    keep = [s for s in paper if s.agent in KEEPERS]
    keep += [
        ExperimentSpec("MCRDR-REVERSED", MC, "rdr", "rules:mc_reversed", **base),
        ExperimentSpec("MCRDR-MIXED", MC, "rdr", "rules:mc_mixed", **base),
    ]
    refs = [s for s in paper if s.name in ("UQL", "SC-UQL")]
    retentions = args.retention.split(",")
    started = time.time()
    jobs = [(s, tuple(range(args.runs))) for s in refs]
    jobs += [(replace(s, retention=r), tuple(range(args.runs))) for r in retentions for s in keep]
    steps = [res.steps.astype(float) for res in run_batches(jobs)]
    ref_steps, rest = steps[: len(refs)], steps[len(refs) :]
    by = {(r, s.name): rest[k * len(keep) + j] for k, r in enumerate(retentions) for j, s in enumerate(keep)}
    fifth = max(1, args.episodes // 5)
    print("| agent | " + " | ".join(f"{r} first fifth | {r} last tenth" for r in retentions) + " |")
    print("|---|" + "---|---|" * len(retentions))
    for s, x in zip(refs, ref_steps, strict=True):
        cells = [cell(x[:, :fifth].mean(axis=1)), cell(last_tenth(x))]
        print(f"| {s.name} (no advice) | " + " | ".join(cells * len(retentions)) + " |")
    for s in keep:
        cells = []
        for r in retentions:
            x = by[(r, s.name)]
            cells += [cell(x[:, :fifth].mean(axis=1)), cell(last_tenth(x))]
        print(f"| {s.name} | " + " | ".join(cells) + " |")
    if "ppr" in retentions:
        others = [r for r in retentions if r != "ppr"]
        print(
            "\nlast tenth, paired difference against PPR (95% interval; Mountain Car: below 0 is better):\n"
        )
        print("| agent | " + " | ".join(f"{r} - ppr" for r in others) + " |")
        print("|---|" + "---|" * len(others))
        for s in keep:
            ppr = last_tenth(by[("ppr", s.name)])
            cells = []
            for r in others:
                m, lo, hi = mean_interval(last_tenth(by[(r, s.name)]) - ppr)
                better = (hi < 0) if s.env == MC else (lo > 0)
                worse = (lo > 0) if s.env == MC else (hi < 0)
                verdict = "better" if better else ("**worse**" if worse else "alike")
                cells.append(f"{m:+.0f} [{lo:+.0f}, {hi:+.0f}] {verdict}")
            print(f"| {s.name} | " + " | ".join(cells) + " |")
    print(
        f"\n({time.time() - started:.0f} s, {args.runs} paired runs x {args.episodes} episodes, seed {args.seed})"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
