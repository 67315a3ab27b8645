"""Many self-driving cars stepped at once, equal to the pymunk env car for car.

The moves and the geometry are the car's one definition (``rdrkit.envs.car_physics``:
``car_move``, and ``car_sense``, closed-form because every obstacle is an axis-aligned
rectangle), compiled, in one loop over the cars (``rdrkit.envs.compiled``); the starts are
drawn by the pymunk env's own ``draw_position``/``draw_velocity``, so a car here
and a ``SelfDrivingCarEnv`` given the same seed and actions see the same observations,
rewards and flags (a test holds them equal over many thousands of steps). They could only
part where a sensor or the car touches an obstacle to within rounding (1e-15 m).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium.utils import seeding

from rdrkit.envs.car_physics import car_geometry
from rdrkit.envs.compiled import car_sense_all, car_step_all
from rdrkit.envs.schemas import CAR_VELOCITIES
from rdrkit.envs.self_driving_car import SelfDrivingCarEnv
from rdrkit.errors import RdrValueError

__all__ = ["SelfDrivingCarBatch"]


class SelfDrivingCarBatch:
    """``n`` cars as arrays: ``reset``, ``step``, ``reset_done``, ``compact`` (drop finished runs).

    ``env_seeds[i]`` seeds car ``i``'s generator on the first ``reset`` (as
    ``SelfDrivingCarEnv.reset(seed=...)`` does); ``max_steps`` is each car's step cap
    (truncation). Keyword arguments are ``SelfDrivingCarEnv``'s (map, sensors, dt, ...).
    Steps do not reset finished cars: call ``reset_done``.
    """

    def __init__(
        self,
        env_seeds: Sequence[int | None],
        max_steps: Sequence[int] | np.ndarray | int = 3000,
        **env_kwargs: Any,
    ) -> None:
        self.spec_env = SelfDrivingCarEnv(**env_kwargs)  # the parameters and the start rule
        env = self.spec_env
        n = len(env_seeds)
        self.seeds = list(env_seeds)
        self.rngs: list[np.random.Generator] | None = None
        caps = np.full(n, max_steps) if np.isscalar(max_steps) else np.asarray(max_steps)
        self.max_steps = caps.astype(np.int64)
        self.x, self.y = np.zeros(n), np.zeros(n)
        self.heading = np.zeros(n, dtype=np.int64)
        self.velocity = np.full(n, CAR_VELOCITIES[0])
        self.steps = np.zeros(n, dtype=np.int64)
        self.crashed = np.zeros(n, dtype=np.bool_)
        self.lit = np.zeros((n, len(env.track.sensors)), dtype=np.bool_)
        self.geometry = car_geometry(env)

    @property
    def n(self) -> int:
        return self.x.size

    def reset(self) -> np.ndarray:
        """Restart every car (seeding the generators on the first call); the observations."""
        if self.rngs is None:
            self.rngs = [seeding.np_random(s)[0] for s in self.seeds]
        self._restart(np.ones(self.n, dtype=np.bool_))
        return self.observe()

    def reset_done(self, obs: np.ndarray | None, done: np.ndarray) -> np.ndarray:
        """Restart the cars in ``done``; every car's observation."""
        self._restart(np.asarray(done, dtype=np.bool_))
        return self.observe()

    def step(
        self, actions: Any, active: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(observations, rewards, terminated, truncated) after each car's action.

        Cars outside ``active`` (all by default) stand still: their action is ignored.
        """
        a = np.asarray(actions)
        if a.shape != (self.n,) or (a.size and (a.min() < 0 or a.max() > 4)):
            raise RdrValueError(f"expected {self.n} actions in 0..4, got {a!r}")
        env = self.spec_env
        moving = np.ones(self.n, dtype=np.bool_) if active is None else np.asarray(active, dtype=np.bool_)
        car_step_all(self.geometry, self.x, self.y, self.heading, self.velocity, a.astype(np.int64), moving)
        self.steps += moving
        self._sense(moving)
        crashed = self.crashed & moving
        reward = np.where(crashed, env.collision_reward, self.velocity)
        terminated = crashed if env.terminate_on_collision else np.zeros(self.n, dtype=np.bool_)
        if not env.terminate_on_collision and crashed.any():
            steps = self.steps.copy()
            self._restart(crashed)  # the paper's rule: a crash restarts the car, the episode goes on
            self.steps = steps
        return self.observe(), reward, terminated, self.steps >= self.max_steps

    def compact(self, keep: np.ndarray) -> None:
        """Keep only the cars in ``keep`` (a Boolean mask)."""
        keep = np.asarray(keep, dtype=np.bool_)
        if self.rngs is not None:
            self.rngs = [g for g, k in zip(self.rngs, keep, strict=False) if k]
        self.seeds = [s for s, k in zip(self.seeds, keep, strict=False) if k]
        for name in ("x", "y", "heading", "velocity", "steps", "crashed", "lit", "max_steps"):
            setattr(self, name, getattr(self, name)[keep])

    def close(self) -> None:
        pass

    def observe(self) -> np.ndarray:
        obs = np.empty((self.n, self.lit.shape[1] + 1), dtype=np.float32)
        obs[:, :-1] = self.lit
        obs[:, -1] = self.velocity
        return obs

    def _restart(self, mask: np.ndarray) -> None:
        if self.rngs is None:
            raise RdrValueError("call reset() before step()")
        env, index = self.spec_env, np.flatnonzero(mask)
        # per car, in the order the pymunk env draws: position, (heading: no draw), velocity
        for i in index:
            self.x[i], self.y[i] = env.draw_position(self.rngs[i])
        self.heading[index] = env.start_headings(self.x[index], self.y[index])
        for i in index:
            self.velocity[i] = env.draw_velocity(self.rngs[i])
        self.steps[mask] = 0
        self._sense(mask)
        self.crashed[mask] = False

    def _sense(self, mask: np.ndarray) -> None:
        """Collision and sensors of the cars in ``mask`` at their current poses."""
        mask = np.asarray(mask, dtype=np.bool_)
        car_sense_all(self.geometry, self.x, self.y, self.heading, mask, self.crashed, self.lit)
