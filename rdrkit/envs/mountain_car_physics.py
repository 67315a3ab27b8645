"""Mountain Car's physics as one NumPy function on arrays: the one kernel every batch steps.

Gymnasium's ``MountainCarEnv.step``, element-wise, with gymnasium's constants (read from
its own class) and its order of float64 operations, so a car stepped here equals one
stepped by gymnasium bit for bit. ``rdrkit.envs.MountainCarVectorEnv`` and the batch
engine's ``MountainCarBatch`` both call ``mountain_car_step``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["MountainCarPhysics", "mountain_car_physics", "mountain_car_step", "numpy_cos_is_libm"]

#: Gymnasium's start range for the position (velocity starts at 0).
GYMNASIUM_START = (-0.6, -0.4)


@dataclass(frozen=True)
class MountainCarPhysics:
    """Gymnasium's Mountain Car constants."""

    force: float
    gravity: float
    max_speed: float
    min_position: float
    max_position: float
    goal_position: float
    goal_velocity: float


@functools.cache
def mountain_car_physics(goal_velocity: float = 0.0) -> MountainCarPhysics:
    """The constants of gymnasium's ``MountainCarEnv(goal_velocity=...)``."""
    from gymnasium.envs.classic_control.mountain_car import MountainCarEnv

    env = MountainCarEnv(goal_velocity=goal_velocity)
    return MountainCarPhysics(
        env.force,
        env.gravity,
        env.max_speed,
        env.min_position,
        env.max_position,
        env.goal_position,
        env.goal_velocity,
    )


@functools.cache
def numpy_cos_is_libm() -> bool:
    """Whether ``np.cos`` gives the same float64 bits as ``math.cos`` (gymnasium's) here.

    NumPy may use its own SIMD cosine on some CPUs (AVX-512 builds), whose last bit can
    differ; exactness matters more than speed, so the kernel falls back to ``math.cos``.
    """
    xs = np.linspace(-3.6, 1.8, 20001)  # 3 * position over the whole track
    return bool(np.array_equal(np.cos(xs), np.fromiter(map(math.cos, xs), float, xs.size)))


def _cos(x: np.ndarray) -> np.ndarray:
    if numpy_cos_is_libm():
        return np.cos(x)
    return np.fromiter(map(math.cos, x), float, x.size)


def mountain_car_step(
    p: MountainCarPhysics, position: np.ndarray, velocity: np.ndarray, actions: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(position, velocity, terminated) after each car's action (0 left, 1 none, 2 right).

    New arrays; the inputs are not changed.
    """
    velocity = velocity + ((actions - 1) * p.force + _cos(3 * position) * (-p.gravity))
    # np.clip's result, without its per-call overhead
    velocity = np.minimum(np.maximum(velocity, -p.max_speed), p.max_speed)
    position = np.minimum(np.maximum(position + velocity, p.min_position), p.max_position)
    velocity[(position == p.min_position) & (velocity < 0)] = 0.0
    terminated = (position >= p.goal_position) & (velocity >= p.goal_velocity)
    return position, velocity, terminated
