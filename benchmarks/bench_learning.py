"""The learning engines (advice and simulated users included) against the naive loop, side by side.

The naive loop is what one writes first: a Python loop over ``gymnasium.make(...)`` with a
NumPy Q-table (the paper's parameters), one step at a time. It is measured on Mountain Car
(gymnasium's ``MountainCar-v0``) and on the car (``rdrkit/SelfDrivingCar-v0``, the pymunk
env). Against it: the paper's experiments through the NumPy batch engine
(``rdrkit.agents.batch``, the reference engine) and through the compiled one
(``rdrkit.agents.fast``, numba): the 22 Mountain Car experiments (13 agent/user pairs,
PI-R without PPR, the rule study's 4 state-based and 4 rule-based agents) in one batch, and
the car's 3 in another. Each measurement runs in a process of its own, one after the other
(one job each), and reports its CPU seconds; the ratios are printed at the end.

    python benchmarks/bench_learning.py [--runs N] [--episodes E] [--repeat K] [--quick]

The default batch (50 runs of each experiment, 10 episodes) is one core's half of a full
reproduction's runs. The compiled engine is warmed up (numba compiles once, then caches)
before it is timed; the warm-up is reported apart.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run from a checkout, no install needed

MC = "rdrkit/MountainCar-v0"
CAR = "rdrkit/SelfDrivingCar-v0"


def naive_mc(steps: int, seed: int = 0) -> tuple[int, float]:
    """(steps, CPU seconds) of a plain per-step Q-learning loop on gymnasium's Mountain Car."""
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
    return steps, time.process_time() - start


def naive_car(steps: int, seed: int = 0) -> tuple[int, float]:
    """The same loop on ``gymnasium.make("rdrkit/SelfDrivingCar-v0")`` (2^8 x 9 states, 5 actions)."""
    import gymnasium

    import rdrkit  # noqa: F401  (registers the environments)

    env = gymnasium.make(CAR)
    rng = np.random.default_rng(seed)
    q = np.zeros((256 * 9, 5))
    bits = 2 ** np.arange(7, -1, -1)

    def index(o: np.ndarray) -> int:
        return int((o[:8] >= 0.5) @ bits) * 9 + int((o[8] - 0.75) / 0.5)

    obs, _ = env.reset(seed=seed)
    s = index(obs)
    start = time.process_time()
    for _ in range(steps):
        a = int(rng.integers(5)) if rng.random() < 0.01 else int(np.argmax(q[s]))
        obs, r, term, trunc, _ = env.step(a)
        s2 = index(obs)
        q[s, a] += 0.1 * ((r if term else r + 0.999 * q[s2].max()) - q[s, a])
        s = s2
        if term or trunc:
            obs, _ = env.reset()
            s = index(obs)
    return steps, time.process_time() - start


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


def paper_car_jobs(runs: int, episodes: int) -> list:
    """The paper's 3 car experiments."""
    from rdrkit.agents import ExperimentSpec

    specs = [
        ExperimentSpec("SC-UQL", CAR, "q"),
        ExperimentSpec("SC-STATE", CAR, "state", "state:SC-AVOID"),
        ExperimentSpec("SC-RDR", CAR, "rdr", "rules:sc_avoid"),
    ]
    return [(s.with_(runs=runs, episodes=episodes), range(runs)) for s in specs]


def engine(name: str, env: str, runs: int, episodes: int) -> tuple[int, float]:
    """(steps, CPU seconds) of one engine on the paper's experiments of one env."""
    from rdrkit.agents.fast import run_batches

    run_batches((paper_mc_jobs if env == "mc" else paper_car_jobs)(1, 1))  # compile (or load the cache)
    jobs = (paper_mc_jobs if env == "mc" else paper_car_jobs)(runs, episodes)
    start = time.process_time()
    results = run_batches(jobs)
    elapsed = time.process_time() - start
    return int(sum(r.steps.sum() for r in results)), elapsed


def measure(what: str, args: argparse.Namespace) -> tuple[int, float]:
    """One measurement, in this process: best (fastest) of ``--repeat``."""
    best: tuple[int, float] | None = None
    for seed in range(args.repeat):
        if what == "naive-mc":
            got = naive_mc(args.naive_steps, seed)
        elif what == "naive-car":
            got = naive_car(args.naive_steps, seed)
        else:
            kind, env = what.split("-")
            got = engine(kind, env, args.runs, args.episodes)
        if best is None or got[0] / got[1] > best[0] / best[1]:
            best = got
    assert best is not None
    return best


def in_own_process(what: str, argv: list[str]) -> tuple[int, float]:
    """``measure(what)`` in a fresh process (``--measure``), so no engine warms another's caches."""
    out = subprocess.run(
        [sys.executable, __file__, "--measure", what, *argv], check=True, capture_output=True, text=True
    )
    steps, seconds = json.loads(out.stdout.strip().splitlines()[-1])
    return steps, seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--runs", type=int, default=50, help="runs per experiment (default 50: one core's half)"
    )
    parser.add_argument("--episodes", type=int, default=10, help="episodes per run (default 10)")
    parser.add_argument("--naive-steps", type=int, default=30_000)
    parser.add_argument("--repeat", type=int, default=2, help="best of this many timings (default 2)")
    parser.add_argument(
        "--quick", action="store_true", help="a smoke run: 5 runs, 2 episodes, 3,000 naive steps"
    )
    parser.add_argument("--measure", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.quick:
        args.runs, args.episodes, args.naive_steps, args.repeat = 5, 2, 3000, 1
    if args.measure:
        print(json.dumps(measure(args.measure, args)))
        return
    argv = [f"--runs={args.runs}", f"--episodes={args.episodes}", f"--naive-steps={args.naive_steps}"]
    argv.append(f"--repeat={args.repeat}")
    rate = {}
    for what in ("naive-mc", "fast-mc", "naive-car", "fast-car"):
        steps, seconds = in_own_process(what, argv)
        rate[what] = steps / seconds
        print(
            f"{what:>10}: {steps:>12,} steps in {seconds:7.2f} CPU s = {rate[what]:>12,.0f} steps/s",
            flush=True,
        )
    print(f"batches: 22 Mountain Car / 3 car experiments x {args.runs} runs x {args.episodes} episodes")
    for env, aim in (("mc", 100), ("car", 30)):
        for kind in ("fast",):
            ratio = rate[f"{kind}-{env}"] / rate[f"naive-{env}"]
            print(f"ratio {kind}-{env} / naive-{env}: {ratio:6.1f}x  (aim >= {aim}x)")


if __name__ == "__main__":
    main()
