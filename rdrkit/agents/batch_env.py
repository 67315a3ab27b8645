"""Environments for the batch engine: every run's env stepped at once, reset one run at a time.

Both adapters seed run ``i``'s env with ``env_seeds[i]`` on its first reset and then let it
draw from its own generator, as ``Trainer`` does with its one env, so the episodes' starts
are the same. Mountain Car uses rdrkit's NumPy vector env (``gymnasium.make_vec``), reset
explicitly with a mask rather than by its next-step autoreset (which spends a step on the
reset, where the reference loop spends none). Any other env is a list of gymnasium envs.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rdrkit.envs import register_envs

__all__ = ["BatchEnv", "make_batch_env"]


class BatchEnv:
    """A list of gymnasium envs, one per run, behind the batch interface."""

    def __init__(self, env_id: str, env_seeds: Sequence[int], max_steps: int) -> None:
        import gymnasium

        self._envs = [gymnasium.make(env_id, max_episode_steps=max_steps) for _ in env_seeds]
        self._seeds = list(env_seeds)

    def reset(self) -> np.ndarray:
        """The first observation of every run (each env seeded with its run's seed)."""
        return np.stack([env.reset(seed=s)[0] for env, s in zip(self._envs, self._seeds)])

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(observations, rewards, terminated, truncated) after each run's action."""
        out = [env.step(int(a))[:4] for env, a in zip(self._envs, actions)]
        obs, reward, terminated, truncated = zip(*out)
        return np.stack(obs), np.array(reward, dtype=np.float64), np.array(terminated), np.array(truncated)

    def reset_done(self, obs: np.ndarray, done: np.ndarray) -> np.ndarray:
        """``obs`` with the runs in ``done`` restarted."""
        obs = obs.copy()
        for i in np.flatnonzero(done):
            obs[i] = self._envs[i].reset()[0]
        return obs

    def close(self) -> None:
        for env in self._envs:
            env.close()


class VectorBatchEnv(BatchEnv):
    """A gymnasium vector env (rdrkit's Mountain Car batch) behind the batch interface."""

    def __init__(self, env_id: str, env_seeds: Sequence[int], max_steps: int) -> None:
        import gymnasium

        self._vec = gymnasium.make_vec(env_id, num_envs=len(env_seeds), max_episode_steps=max_steps)
        self._seeds = [int(s) for s in env_seeds]

    def reset(self) -> np.ndarray:
        return self._vec.reset(seed=self._seeds)[0]

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        obs, reward, terminated, truncated, _ = self._vec.step(actions)
        return obs, reward, terminated, truncated

    def reset_done(self, obs: np.ndarray, done: np.ndarray) -> np.ndarray:
        return self._vec.reset(options={"reset_mask": done})[0]

    def close(self) -> None:
        self._vec.close()


def make_batch_env(env_id: str, env_seeds: Sequence[int], max_steps: int) -> BatchEnv:
    """The fastest batch of ``env_id`` available: its vector env if it has one, else a list."""
    register_envs()
    import gymnasium

    if gymnasium.spec(env_id).vector_entry_point is not None:
        return VectorBatchEnv(env_id, env_seeds, max_steps)
    return BatchEnv(env_id, env_seeds, max_steps)
