"""Tabular Q-learning with epsilon-greedy selection: one run, and a batch of runs.

Ties between greedy actions are broken at random, from the run's own stream (draw [2]): with
Q initialised to 0 every action ties at first, and always taking the first would bias the
car to the left. The one-run and batch functions do the same float64 operations in the same
order, so they agree bit for bit.
"""

from __future__ import annotations

import numpy as np

__all__ = ["epsilon_greedy", "epsilon_greedy_batch", "q_update", "q_update_batch"]


def epsilon_greedy(q_row: np.ndarray, u: np.ndarray, epsilon: float) -> tuple[int, str]:
    """(action, "explore" | "greedy") for one state's Q-values and the step's agent draws."""
    n = q_row.shape[0]
    if u[0] < epsilon:
        return min(int(u[1] * n), n - 1), "explore"
    ties = np.flatnonzero(q_row == q_row.max())
    return int(ties[min(int(u[2] * len(ties)), len(ties) - 1)]), "greedy"


def epsilon_greedy_batch(q_rows: np.ndarray, u: np.ndarray, epsilon: float) -> tuple[np.ndarray, np.ndarray]:
    """(actions, explored) for Q-rows (runs, actions) and draws (runs, >= 3)."""
    n = q_rows.shape[1]
    explored = u[:, 0] < epsilon
    random_action = np.minimum((u[:, 1] * n).astype(np.int64), n - 1)
    tied = q_rows == q_rows.max(axis=1, keepdims=True)
    count = tied.sum(axis=1)
    k = np.minimum((u[:, 2] * count).astype(np.int64), count - 1)
    greedy = np.argmax(np.cumsum(tied, axis=1) > k[:, None], axis=1)
    return np.where(explored, random_action, greedy), explored


def q_update(
    q: np.ndarray, s: int, a: int, reward: float, s2: int, terminated: bool, alpha: float, gamma: float
) -> None:
    """One Q-learning update of ``q[s, a]`` (no bootstrap from a terminal state)."""
    target = reward if terminated else reward + gamma * q[s2].max()
    q[s, a] = q[s, a] + alpha * (target - q[s, a])


def q_update_batch(
    q: np.ndarray,
    s: np.ndarray,
    a: np.ndarray,
    reward: np.ndarray,
    s2: np.ndarray,
    terminated: np.ndarray,
    alpha: float,
    gamma: float,
) -> None:
    """``q_update`` for every run at once; ``q`` has shape (runs, states, actions)."""
    runs = np.arange(q.shape[0])
    target = np.where(terminated, reward, reward + gamma * q[runs, s2].max(axis=1))
    current = q[runs, s, a]
    q[runs, s, a] = current + alpha * (target - current)
