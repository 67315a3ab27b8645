"""Tabular Q-learning with epsilon-greedy selection, for one run (the ``Trainer``'s).

Ties between greedy actions are broken at random, from the run's own stream (draw [2]): with
Q initialised to 0 every action ties at first, and always taking the first would bias the
car to the left. The compiled kernel's ``greedy`` and ``learn`` (``rdrkit.agents.kernel``)
do the same float64 operations in the same order, so they agree bit for bit.
"""

from __future__ import annotations

import numpy as np

__all__ = ["epsilon_greedy", "q_update"]


def epsilon_greedy(q_row: np.ndarray, u: np.ndarray, epsilon: float) -> tuple[int, str]:
    """(action, "explore" | "greedy") for one state's Q-values and the step's agent draws."""
    n = q_row.shape[0]
    if u[0] < epsilon:
        return min(int(u[1] * n), n - 1), "explore"
    ties = np.flatnonzero(q_row == q_row.max())
    return int(ties[min(int(u[2] * len(ties)), len(ties) - 1)]), "greedy"


def q_update(
    q: np.ndarray, s: int, a: int, reward: float, s2: int, terminated: bool, alpha: float, gamma: float
) -> None:
    """One Q-learning update of ``q[s, a]`` (no bootstrap from a terminal state)."""
    target = reward if terminated else reward + gamma * q[s2].max()
    q[s, a] = q[s, a] + alpha * (target - q[s, a])
