"""The learning engine against the naive loop and against the limit loop, interleaved in one process.

The naive loop is what one writes first: a Python loop over ``gymnasium.make(...)`` with a
NumPy Q-table (the paper's parameters), one step at a time, on Mountain Car (gymnasium's
``MountainCar-v0``) and on the car (``rdrkit/SelfDrivingCar-v0``, the pymunk env). The
limit loop (``benchmarks/limit_loop.py``) is the least a step can cost: a hand-written numba
loop that does the same work per step and gives rdrkit's step counts (checked here first,
run for run). Against them, rdrkit's engine (``rdrkit.agents.run_batches``, the compiled
kernel):

- ``uql`` / ``rdr``: UQL and MCRDR-FULL (the MC-FULL rule user), each against the limit
  loop doing the same (targets: at least 0.8x and 0.6x the limit);
- ``mc``: the paper's 22 Mountain Car experiments in one batch, against the naive loop;
- ``car``: the car's 3 experiments in one batch, against the naive loop (target: 60x).

Every measurement is CPU time in this process; the rounds interleave them (naive, limit,
engine, ...) so a change of load hits all alike, and each ratio is the median over the
rounds of that round's ratio. The compiled code is loaded (or compiled) before the first
round. ``uptime``'s load is printed before and after: the machine may be shared. Each
target ends as a ``RESULT`` line (``benchmarks/targets.py``): figure, target, met or not, load;
the exit status is 1 when one is not met.

    python benchmarks/bench_learning.py [--runs N] [--episodes E] [--rounds K] [--quick]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run from a checkout, no install needed
sys.path.insert(0, str(ROOT / "benchmarks"))

import targets  # noqa: E402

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


def limit(kind: str, runs: int, episodes: int) -> tuple[int, float, np.ndarray]:
    """(steps, CPU seconds, steps per run and episode) of the limit loop, UQL or MCRDR-FULL."""
    import limit_loop

    steps = np.zeros((runs, episodes), dtype=np.int64)
    given = np.zeros((runs, episodes), dtype=np.int64)
    start = time.process_time()
    for r in range(runs):
        agent, env = limit_loop.run_streams(0, r)
        if kind == "uql":
            limit_loop.uql(agent, env, episodes, steps[r])
        else:
            limit_loop.rdr_full(agent, env, episodes, steps[r], given[r])
    return int(steps.sum()), time.process_time() - start, steps


def single_jobs(kind: str, runs: int, episodes: int) -> list:
    """rdrkit's UQL or MCRDR-FULL, as the limit loop runs them."""
    from rdrkit.agents import ExperimentSpec

    spec = (
        ExperimentSpec("UQL", MC, "q")
        if kind == "uql"
        else ExperimentSpec("MCRDR-FULL", MC, "rdr", "rules:mc_full")
    )
    return [(spec.with_(runs=runs, episodes=episodes), range(runs))]


def engine(jobs: list) -> tuple[int, float, list]:
    """(steps, CPU seconds, results) of rdrkit's engine on ``jobs``."""
    from rdrkit.agents import run_batches

    start = time.process_time()
    results = run_batches(jobs)
    elapsed = time.process_time() - start
    return int(sum(r.steps.sum() for r in results)), elapsed, results


def load() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True, check=False).stdout.strip()


BENCH = "bench_learning"
# issue 20's targets: (ratio, what it is, at least); the paper's 22 Mountain Car experiments
# against the naive loop are printed above, without a target
TARGETS = (
    ("uql", "Mountain Car UQL / limit loop", 0.8),
    ("rdr", "Mountain Car MCRDR-FULL (rule user) / limit loop with its rules", 0.6),
    ("car", "car, 3 experiments / naive gymnasium loop", 60.0),
)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--runs", type=int, default=50, help="runs per experiment (default 50: one core's half)"
    )
    parser.add_argument("--episodes", type=int, default=10, help="episodes per run (default 10)")
    parser.add_argument(
        "--single-runs", type=int, default=20, help="runs of UQL / MCRDR-FULL against the limit"
    )
    parser.add_argument("--single-episodes", type=int, default=100, help="their episodes (default 100)")
    parser.add_argument("--naive-steps", type=int, default=30_000)
    parser.add_argument("--rounds", type=int, default=5, help="interleaved rounds (default 5)")
    parser.add_argument("--quick", action="store_true", help="a smoke run: small batches, 2 rounds")
    args = parser.parse_args()
    if args.quick:
        args.runs, args.episodes, args.single_runs, args.single_episodes = 5, 2, 4, 10
        args.naive_steps, args.rounds = 3000, 2
    print("load before:", load(), "|", targets.load(), flush=True)
    single = {k: single_jobs(k, args.single_runs, args.single_episodes) for k in ("uql", "rdr")}
    paper = {"mc": paper_mc_jobs(args.runs, args.episodes), "car": paper_car_jobs(args.runs, args.episodes)}
    engine(paper_mc_jobs(1, 1) + single["rdr"][:0])  # load or compile the kernel, and the limit loop
    engine(paper_car_jobs(1, 1))
    limit("uql", 1, 1)
    limit("rdr", 1, 1)
    for kind, jobs in single.items():  # the limit loop must do rdrkit's work: the same step counts
        _, _, steps = limit(kind, args.single_runs, args.single_episodes)
        assert np.array_equal(steps, engine(jobs)[2][0].steps), (
            f"the limit loop's {kind} differs from rdrkit's"
        )
    ratios: dict[str, list[float]] = {k: [] for k in ("uql", "rdr", "mc", "car")}
    rates: dict[str, list[float]] = {}
    for _ in range(args.rounds):
        naive = {"mc": naive_mc(args.naive_steps), "car": naive_car(args.naive_steps)}
        for kind in ("uql", "rdr"):
            steps, seconds, _ = limit(kind, args.single_runs, args.single_episodes)
            ours, our_seconds, _ = engine(single[kind])
            ratios[kind].append((ours / our_seconds) / (steps / seconds))
            rates.setdefault(f"limit-{kind}", []).append(steps / seconds)
            rates.setdefault(f"rdrkit-{kind}", []).append(ours / our_seconds)
        for env in ("mc", "car"):
            steps, seconds, _ = engine(paper[env])
            ratios[env].append((steps / seconds) / (naive[env][0] / naive[env][1]))
            rates.setdefault(f"naive-{env}", []).append(naive[env][0] / naive[env][1])
            rates.setdefault(f"rdrkit-{env}", []).append(steps / seconds)
    for what, values in rates.items():
        print(f"{what:>12}: median {np.median(values):>12,.0f} steps/s over {len(values)} rounds")
    for what, against in (("uql", "limit"), ("rdr", "limit"), ("mc", "naive"), ("car", "naive")):
        values = ratios[what]
        print(
            f"ratio rdrkit-{what} / {against}-{what}: median {np.median(values):6.2f}x "
            f"(rounds: {', '.join(f'{v:.2f}' for v in values)})"
        )
    print(
        f"single: {args.single_runs} runs x {args.single_episodes} episodes; paper batches: "
        f"22 MC / 3 car experiments x {args.runs} runs x {args.episodes} episodes"
    )
    print("load after:", load(), "|", targets.load(), flush=True)
    met = [
        targets.result(BENCH, what, float(np.median(ratios[key])), "x", aim, at_least=True)
        for key, what, aim in TARGETS
    ]
    return 0 if all(met) else 1


if __name__ == "__main__":
    sys.exit(main())
