"""REPRODUCTION.md's retention tables from a sweep directory: every agent that keeps advice, per retention.

Reads what ``rdrkit sweep`` wrote (``sweep.json``, and each setting's ``settings/<dir>/summary.json``
with its ``per_run`` measures); nothing is recomputed. The settings used are ``base`` (the paper's
PPR) and every ``retention=VALUE`` setting of the sweep. For each experiment whose runs a retention
changes (the agents that keep advice) and for UQL and SC-UQL beside them: the mean steps per episode
over the first fifth and the last tenth of the episodes, with 95% intervals (Student's t over runs);
then the last tenth's paired difference against PPR (run ``i`` of every setting has the same
streams), whose 95% interval says whether the retention is better (below 0 in Mountain Car, above 0
in the car: there more steps is better), **worse**, or alike for that agent.

    python benchmarks/retention_sweep.py experiments/sweep-run
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install needed

from benchmarks.retention_bar import MC, mean_interval

REFERENCES = ("UQL", "SC-UQL")


def cell(x: np.ndarray) -> str:
    m, lo, hi = mean_interval(x)
    return f"{m:.0f} [{lo:.0f}, {hi:.0f}]"


def load(directory: Path) -> tuple[list[str], dict[str, dict], int]:
    """The retentions (``ppr`` first), each one's experiments (name -> summary), and the run count."""
    if not (directory / "sweep.json").is_file():
        raise SystemExit(f"{directory}: not a sweep's output directory (no sweep.json)")
    sweep = json.loads((directory / "sweep.json").read_text())
    by_name = {s["name"]: s["directory"] for s in sweep["settings"]}
    if "base" not in by_name:
        raise SystemExit(f"{directory / 'sweep.json'}: no 'base' setting")
    chosen = {"ppr": by_name["base"]}
    for name, d in by_name.items():
        if name.startswith("retention="):
            chosen[name.split("=", 1)[1]] = d
    if len(chosen) == 1:
        raise SystemExit(f"{directory / 'sweep.json'}: no 'retention=...' setting")
    experiments = {
        r: json.loads((directory / "settings" / d / "summary.json").read_text())["experiments"]
        for r, d in chosen.items()
    }
    return list(chosen), experiments, int(sweep["config"]["sweep"]["runs"])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("directory", type=Path, help="a sweep's output directory (sweep.json, settings/)")
    args = ap.parse_args(argv)
    retentions, experiments, runs = load(args.directory)
    base = experiments["ppr"]

    def per_run(r: str, name: str, measure: str) -> np.ndarray:
        return np.asarray(experiments[r][name]["per_run"][measure], dtype=float)

    keep = [
        name
        for name in base
        if any(experiments[r][name]["per_run"]["steps"] != base[name]["per_run"]["steps"] for r in retentions)
    ]
    for measure, title in (("steps_late", "last tenth"), ("steps_early", "first fifth")):
        print(f"\nmean steps per episode, {title} (95% interval; {runs} runs):\n")
        print("| agent | " + " | ".join(retentions) + " |")
        print("|---|" + "---|" * len(retentions))
        for name in [n for n in REFERENCES if n in base] + keep:
            label = f"{name} (no advice)" if name in REFERENCES else name
            print(f"| {label} | " + " | ".join(cell(per_run(r, name, measure)) for r in retentions) + " |")
    others = retentions[1:]
    print("\nlast tenth, paired difference against PPR (95% interval; Mountain Car: below 0 is better):\n")
    print("| agent | " + " | ".join(f"{r} - ppr" for r in others) + " |")
    print("|---|" + "---|" * len(others))
    for name in keep:
        ppr = per_run("ppr", name, "steps_late")
        cells = []
        for r in others:
            m, lo, hi = mean_interval(per_run(r, name, "steps_late") - ppr)
            mc = base[name]["env"] == MC
            better = (hi < 0) if mc else (lo > 0)
            worse = (lo > 0) if mc else (hi < 0)
            verdict = "better" if better else ("**worse**" if worse else "alike")
            cells.append(f"{m:+.0f} [{lo:+.0f}, {hi:+.0f}] {verdict}")
        print(f"| {name} | " + " | ".join(cells) + " |")
    print(f"\n(from {args.directory}: {runs} paired runs per experiment)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
