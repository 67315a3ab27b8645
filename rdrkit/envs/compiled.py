"""The environments' one-step functions compiled by numba, and the vector envs' loops over them.

Nothing here is a second definition: ``mountain_car_move``, ``car_move``, ``car_sense`` and
``state_index`` are the plain-Python functions of ``rdrkit.envs.mountain_car_physics``,
``rdrkit.envs.car_physics`` and ``rdrkit.envs.discretisers``, compiled as they are (numba
gives the same float64 operations, and ``math.cos`` is libm's in both), for the vector envs
and the learning kernel (``rdrkit.agents.kernel``). Compilation is cached beside the
modules (``cache=True``), so only the first process compiles; ``rdrkit._jit.compiled`` says how.
"""

from __future__ import annotations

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
