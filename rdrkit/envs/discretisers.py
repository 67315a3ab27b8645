"""Tabular state indices for the environments, as the paper's Q-learning agents use them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rdrkit.envs.schemas import (
    CAR_VELOCITIES,
    MOUNTAIN_CAR_ID,
    SELF_DRIVING_CAR_ID,
    SENSOR_NAMES,
    schema_for,
)

__all__ = ["Discretiser", "discretiser"]


@dataclass(frozen=True)
class Discretiser:
    """Maps observations to state indices ``0 .. n_states - 1``, a whole batch at once.

    Number features are cut into ``bins`` equal-width bins over ``[low, high]`` (values
    outside fall into the end bins); a feature with a finite ``values`` set gets one bin per
    value (the nearest); a Boolean feature is one bit. The index is mixed-radix, the first
    feature most significant: for Mountain Car ``position_bin * 20 + velocity_bin``; for the
    car the eight sensor bits (``front`` the highest) then the velocity's rank (0 for 1 m/s,
    8 for 5 m/s): ``pattern * 9 + velocity_rank``.
    """

    env_id: str
    radices: tuple[int, ...]
    lows: tuple[float, ...]
    widths: tuple[float, ...]
    n_actions: int

    @property
    def n_states(self) -> int:
        return int(np.prod(self.radices))

    def index(self, obs: np.ndarray) -> np.ndarray | int:
        """State indices for a batch ``(n, obs_dim)`` (an int for a single observation)."""
        arr = np.asarray(obs, dtype=np.float64)
        single = arr.ndim == 1
        arr = np.atleast_2d(arr)
        radices = np.asarray(self.radices)
        bins = np.floor((arr - np.asarray(self.lows)) / np.asarray(self.widths))
        bins = np.clip(bins, 0, radices - 1).astype(np.int64)
        index = np.zeros(arr.shape[0], dtype=np.int64)
        for k, radix in enumerate(self.radices):
            index = index * radix + bins[:, k]
        return int(index[0]) if single else index


def discretiser(env_id: str, bins: int = 20) -> Discretiser:
    """The paper's discretisation of an environment (``bins`` per Mountain Car feature).

    Any other environment is cut as its schema's header says (``rdrkit.envs.tabular``).
    """
    schema = schema_for(env_id)
    if env_id not in (MOUNTAIN_CAR_ID, SELF_DRIVING_CAR_ID):
        from rdrkit.envs.tabular import schema_discretiser

        return schema_discretiser(schema)
    if env_id == MOUNTAIN_CAR_ID:
        lows = tuple(float(f.low) for f in schema.features)  # type: ignore[arg-type]
        widths = tuple((float(f.high) - float(f.low)) / bins for f in schema.features)  # type: ignore[arg-type]
        return Discretiser(env_id, (bins, bins), lows, widths, schema.n_actions)
    assert env_id == SELF_DRIVING_CAR_ID
    # a sensor bit is 0/1: bin floor((x + 0.5) / 1) ; a velocity v: floor((v - 0.75) / 0.5)
    n = len(SENSOR_NAMES)
    step = CAR_VELOCITIES[1] - CAR_VELOCITIES[0]
    return Discretiser(
        env_id,
        (2,) * n + (len(CAR_VELOCITIES),),
        (-0.5,) * n + (CAR_VELOCITIES[0] - step / 2,),
        (1.0,) * n + (step,),
        schema.n_actions,
    )
