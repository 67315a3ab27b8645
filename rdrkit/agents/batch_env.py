"""Environments for the batch engine: every run's env stepped at once, shrinkable.

Run ``i``'s env is seeded with ``env_seeds[i]`` on its first reset and then draws from its
own generator, as ``Trainer``'s one env does, so episodes start in the same places.

Mountain Car is stepped here as NumPy arrays, with gymnasium's constants and its order of
float64 operations (a test holds it equal to ``Trainer`` on gymnasium's env). rdrkit's
``MountainCarVectorEnv`` computes the same thing; this one exists because the engine drops
finished runs from its arrays (``compact``) and resets cars one by one without spending a
step on it, neither of which a gymnasium vector env can do. The self-driving car
uses rdrkit's NumPy car batch; any other env is a list of gymnasium envs.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from rdrkit.envs import register_envs
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID, SELF_DRIVING_CAR_ID

__all__ = ["ListBatchEnv", "MountainCarBatch", "make_batch_env"]


class ListBatchEnv:
    """One gymnasium env per run, stepped in a Python loop."""

    def __init__(self, env_id: str, env_seeds: Sequence[int], max_steps: Sequence[int]) -> None:
        import gymnasium

        self._envs = [gymnasium.make(env_id, max_episode_steps=int(m)) for m in max_steps]
        self._seeds = [int(s) for s in env_seeds]

    def reset(self) -> np.ndarray:
        """The first observation of every run."""
        return np.stack([env.reset(seed=s)[0] for env, s in zip(self._envs, self._seeds, strict=False)])

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(observations, rewards, terminated, truncated) after each run's action."""
        out = [env.step(int(a))[:4] for env, a in zip(self._envs, actions, strict=False)]
        obs, reward, terminated, truncated = zip(*out, strict=False)
        return np.stack(obs), np.array(reward, dtype=np.float64), np.array(terminated), np.array(truncated)

    def reset_done(self, obs: np.ndarray, done: np.ndarray) -> np.ndarray:
        """``obs`` with the runs in ``done`` restarted."""
        obs = obs.copy()
        for i in np.flatnonzero(done):
            obs[i] = self._envs[i].reset()[0]
        return obs

    def compact(self, keep: np.ndarray) -> None:
        """Keep only the runs in ``keep`` (a Boolean mask)."""
        for i in np.flatnonzero(~keep):
            self._envs[i].close()
        self._envs = [e for e, k in zip(self._envs, keep, strict=False) if k]

    def close(self) -> None:
        for env in self._envs:
            env.close()


@functools.cache
def _numpy_cos_is_math_cos() -> bool:
    # gymnasium uses math.cos; a SIMD np.cos could differ in the last bit on some CPUs.
    xs = np.linspace(-3.6, 1.8, 20001)
    return bool(np.array_equal(np.cos(xs), np.fromiter(map(math.cos, xs), float, xs.size)))


class MountainCarBatch:
    """Gymnasium's Mountain Car for every run, as arrays."""

    def __init__(self, env_seeds: Sequence[int], max_steps: Sequence[int]) -> None:
        from gymnasium.envs.classic_control.mountain_car import MountainCarEnv
        from gymnasium.utils import seeding

        self._physics = MountainCarEnv()
        self._rngs = [seeding.np_random(int(s))[0] for s in env_seeds]
        self.max_steps = np.asarray(max_steps, dtype=np.int64)
        n = len(self._rngs)
        self.position = np.zeros(n)
        self.velocity = np.zeros(n)
        self.steps = np.zeros(n, dtype=np.int64)

    def _restart(self, mask: np.ndarray) -> None:
        for i in np.flatnonzero(mask):
            self.position[i] = self._rngs[i].uniform(low=-0.6, high=-0.4)
        self.velocity[mask] = 0.0
        self.steps[mask] = 0

    def _observe(self) -> np.ndarray:
        obs = np.empty((self.position.size, 2), dtype=np.float32)
        obs[:, 0], obs[:, 1] = self.position, self.velocity
        return obs

    def reset(self) -> np.ndarray:
        self._restart(np.ones(len(self._rngs), dtype=bool))
        return self._observe()

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        p = self._physics
        cos = (
            np.cos(3 * self.position)
            if _numpy_cos_is_math_cos()
            else np.fromiter((math.cos(3 * x) for x in self.position), float, self.position.size)
        )
        velocity = self.velocity + ((actions - 1) * p.force + cos * (-p.gravity))
        # np.clip's result, without its per-call overhead
        velocity = np.minimum(np.maximum(velocity, -p.max_speed), p.max_speed)
        position = np.minimum(np.maximum(self.position + velocity, p.min_position), p.max_position)
        velocity[(position == p.min_position) & (velocity < 0)] = 0.0
        self.position, self.velocity = position, velocity
        self.steps += 1
        terminated = (position >= p.goal_position) & (velocity >= p.goal_velocity)
        return self._observe(), np.full(position.size, -1.0), terminated, self.steps >= self.max_steps

    def reset_done(self, obs: np.ndarray, done: np.ndarray) -> np.ndarray:
        self._restart(done)
        return self._observe()

    def compact(self, keep: np.ndarray) -> None:
        self._rngs = [g for g, k in zip(self._rngs, keep, strict=False) if k]
        self.position, self.velocity, self.steps = self.position[keep], self.velocity[keep], self.steps[keep]
        self.max_steps = self.max_steps[keep]

    def close(self) -> None:
        pass


def make_batch_env(env_id: str, env_seeds: Sequence[int], max_steps: Sequence[int]) -> Any:
    """The batch of ``env_id`` for these runs (seeds and step caps, one per run).

    The car uses rdrkit's ``SelfDrivingCarBatch`` (NumPy, equal to the pymunk env car for
    car, with this same interface).
    """
    register_envs()
    if env_id == MOUNTAIN_CAR_ID:
        return MountainCarBatch(env_seeds, max_steps)
    if env_id == SELF_DRIVING_CAR_ID:
        from rdrkit.envs.car_batch import SelfDrivingCarBatch

        return SelfDrivingCarBatch([int(s) for s in env_seeds], np.asarray(max_steps, dtype=np.int64))
    return ListBatchEnv(env_id, env_seeds, max_steps)
