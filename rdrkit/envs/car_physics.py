"""The self-driving car's motion and sensing, written once, as plain scalar Python.

``car_move`` is one step of the car (the action, then ``velocity * dt`` metres along the
heading); the pymunk env (``rdrkit.envs.self_driving_car``) calls it as it is, and the
vector env and the learning kernel call it compiled (``rdrkit.envs.compiled``).
``car_sense`` is the closed-form geometry of a map of axis-aligned rectangles: the car box
against a rectangle is a separating-axis test on four axes, a sensor disc against one is
the distance to the rectangle. The pymunk env keeps pymunk as its simulator for collisions
and sensors; the vector env and the kernel call ``car_sense`` compiled, and tests hold the
two equal over many thousands of poses and episodes (they could only part where a sensor or
the car touches an obstacle to within rounding, 1e-15 m).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from rdrkit.envs.schemas import CAR_VELOCITIES

__all__ = ["CarGeometry", "car_geometry", "car_move", "car_sense"]

#: The car's actions (``SelfDrivingCarEnv``'s action space).
ACCELERATE, DECELERATE, TURN_LEFT, TURN_RIGHT, DO_NOTHING = range(5)
#: The velocity's limits and its step per action (the schema's nine velocities, m/s).
V_MIN, V_MAX, V_STEP = CAR_VELOCITIES[0], CAR_VELOCITIES[-1], CAR_VELOCITIES[1] - CAR_VELOCITIES[0]


class CarGeometry(NamedTuple):
    """A map and a car as arrays (a named tuple, so compiled code reads it too).

    ``cos``/``sin`` per heading step; ``boxes`` (m, 4) the obstacles' ``x0, y0, x1, y1``;
    ``sensors`` (s, 3) each sensor's ``forward, left, radius**2``; ``car_size`` (2,)
    length and breadth; ``reach``: beyond it (along x or y, from the car's centre) an
    obstacle can neither be hit nor lit; ``dt`` the time step; ``collision_reward``.
    """

    cos: np.ndarray
    sin: np.ndarray
    boxes: np.ndarray
    sensors: np.ndarray
    car_size: np.ndarray
    reach: float
    dt: float
    collision_reward: float


def car_geometry(env: Any) -> CarGeometry:
    """The ``CarGeometry`` of a ``SelfDrivingCarEnv`` (its track, headings and constants)."""
    import math

    track = env.track
    corner = math.hypot(*track.car_size) / 2
    reach = max([math.hypot(q.forward, q.left) + q.radius for q in track.sensors] + [corner]) + 1.0
    return CarGeometry(
        np.array(env._cos, dtype=np.float64),
        np.array(env._sin, dtype=np.float64),
        np.array([(r.x0, r.y0, r.x1, r.y1) for r in track.obstacles], dtype=np.float64).reshape(-1, 4),
        np.array([(q.forward, q.left, q.radius**2) for q in track.sensors], dtype=np.float64),
        np.array(track.car_size, dtype=np.float64),
        float(reach),
        float(env.dt),
        float(env.collision_reward),
    )


def car_move(
    x: float, y: float, heading: int, velocity: float, action: int, dt: float, cos: Any, sin: Any
) -> tuple[float, float, int, float]:
    """(x, y, heading, velocity) after ``action``: the action, then the move along the heading."""
    if action == ACCELERATE:
        velocity = min(velocity + V_STEP, V_MAX)
    elif action == DECELERATE:
        velocity = max(velocity - V_STEP, V_MIN)
    elif action == TURN_LEFT:
        heading = (heading + 1) % len(cos)
    elif action == TURN_RIGHT:
        heading = (heading - 1) % len(cos)
    x = x + velocity * dt * cos[heading]
    y = y + velocity * dt * sin[heading]
    return x, y, heading, velocity


def car_sense(x: float, y: float, k: int, g: CarGeometry, lit: np.ndarray) -> bool:
    """Whether the car at ``(x, y)`` with heading step ``k`` overlaps an obstacle (touching
    counts); each sensor's reading into ``lit``."""
    cos, sin = g.cos[k], g.sin[k]
    length, breadth = g.car_size[0], g.car_size[1]
    ac, as_ = abs(cos), abs(sin)
    crashed = False
    for q in range(g.sensors.shape[0]):
        lit[q] = False
    for m in range(g.boxes.shape[0]):
        x0, y0, x1, y1 = g.boxes[m, 0], g.boxes[m, 1], g.boxes[m, 2], g.boxes[m, 3]
        if x0 - x > g.reach or x - x1 > g.reach or y0 - y > g.reach or y - y1 > g.reach:
            continue
        hx, hy = (x1 - x0) / 2, (y1 - y0) / 2
        dx, dy = (x0 + x1) / 2 - x, (y0 + y1) / 2 - y
        if (
            abs(dx) <= hx + (length / 2 * ac + breadth / 2 * as_)
            and abs(dy) <= hy + (length / 2 * as_ + breadth / 2 * ac)
            and abs(dx * cos + dy * sin) <= length / 2 + hx * ac + hy * as_
            and abs(dy * cos - dx * sin) <= breadth / 2 + hx * as_ + hy * ac
        ):
            crashed = True
        for q in range(g.sensors.shape[0]):
            if lit[q]:
                continue
            fwd, left, r2 = g.sensors[q, 0], g.sensors[q, 1], g.sensors[q, 2]
            px = x + fwd * cos - left * sin  # the sensor's centre, as the pymunk env places it
            py = y + fwd * sin + left * cos
            ox = max(max(x0 - px, px - x1), 0.0)
            oy = max(max(y0 - py, py - y1), 0.0)
            if ox * ox + oy * oy < r2:
                lit[q] = True
    return crashed
