"""The paper's two environments on gymnasium, their feature schemas and discretisers.

``rdrkit/MountainCar-v0`` is gymnasium's Mountain Car with the paper's 1000-step cap and a
NumPy batch (``gymnasium.make_vec``); ``rdrkit/SelfDrivingCar-v0`` is the paper's pymunk car.
Importing this package is cheap: numpy, gymnasium and pymunk load only when an environment,
a discretiser or ``register_envs`` is used (``rdrkit.envs.schemas`` is pure Python).
"""

from __future__ import annotations

from rdrkit._lazy import lazy_exports
from rdrkit.envs.schemas import (
    ENV_IDS,
    MOUNTAIN_CAR_ID,
    SELF_DRIVING_CAR_ID,
    STEP_CAPS,
    EnvSchema,
    schema_for,
)

__all__ = [
    "ENV_IDS",
    "EnvSchema",
    "schema_for",
    "register_envs",
    "discretiser",
    "Discretiser",
    "MountainCarEnv",
    "MountainCarVectorEnv",
    "SelfDrivingCarEnv",
    "SelfDrivingCarBatch",
    "SelfDrivingCarVectorEnv",
]


_LAZY = {
    "discretiser": "rdrkit.envs.discretisers",
    "Discretiser": "rdrkit.envs.discretisers",
    "MountainCarEnv": "rdrkit.envs.mountain_car",
    "MountainCarVectorEnv": "rdrkit.envs.mountain_car_vector",
    "SelfDrivingCarEnv": "rdrkit.envs.self_driving_car",
    "SelfDrivingCarBatch": "rdrkit.envs.car_batch",
    "SelfDrivingCarVectorEnv": "rdrkit.envs.car_vector",
}


__getattr__, __dir__ = lazy_exports("rdrkit.envs", globals(), _LAZY)


def register_envs() -> None:
    """Register rdrkit's environments with gymnasium (idempotent: a second call does nothing).

    gymnasium 1.x has no entry-point plugins, so ``rdrkit/__init__.py`` calls this the moment
    gymnasium is imported.
    """
    import gymnasium

    for env_id, module, cls, vector_module, vector_cls, cap in _REGISTRATIONS:
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id,
                entry_point=f"rdrkit.envs.{module}:{cls}",
                vector_entry_point=f"rdrkit.envs.{vector_module}:{vector_cls}",
                max_episode_steps=cap,
            )
    _register_aliases(gymnasium)


def _register_aliases(gymnasium) -> None:
    """Ids gymnasium dropped but the catalogue keeps: Taxi-v3 as Taxi-v4 (same defaults)."""
    from rdrkit.envs.catalogue import TAXI_ALIASES

    for old, new in TAXI_ALIASES.items():
        if old not in gymnasium.registry and new in gymnasium.registry:
            spec = gymnasium.registry[new]
            gymnasium.register(
                id=old,
                entry_point=spec.entry_point,
                max_episode_steps=spec.max_episode_steps,
                reward_threshold=spec.reward_threshold,
                kwargs=dict(spec.kwargs),
            )


# id, env module and class, vector env module and class, step cap
_REGISTRATIONS = (
    (
        MOUNTAIN_CAR_ID,
        "mountain_car",
        "MountainCarEnv",
        "mountain_car_vector",
        "MountainCarVectorEnv",
        STEP_CAPS[MOUNTAIN_CAR_ID],
    ),
    (
        SELF_DRIVING_CAR_ID,
        "self_driving_car",
        "SelfDrivingCarEnv",
        "car_vector",
        "SelfDrivingCarVectorEnv",
        STEP_CAPS[SELF_DRIVING_CAR_ID],
    ),
)
