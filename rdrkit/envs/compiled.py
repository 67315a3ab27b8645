"""The environments' one-step functions compiled by numba, and the vector envs' loops over them.

Nothing here is a second definition: ``mountain_car_move``, ``car_move``, ``car_sense`` and
``state_index`` are the plain-Python functions of ``rdrkit.envs.mountain_car_physics``,
``rdrkit.envs.car_physics`` and ``rdrkit.envs.discretisers``, compiled as they are (numba
gives the same float64 operations, and ``math.cos`` is libm's in both), for the vector envs
and the learning kernel (``rdrkit.agents.kernel``). Compilation is cached beside the
modules (``cache=True``), so only the first process compiles; ``rdrkit._jit.compiled`` says how.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from rdrkit._jit import compiled
from rdrkit.envs.car_physics import CarGeometry, car_move, car_sense
from rdrkit.envs.discretisers import state_index
from rdrkit.envs.mountain_car_physics import MountainCarPhysics, mountain_car_move

__all__ = [
    "car_move_c",
    "car_sense_c",
    "car_sense_all",
    "car_step_all",
    "mountain_car_move_c",
    "mountain_car_step_all",
    "start_headings",
    "state_index_c",
]


mountain_car_move_c = compiled(mountain_car_move)
car_move_c = compiled(car_move)
car_sense_c = compiled(car_sense)
state_index_c = compiled(state_index)


@compiled
def mountain_car_step_all(p: MountainCarPhysics, position, velocity, actions, terminated) -> None:
    """Every car's ``mountain_car_move``, in place (``terminated`` is written)."""
    for i in range(position.shape[0]):
        position[i], velocity[i], terminated[i] = mountain_car_move_c(p, position[i], velocity[i], actions[i])


@compiled
def car_step_all(g: CarGeometry, x, y, heading, velocity, actions, moving) -> None:
    """Every moving car's ``car_move``, in place."""
    for i in range(x.shape[0]):
        if moving[i]:
            x[i], y[i], heading[i], velocity[i] = car_move_c(
                x[i], y[i], heading[i], velocity[i], actions[i], g.dt, g.cos, g.sin
            )


@compiled
def car_sense_all(g: CarGeometry, x, y, heading, mask, crashed, lit) -> None:
    """``car_sense`` of the cars in ``mask``, into ``crashed`` and ``lit`` (rows per car)."""
    for i in range(x.shape[0]):
        if mask[i]:
            crashed[i] = car_sense_c(x[i], y[i], heading[i], g, lit[i])


# The car's start heading: ``SelfDrivingCarEnv.start_headings`` (the longest free ray, by
# ``Track.free_distances``' slab test), compiled for the kernel's setup, which draws every
# episode's start ahead; NumPy's operations there divide by zero and propagate NaN, so this
# one cannot be plain Python. Tests hold the kernel's car runs equal to the Trainer's.


@nb.njit(cache=True)
def _nan_max(a: float, b: float) -> float:
    """``np.maximum`` of two floats (a NaN wins)."""
    if a != a or b != b:
        return np.nan
    return a if a >= b else b


@nb.njit(cache=True)
def _nan_min(a: float, b: float) -> float:
    """``np.minimum`` of two floats (a NaN wins)."""
    if a != a or b != b:
        return np.nan
    return a if a <= b else b


@nb.njit(cache=True, error_model="numpy")  # x / 0.0 is +-inf or NaN, as in NumPy
def start_headings(xs, ys, cos_t, sin_t, bounds, limit):
    """``SelfDrivingCarEnv.start_headings``: for each point, the ray that runs furthest (ties:
    the first), by ``Track.free_distances``' slab test with its float64 operations."""
    out = np.zeros(xs.shape[0], dtype=np.int64)
    for n in range(xs.shape[0]):
        ox, oy = xs[n], ys[n]
        best = -1.0
        for r in range(cos_t.shape[0]):
            c, s = cos_t[r], sin_t[r]
            d = np.inf
            for m in range(bounds.shape[0]):
                tx0, tx1 = (bounds[m, 0] - ox) / c, (bounds[m, 2] - ox) / c
                ty0, ty1 = (bounds[m, 1] - oy) / s, (bounds[m, 3] - oy) / s
                near = _nan_max(_nan_min(tx0, tx1), _nan_min(ty0, ty1))
                far = _nan_min(_nan_max(tx0, tx1), _nan_max(ty0, ty1))
                if near <= far and far >= 0:
                    d = min(d, _nan_max(near, 0.0))
            d = min(d, limit)
            if d > best:
                best, out[n] = d, r
    return out
