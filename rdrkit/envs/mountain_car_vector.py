"""A batch of Mountain Cars that equals gymnasium's ``MountainCar-v0`` step for step.

Each car is stepped by the one Mountain Car step (``rdrkit.envs.mountain_car_physics``),
compiled, in one loop over the cars (``rdrkit.envs.compiled.mountain_car_step_all``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.envs.classic_control import utils
from gymnasium.envs.classic_control.mountain_car import MountainCarEnv as _GymMountainCarEnv
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from rdrkit.envs.compiled import mountain_car_step_all
from rdrkit.envs.mountain_car_physics import GYMNASIUM_START, mountain_car_physics
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID, EnvSchema, schema_for
from rdrkit.envs.vector_seeding import reset_mask, seed_generators
from rdrkit.errors import RdrValueError

__all__ = ["MountainCarVectorEnv"]

_START = GYMNASIUM_START


class MountainCarVectorEnv(VectorEnv):
    """``num_envs`` Mountain Cars stepped at once: what ``gymnasium.make_vec`` builds.

    What equals ``SyncVectorEnv`` over ``gymnasium.make("MountainCar-v0",
    max_episode_steps=...)``, bit for bit (a test steps both with the same random actions):

    * observations (float32), rewards (float64, -1 and 0 on a reset step), terminations
      and truncations, for any actions: the float64 update, clipping, the left-wall rule
      and the goal test are gymnasium's, in gymnasium's order of operations, with the
      constants read from gymnasium's own ``MountainCarEnv``;
    * the time limit (``max_episode_steps``, 1000 by default, counted per car) and
      gymnasium's default autoreset mode, next-step: the step after a car terminates or is
      truncated resets it, ignores its action, and reports reward 0 and no termination;
    * seeding: ``reset(seed=s)`` seeds car ``i`` with ``s + i`` (or ``seed[i]`` for a list),
      each car keeps its own generator, and a car's start is drawn from it exactly as
      gymnasium draws it; ``options={"low", "high"}`` and ``options={"reset_mask"}`` work
      as in gymnasium's ``SyncVectorEnv``.

    What differs: ``infos`` is always ``{}`` (gymnasium's are empty too), there is no
    rendering, and only the next-step autoreset mode exists.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}
    schema: EnvSchema = schema_for(MOUNTAIN_CAR_ID)

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int = 1000,
        render_mode: str | None = None,
        goal_velocity: float = 0,
    ) -> None:
        if render_mode is not None:
            raise RdrValueError(f"the Mountain Car batch cannot render (got {render_mode!r})")
        if num_envs < 1:
            raise RdrValueError(f"num_envs must be at least 1, got {num_envs}")
        self.physics = _GymMountainCarEnv(goal_velocity=goal_velocity)  # the spaces
        self.kernel = mountain_car_physics(float(goal_velocity))
        self.num_envs = num_envs
        self.max_episode_steps = max_episode_steps
        self.render_mode = None
        self.single_action_space = spaces.Discrete(3)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.single_observation_space = self.physics.observation_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.position = np.zeros(num_envs)
        self.velocity = np.zeros(num_envs)
        self.steps = np.zeros(num_envs, dtype=np.int64)
        self.prev_done = np.zeros(num_envs, dtype=np.bool_)
        self._rngs: list[np.random.Generator] | None = None

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        options = dict(options or {})
        mask = reset_mask(options, self.num_envs)
        options.pop("reset_mask", None)
        bounds = utils.maybe_parse_reset_bounds(options, *_START)
        self._rngs = seed_generators(self._rngs, seed, mask)
        self._np_random = self._rngs[0]
        self._restart(mask, bounds)
        self.prev_done[mask] = False
        return self._observe(), {}

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        if self._rngs is None:
            raise RdrValueError("call reset() before step()")
        actions = np.asarray(actions)
        if actions.shape != (self.num_envs,) or actions.dtype.kind not in "iu":
            raise RdrValueError(
                f"expected {self.num_envs} integer actions, got shape {actions.shape} of {actions.dtype}"
            )
        if actions.min() < 0 or actions.max() > 2:
            raise RdrValueError(f"actions must be 0, 1 or 2, got {actions}")
        terminated = np.zeros(self.num_envs, dtype=np.bool_)
        mountain_car_step_all(self.kernel, self.position, self.velocity, actions.astype(np.int64), terminated)
        self.steps += 1
        truncated = self.steps >= self.max_episode_steps
        reward = np.full(self.num_envs, -1.0)

        done = self.prev_done
        if done.any():
            self._restart(done, _START)  # gymnasium autoresets without options
            reward[done] = 0.0
            terminated[done] = False
            truncated[done] = False
        self.prev_done = terminated | truncated
        return self._observe(), reward, terminated, truncated, {}

    def _restart(self, mask: np.ndarray, bounds: tuple[float, float]) -> None:
        """Put the cars in ``mask`` at a start in ``bounds``, each drawn from its own generator."""
        assert self._rngs is not None
        low, high = bounds
        for i in np.flatnonzero(mask):
            self.position[i] = self._rngs[i].uniform(low=low, high=high)
        self.velocity[mask] = 0.0
        self.steps[mask] = 0

    def _observe(self) -> np.ndarray:
        return np.stack((self.position, self.velocity), axis=1).astype(np.float32)
