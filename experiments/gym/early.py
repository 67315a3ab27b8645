"""Does rule-based advice beat unassisted Q-learning early on? One line per environment.

Reads each results directory's ``episodes.csv`` (from ``rdrkit experiment
experiments/gym/ENV.toml --out results/gym/ENV``) and compares, over the first ``--episodes``
episodes (default 20), each run's mean episode reward between ``RDR`` and ``UQL``. The
threshold was set before any run: RDR beats UQL when its mean is higher and the 95%
interval of the difference (normal approximation over runs, Welch) excludes 0.

    python experiments/gym/early.py results/gym/cartpole results/gym/taxi ...
"""

from __future__ import annotations

import argparse
import csv
import math
from collections import defaultdict
from pathlib import Path


def per_run_means(path: Path, first: int) -> dict[str, list[float]]:
    sums: dict[tuple[str, int], list[float]] = defaultdict(list)
    with open(path / "episodes.csv", newline="") as f:
        for row in csv.DictReader(f):
            if int(row["episode"]) <= first:
                sums[(row["experiment"], int(row["run"]))].append(float(row["reward"]))
    out: dict[str, list[float]] = defaultdict(list)
    for (name, _), rewards in sorted(sums.items()):
        out[name].append(sum(rewards) / len(rewards))
    return out


def mean_var(xs: list[float]) -> tuple[float, float]:
    m = sum(xs) / len(xs)
    return m, sum((x - m) ** 2 for x in xs) / max(len(xs) - 1, 1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("dirs", nargs="+", type=Path)
    parser.add_argument("--episodes", type=int, default=20)
    args = parser.parse_args()
    print(f"| results | UQL reward, episodes 1-{args.episodes} | RDR | RDR - UQL (95% CI) | beats? |")
    print("| --- | --- | --- | --- | --- |")
    for d in args.dirs:
        runs = per_run_means(d, args.episodes)
        (mq, vq), (mr, vr) = mean_var(runs["UQL"]), mean_var(runs["RDR"])
        diff = mr - mq
        half = 1.96 * math.sqrt(vq / len(runs["UQL"]) + vr / len(runs["RDR"]))
        beats = "yes" if diff - half > 0 else "no"
        print(
            f"| {d.name} | {mq:.2f} | {mr:.2f} | {diff:+.2f} ({diff - half:+.2f}, {diff + half:+.2f}) | {beats} |"
        )


if __name__ == "__main__":
    main()
