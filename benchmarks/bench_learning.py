"""The batched learning loop (advice and simulated users included) against the naive loop.

The naive loop is what one writes first: a Python loop over gymnasium's ``MountainCar-v0``
with a NumPy Q-table (the paper's parameters), one step at a time. The batched loop is
``rdrkit.agents.run_batches`` on the paper's Mountain Car experiments (the 13 agent/user
combinations, PI-R without PPR, the 4 state-based and 4 rule-based agents of the rule study),
runs of all of them in one batch. Both are timed in the same process, so the ratio holds on
any machine. Also prints what an episode costs, for sizing the reproduction.

    python benchmarks/bench_learning.py [--runs N] [--episodes E] [--repeat K] [--no-rules]

Times are CPU seconds of this process, best of ``--repeat``. The default batch (50 runs of
each experiment) is what one of two cores gets in a full reproduction.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install needed

MC = "rdrkit/MountainCar-v0"


def naive_loop(steps: int, seed: int = 0) -> float:
    """Steps per second of a plain per-step Q-learning loop on gymnasium's Mountain Car."""
    import gymnasium

    env = gymnasium.make("MountainCar-v0", max_episode_steps=1000)
    rng = np.random.default_rng(seed)
    q = np.zeros((400, 3))
    low, width = np.array([-1.2, -0.07]), np.array([1.8, 0.14]) / 20

    def index(o: np.ndarray) -> int:
        b = np.clip(((o - low) / width).astype(int), 0, 19)
        return int(b[0] * 20 + b[1])

    obs, _ = env.reset(seed=seed)
    s = index(obs)
    start = time.process_time()
    for _ in range(steps):
        a = int(rng.integers(3)) if rng.random() < 0.1 else int(np.argmax(q[s]))
        obs, r, term, trunc, _ = env.step(a)
        s2 = index(obs)
        q[s, a] += 0.25 * ((r if term else r + 0.9 * q[s2].max()) - q[s, a])
        s = s2
        if term or trunc:
            obs, _ = env.reset()
            s = index(obs)
    return steps / (time.process_time() - start)


def paper_mc_jobs(runs: int, episodes: int) -> list:
    """The paper's 22 Mountain Car experiments, ``runs`` runs of ``episodes`` episodes each."""
    from rdrkit.agents import ExperimentSpec

    specs = [ExperimentSpec("UQL", MC, "q")]
    for level in ("optimistic", "realistic", "pessimistic"):
        for agent, kind in (
            ("npe", "evaluative"),
            ("pe", "evaluative"),
            ("npi", "informative"),
            ("pi", "informative"),
        ):
            specs.append(ExperimentSpec(f"{agent.upper()}-{level[0].upper()}", MC, agent, f"{kind}-{level}"))
    specs.append(ExperimentSpec("PI-R-NOPPR", MC, "pi-noppr", "informative-realistic"))
    for limit in ("FULL", "HALF", "QUARTER", "MIDDLE"):
        specs.append(ExperimentSpec(f"MCP-{limit}", MC, "state", f"state:MC-{limit}"))
        specs.append(ExperimentSpec(f"MCRDR-{limit}", MC, "rdr", f"rules:mc_{limit.lower()}"))
    return [(s.with_(runs=runs, episodes=episodes), range(runs)) for s in specs]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--runs", type=int, default=50, help="runs per experiment (default 50: one core's half)"
    )
    parser.add_argument("--episodes", type=int, default=10, help="episodes per run (default 10)")
    parser.add_argument("--naive-steps", type=int, default=30_000)
    parser.add_argument("--repeat", type=int, default=2, help="best of this many timings (default 2)")
    parser.add_argument(
        "--no-rules", action="store_true", help="leave out the rule-based users (no parser needed)"
    )
    args = parser.parse_args()
    from rdrkit.agents.batch import run_batches

    # CPU time, best of --repeat: the machine is shared, and wall time on a loaded machine
    # measures the other processes as much as this one.
    naive = max(naive_loop(args.naive_steps, seed) for seed in range(args.repeat))
    jobs = paper_mc_jobs(args.runs, args.episodes)
    if args.no_rules:
        jobs = [j for j in jobs if j[0].agent != "rdr"]
    elapsed = float("inf")
    for _ in range(args.repeat):
        start = time.process_time()
        results = run_batches(jobs)
        elapsed = min(elapsed, time.process_time() - start)
    steps = int(sum(r.steps.sum() for r in results))
    episodes = sum(r.steps.size for r in results)
    batched = steps / elapsed
    print(f"naive loop (gymnasium MountainCar-v0 + NumPy Q-table): {naive:12,.0f} steps/s")
    print(
        f"batched ({len(jobs)} experiments x {args.runs} runs x {args.episodes} episodes, advice included):"
    )
    print(f"  {steps:,} steps in {elapsed:.2f} s = {batched:12,.0f} steps/s")
    print(f"ratio: {batched / naive:.1f}x")
    print(
        f"cost: {elapsed / episodes * 1e3:.3f} ms per episode, {elapsed / steps * 1e6:.3f} us per step (one core)"
    )


if __name__ == "__main__":
    main()
