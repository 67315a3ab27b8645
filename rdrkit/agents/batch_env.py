"""Environments for the batch engine: every run's env stepped at once, shrinkable.

Run ``i``'s env is seeded with ``env_seeds[i]`` on its first reset and then draws from its
own generator, as ``Trainer``'s one env does, so episodes start in the same places.

Mountain Car is stepped by ``rdrkit.envs.mountain_car_physics.mountain_car_step``, the
kernel rdrkit's ``MountainCarVectorEnv`` steps too (a test holds it equal to ``Trainer`` on
gymnasium's env); this wrapper exists because the engine drops
finished runs from its arrays (``compact``) and resets cars one by one without spending a
step on it, neither of which a gymnasium vector env can do. The self-driving car
uses rdrkit's NumPy car batch; any other env is a list of gymnasium envs.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from rdrkit.envs import register_envs
from rdrkit.envs.mountain_car_physics import GYMNASIUM_START, mountain_car_physics, mountain_car_step
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID, SELF_DRIVING_CAR_ID

__all__ = ["ListBatchEnv", "MountainCarBatch", "make_batch_env"]


class ListBatchEnv:
    """One gymnasium env per run, stepped in a Python loop."""

    def __init__(self, env_id: str, env_seeds: Sequence[int], max_steps: Sequence[int] | np.ndarray) -> None:
        import gymnasium

        from rdrkit.envs.modules import import_for

        import_for(env_id)  # a module only when named on the command line (or imported already)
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


class MountainCarBatch:
    """Gymnasium's Mountain Car for every run, as arrays."""

    def __init__(
        self,
        env_seeds: Sequence[int],
        max_steps: Sequence[int] | np.ndarray,
        starts: Sequence[tuple[float, float]] | None = None,
    ) -> None:
        from gymnasium.utils import seeding

        self._physics = mountain_car_physics()
        self._rngs = [seeding.np_random(int(s))[0] for s in env_seeds]
        self._starts = list(starts) if starts is not None else [GYMNASIUM_START] * len(self._rngs)
        self.max_steps = np.asarray(max_steps, dtype=np.int64)
        n = len(self._rngs)
        self.position = np.zeros(n)
        self.velocity = np.zeros(n)
        self.steps = np.zeros(n, dtype=np.int64)

    def _restart(self, mask: np.ndarray) -> None:
        for i in np.flatnonzero(mask):
            low, high = self._starts[i]
            self.position[i] = self._rngs[i].uniform(low=low, high=high)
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
        self.position, self.velocity, terminated = mountain_car_step(
            self._physics, self.position, self.velocity, actions
        )
        self.steps += 1
        return self._observe(), np.full(self.position.size, -1.0), terminated, self.steps >= self.max_steps

    def reset_done(self, obs: np.ndarray, done: np.ndarray) -> np.ndarray:
        self._restart(done)
        return self._observe()

    def compact(self, keep: np.ndarray) -> None:
        self._rngs = [g for g, k in zip(self._rngs, keep, strict=False) if k]
        self._starts = [b for b, k in zip(self._starts, keep, strict=False) if k]
        self.position, self.velocity, self.steps = self.position[keep], self.velocity[keep], self.steps[keep]
        self.max_steps = self.max_steps[keep]

    def close(self) -> None:
        pass


def make_batch_env(
    env_id: str,
    env_seeds: Sequence[int],
    max_steps: Sequence[int] | np.ndarray,
    *,
    mc_starts: Sequence[tuple[float, float]] | None = None,
    car_start_velocity: str = "fixed",
) -> Any:
    """The batch of ``env_id`` for these runs (seeds and step caps, one per run).

    ``mc_starts`` are Mountain Car's start ranges, one per run; ``car_start_velocity`` is
    the car's knob for the whole batch ("random": ``start_velocity=None``). The car uses
    rdrkit's ``SelfDrivingCarBatch`` (NumPy, equal to the pymunk env car for car, with this
    same interface).
    """
    register_envs()
    if env_id == MOUNTAIN_CAR_ID:
        return MountainCarBatch(env_seeds, max_steps, mc_starts)
    if env_id == SELF_DRIVING_CAR_ID:
        from rdrkit.envs.car_batch import SelfDrivingCarBatch

        kwargs = {"start_velocity": None} if car_start_velocity == "random" else {}
        return SelfDrivingCarBatch(
            [int(s) for s in env_seeds], np.asarray(max_steps, dtype=np.int64), **kwargs
        )
    return ListBatchEnv(env_id, env_seeds, max_steps)
