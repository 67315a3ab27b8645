"""Seeding and partial resets for rdrkit's vector envs, as gymnasium's ``SyncVectorEnv`` does them."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.utils import seeding

from rdrkit.errors import RdrValueError

__all__ = ["reset_mask", "seed_generators"]


def reset_mask(options: dict[str, Any] | None, n: int) -> np.ndarray:
    """Which of ``n`` envs a ``reset`` restarts: ``options["reset_mask"]``, else all."""
    mask = (options or {}).get("reset_mask")
    if mask is None:
        return np.ones(n, dtype=np.bool_)
    mask = np.asarray(mask, dtype=np.bool_)
    if mask.shape != (n,):
        raise RdrValueError(f"reset_mask must have shape ({n},), got {mask.shape}")
    return mask


def seed_generators(
    rngs: list[np.random.Generator] | None,
    seed: int | list[int | None] | None,
    mask: np.ndarray,
) -> list[np.random.Generator]:
    """Each env's generator after ``reset(seed=seed)``, as ``SyncVectorEnv`` seeds its envs.

    An int seeds env ``i`` with ``seed + i``; a list gives each env its own (``None``: keep
    the generator); ``None`` keeps them all. Generators not yet made are made from the
    seed, or from fresh entropy. Only the envs in ``mask`` are reseeded.
    """
    n = mask.size
    seeds = [seed + i for i in range(n)] if isinstance(seed, int) else seed or [None] * n
    if len(seeds) != n:
        raise RdrValueError(f"expected {n} seeds, got {len(seeds)}")
    if rngs is None:
        return [seeding.np_random(s)[0] for s in seeds]
    return [
        seeding.np_random(s)[0] if s is not None and m else rng
        for rng, s, m in zip(rngs, seeds, mask, strict=False)
    ]
