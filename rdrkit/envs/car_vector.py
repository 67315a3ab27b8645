"""The car batch as a gymnasium ``VectorEnv``: what ``gymnasium.make_vec`` builds for the car."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from rdrkit.envs.car_batch import SelfDrivingCarBatch
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID, EnvSchema, schema_for
from rdrkit.envs.vector_seeding import reset_mask, seed_generators
from rdrkit.errors import RdrValueError

__all__ = ["SelfDrivingCarVectorEnv"]


class SelfDrivingCarVectorEnv(VectorEnv):
    """``num_envs`` self-driving cars in NumPy, equal to ``SyncVectorEnv`` over the pymunk env.

    Seeding as ``SyncVectorEnv``: ``reset(seed=s)`` seeds car ``i`` with ``s + i`` (or
    ``seed[i]``), each car keeps its own generator. Gymnasium's default next-step autoreset:
    the step after a car terminates or is truncated (``max_episode_steps``, 3000 by
    default) restarts it, ignores its action and reports reward 0 and no termination.
    ``options={"reset_mask": ...}`` restarts only some cars. Keyword arguments are
    ``SelfDrivingCarEnv``'s. ``batch`` is the underlying ``SelfDrivingCarBatch``. There is
    no rendering.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}
    schema: EnvSchema = schema_for(SELF_DRIVING_CAR_ID)

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int = 3000,
        render_mode: str | None = None,
        **env_kwargs: Any,
    ) -> None:
        if render_mode is not None:
            raise RdrValueError(f"the car batch cannot render (got {render_mode!r})")
        if num_envs < 1:
            raise RdrValueError(f"num_envs must be at least 1, got {num_envs}")
        self.batch = SelfDrivingCarBatch([None] * num_envs, max_episode_steps, **env_kwargs)
        self.num_envs = num_envs
        self.render_mode = None
        self.single_action_space = self.batch.spec_env.action_space
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.single_observation_space = self.batch.spec_env.observation_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.prev_done = np.zeros(num_envs, dtype=np.bool_)

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        batch = self.batch
        mask = reset_mask(options, self.num_envs)
        batch.rngs = seed_generators(batch.rngs, seed, mask)
        self._np_random = batch.rngs[0]
        self.prev_done[mask] = False
        return batch.reset_done(None, mask), {}

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        batch, done = self.batch, self.prev_done
        obs, reward, terminated, truncated = batch.step(actions, active=~done)
        if done.any():
            obs = batch.reset_done(obs, done)
            reward[done] = 0.0
            terminated[done] = False
            truncated[done] = False
        self.prev_done = terminated | truncated
        return obs, reward.astype(np.float64), terminated, truncated, {}
