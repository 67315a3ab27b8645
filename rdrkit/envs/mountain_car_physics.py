"""Mountain Car's physics, written once: one car's step, as plain scalar Python.

Gymnasium's ``MountainCarEnv.step`` with gymnasium's constants (read from its own class)
and its order of float64 operations, so a car stepped here equals one stepped by gymnasium
bit for bit. rdrkit's gymnasium env (``rdrkit.envs.mountain_car``) calls
``mountain_car_move`` as it is; the vector env and the learning kernel call the same
function compiled by numba (``rdrkit.envs.compiled``), which gives the same floats
(``math.cos`` is libm's cosine in both).
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

__all__ = ["GYMNASIUM_START", "MountainCarPhysics", "mountain_car_move", "mountain_car_physics"]

#: Gymnasium's start range for the position (velocity starts at 0).
GYMNASIUM_START = (-0.6, -0.4)


class MountainCarPhysics(NamedTuple):
    """Gymnasium's Mountain Car constants (a named tuple, so compiled code reads it too)."""

    force: float
    gravity: float
    max_speed: float
    min_position: float
    max_position: float
    goal_position: float
    goal_velocity: float


@functools.cache
def mountain_car_physics(
    goal_velocity: float = 0.0, goal_position: float | None = None
) -> MountainCarPhysics:
    """The constants of gymnasium's ``MountainCarEnv(goal_velocity=...)``; ``goal_position``
    replaces gymnasium's 0.5 (the paper's "x = 0.6" is the track's end, ``max_position``)."""
    from gymnasium.envs.classic_control.mountain_car import MountainCarEnv

    env = MountainCarEnv(goal_velocity=goal_velocity)
    if goal_position is not None:
        env.goal_position = goal_position
    return MountainCarPhysics(
        float(env.force),
        float(env.gravity),
        float(env.max_speed),
        float(env.min_position),
        float(env.max_position),
        float(env.goal_position),
        float(env.goal_velocity),
    )


def mountain_car_move(
    p: MountainCarPhysics, position: float, velocity: float, action: int
) -> tuple[float, float, bool]:
    """(position, velocity, terminated) after one action (0 left, 1 none, 2 right)."""
    velocity = velocity + ((action - 1) * p.force + math.cos(3 * position) * (-p.gravity))
    velocity = min(max(velocity, -p.max_speed), p.max_speed)
    position = min(max(position + velocity, p.min_position), p.max_position)
    if position == p.min_position and velocity < 0:
        velocity = 0.0
    return position, velocity, position >= p.goal_position and velocity >= p.goal_velocity
