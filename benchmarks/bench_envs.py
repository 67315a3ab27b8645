"""Environment throughput: the NumPy batches against one-env-at-a-time Python loops.

Mountain Car: ``gymnasium.make_vec("rdrkit/MountainCar-v0", num_envs=N)`` against a Python
loop over N of gymnasium's own ``MountainCar-v0`` (``gymnasium.make``, 1000-step cap), both
stepping N cars with the same random actions and resetting finished ones. The self-driving
car: the pymunk env (through ``gymnasium.make``, and bare) under random actions, and its
NumPy batch at 100 and N cars. Everything is timed in this one process, so the ratios hold
on any machine; each figure is the best of ``--repeat`` rounds.

    python benchmarks/bench_envs.py [--cars 1000] [--repeat 3] [--quick]

Random actions are the slow case for the car: it crashes every ~40 steps and each restart
casts 72 rays.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install needed

import gymnasium

import rdrkit  # noqa: F401  (registers the environments)

MC, CAR = "rdrkit/MountainCar-v0", "rdrkit/SelfDrivingCar-v0"


def best_rate(run: Callable[[], int], repeat: int) -> float:
    """The best steps per second of ``repeat`` calls of ``run`` (which returns its step count)."""
    best = 0.0
    for _ in range(repeat):
        start = time.perf_counter()
        steps = run()
        best = max(best, steps / (time.perf_counter() - start))
    return best


def loop_over_envs(
    make: Callable[[], gymnasium.Env], n: int, rounds: int, n_actions: int
) -> Callable[[], int]:
    """A Python loop stepping ``n`` single envs ``rounds`` times with random actions."""
    envs = [make() for _ in range(n)]
    for i, env in enumerate(envs):
        env.reset(seed=i)
    actions = np.random.default_rng(0).integers(0, n_actions, (rounds, n)).tolist()

    def run() -> int:
        for row in actions:
            for env, a in zip(envs, row, strict=False):
                _, _, terminated, truncated, _ = env.step(a)
                if terminated or truncated:
                    env.reset()
        return rounds * n

    return run


def vector(env_id: str, n: int, rounds: int, n_actions: int) -> Callable[[], int]:
    """``rounds`` steps of ``gymnasium.make_vec(env_id, num_envs=n)`` (it resets by itself)."""
    env = gymnasium.make_vec(env_id, num_envs=n)
    env.reset(seed=0)
    actions = np.random.default_rng(0).integers(0, n_actions, (rounds, n))

    def run() -> int:
        for row in actions:
            env.step(row)
        return rounds * n

    return run


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cars", type=int, default=1000, help="batch size (default 1000)")
    parser.add_argument("--repeat", type=int, default=3, help="rounds per figure, best kept")
    parser.add_argument("--quick", action="store_true", help="fewer steps (a smoke run)")
    args = parser.parse_args()
    n, k = args.cars, (1 if args.quick else 4)

    print(f"Mountain Car, {n} cars, random actions")
    gym_loop = best_rate(
        loop_over_envs(lambda: gymnasium.make("MountainCar-v0", max_episode_steps=1000), n, 5 * k, 3),
        args.repeat,
    )
    batch = best_rate(vector(MC, n, 250 * k, 3), args.repeat)
    print(f"  {'gymnasium MountainCar-v0, Python loop':<39}: {gym_loop:12,.0f} env-steps/s")
    print(f"  {'rdrkit make_vec (NumPy batch)':<39}: {batch:12,.0f} env-steps/s")
    print(f"  {'ratio':<39}: {batch / gym_loop:12.1f}x  (required >= 30x, target 100x)")

    print("Self-driving car, random actions")
    wrapped = best_rate(loop_over_envs(lambda: gymnasium.make(CAR), 1, 5000 * k, 5), args.repeat)
    bare = best_rate(loop_over_envs(lambda: gymnasium.make(CAR).unwrapped, 1, 5000 * k, 5), args.repeat)
    print(f"  {'pymunk env via gymnasium.make':<39}: {wrapped:12,.0f} steps/s")
    print(f"  {'pymunk env, bare (no wrappers)':<39}: {bare:12,.0f} steps/s")
    for cars in sorted({100, n}):
        rate = best_rate(vector(CAR, cars, max(20, 2000 * k // cars), 5), args.repeat)
        label = f"NumPy batch, {cars} cars"
        print(f"  {label:<39}: {rate:12,.0f} car-steps/s  ({rate / wrapped:.1f}x the pymunk env)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
