"""Probabilistic policy reuse (PPR): how likely an agent is to reuse retained advice.

The paper starts at 0.8 and says the probability "decreases by 5% each episode". That reads
two ways, so the rule is a parameter: ``"multiplicative"`` (the default, ``p0 * (1 - d)**e``:
5% of the current value each episode) or ``"linear"`` (``max(0, p0 - d * e)``: 5 points each
episode, so no reuse at all from episode 16). docs/agents.md says why the default is the
multiplicative one.
"""

from __future__ import annotations

from typing import Any

from rdrkit.errors import RdrValueError

__all__ = ["ppr_probability", "ppr_schedule"]


def ppr_probability(
    episode: int, initial: float = 0.8, decay: float = 0.05, schedule: str = "multiplicative"
) -> float:
    """The probability of reusing retained advice during ``episode`` (0-based)."""
    if schedule == "multiplicative":
        return initial * (1.0 - decay) ** episode
    if schedule == "linear":
        return max(0.0, initial - decay * episode)
    raise RdrValueError(f"ppr_schedule must be 'multiplicative' or 'linear', not {schedule!r}")


def ppr_schedule(
    episodes: int, initial: float = 0.8, decay: float = 0.05, schedule: str = "multiplicative"
) -> Any:
    """``ppr_probability`` for episodes ``0 .. episodes - 1``, as one float64 array."""
    import numpy as np  # here: the rest of this module (the knobs read it) is pure Python

    return np.array([ppr_probability(e, initial, decay, schedule) for e in range(episodes)], dtype=np.float64)
