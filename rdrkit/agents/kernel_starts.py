"""The self-driving car's starts for the kernel: a pool per run, drawn in order from the env's
own generator and taken by index.

A run's k-th start is the k-th its env's generator gives (position, then velocity; the
heading by the env's own rule), whether it begins an episode or, with ``car_collision =
"resets"``, restarts the car after a collision within one: the ``Trainer``'s env draws each
of them the same way, in the same order (``SelfDrivingCarEnv._restart``), when the run gets
there. Only the run knows when its collisions come, so the kernel takes its starts from a
ring (``World.starts[i, k % size]``, ``World.taken``/``World.drawn`` counting) and, when a
"resets" run has fewer than two left (a step takes at most two: a restart, then the next
episode's start), returns ``STARTS_USED``; ``refill`` draws the next ones and the run goes on.
An "ends" run takes exactly one start per episode, all drawn before it runs, as before.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from rdrkit.envs.compiled import start_headings
from rdrkit.envs.self_driving_car import SelfDrivingCarEnv

__all__ = ["RESTARTS_AHEAD", "CarStarts"]

#: How many starts beyond one per episode a "resets" run's pool holds (its first draw and
#: every refill fill it up): a run crashes ~10 times in a 3000-step episode early on, so a
#: pool lasts tens of episodes and the kernel seldom returns to Python for more.
RESTARTS_AHEAD = 512


class CarStarts:
    """Each run's generator (seeded as ``env.reset(seed=...)`` seeds the env's) and pool."""

    def __init__(
        self, env: SelfDrivingCarEnv, env_seeds: Sequence[int], episodes: np.ndarray, resets: np.ndarray
    ) -> None:
        from gymnasium.utils import seeding

        self.env = env
        self.rngs = [seeding.np_random(int(s))[0] for s in env_seeds]
        self.resets = np.asarray(resets, dtype=np.bool_)
        # a step may take two starts, so a "resets" pool holds at least two beyond the episodes
        self.size = int(episodes.max()) + (max(RESTARTS_AHEAD, 2) if self.resets.any() else 0)
        self.starts = np.zeros((len(self.rngs), self.size, 4))
        self.drawn = np.zeros(len(self.rngs), dtype=np.int64)
        self.refills = 0  # how often a pool ran out (for tests)
        for i in range(len(self.rngs)):
            self._draw(i, self.size if self.resets[i] else int(episodes[i]))

    def refill(self, i: int, taken: np.ndarray) -> None:
        """Run ``i`` has used its pool (``STARTS_USED``; ``taken``: the ``World``'s count):
        fill it up again, after the starts it has not taken yet. ``starts`` and ``drawn`` are
        the ``World``'s own arrays, which the kernel reads."""
        self._draw(i, self.size - int(self.drawn[i] - taken[i]))
        self.refills += 1

    def _draw(self, i: int, count: int) -> None:
        """Run ``i``'s next ``count`` starts, into the slots after those drawn before."""
        env, rng = self.env, self.rngs[i]
        slots = (int(self.drawn[i]) + np.arange(count)) % self.size
        points = np.zeros((count, 3))
        for k in range(count):  # the order the env draws in: position, then velocity
            points[k, 0], points[k, 1] = env.draw_position(rng)
            points[k, 2] = env.draw_velocity(rng)
        bounds, limit = env.track._bounds, math.hypot(*env.size)  # the env's start rule, compiled
        headings = start_headings(
            points[:, 0].copy(), points[:, 1].copy(), env._cos_array, env._sin_array, bounds, limit
        )
        self.starts[i, slots, 0], self.starts[i, slots, 1] = points[:, 0], points[:, 1]
        self.starts[i, slots, 2], self.starts[i, slots, 3] = headings, points[:, 2]
        self.drawn[i] += count
