"""Tabular state indices for the environments, as the paper's Q-learning agents use them."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from rdrkit.envs.schemas import (
    CAR_VELOCITIES,
    MOUNTAIN_CAR_ID,
    SELF_DRIVING_CAR_ID,
    SENSOR_NAMES,
    schema_for,
)

__all__ = ["Discretiser", "discretiser", "state_index"]


def state_index(values: Any, lows: Any, widths: Any, top: Any, places: Any) -> int:
    """The state of one observation (float64 values): each feature's bin (float64 subtract,
    divide and floor, clipped to ``0 .. top``) times its place value, summed.

    The one observation-to-state step: ``Discretiser.index`` calls it, and the learning
    kernel calls it compiled (``rdrkit.envs.compiled``).
    """
    s = 0
    for k in range(len(lows)):
        b = math.floor((values[k] - lows[k]) / widths[k])
        s += min(max(b, 0), top[k]) * places[k]
    return s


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

    @cached_property
    def _arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(lows, widths, top bins, place values) as arrays, made once."""
        places = np.cumprod((self.radices[1:] + (1,))[::-1])[::-1].astype(np.int64)
        return (
            np.array(self.lows, dtype=np.float64),
            np.array(self.widths, dtype=np.float64),
            np.array(self.radices, dtype=np.int64) - 1,
            places,
        )

    @cached_property
    def _lists(self) -> tuple[list[float], list[float], list[int], list[int]]:
        """``_arrays`` as lists: one observation's index reads them element by element."""
        lows, widths, top, places = self._arrays
        return lows.tolist(), widths.tolist(), top.tolist(), places.tolist()

    def index(self, obs: np.ndarray) -> np.ndarray | int:
        """The state of one observation (an int), or of each row of a batch ``(n, obs_dim)``
        (an int64 array): ``state_index`` of its float64 values."""
        arr = np.asarray(obs, dtype=np.float64)
        lows, widths, top, places = self._lists
        if arr.ndim == 1:
            return state_index(arr.tolist(), lows, widths, top, places)
        return np.array([state_index(row, lows, widths, top, places) for row in arr.tolist()], dtype=np.int64)


def discretiser(env_id: str, bins: int = 20, *, offset: bool = False) -> Discretiser:
    """The paper's discretisation of an environment (``bins`` per Mountain Car feature).

    ``offset``: Mountain Car's bins start half a bin below each feature's low end (the
    ``bins`` knob's "offset"), so velocity 0 lies inside a bin instead of on an edge; the
    values beyond the high end fall into the last bin.

    Any other environment is cut as its schema's header says (``rdrkit.envs.tabular``).
    """
    schema = schema_for(env_id)
    if env_id not in (MOUNTAIN_CAR_ID, SELF_DRIVING_CAR_ID):
        from rdrkit.envs.tabular import schema_discretiser

        return schema_discretiser(schema)
    if env_id == MOUNTAIN_CAR_ID:
        widths = tuple((float(f.high) - float(f.low)) / bins for f in schema.features)  # type: ignore[arg-type]  # Mountain Car's features are ranged numbers
        shift = 0.5 if offset else 0.0
        lows = tuple(float(f.low) - shift * w for f, w in zip(schema.features, widths, strict=True))  # type: ignore[arg-type]  # Mountain Car's features are ranged numbers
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
