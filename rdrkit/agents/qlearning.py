"""Tabular Q-learning with epsilon-greedy selection: one run, and a batch of runs.

Ties between greedy actions are broken at random, from the run's own stream (draw [2]): with
Q initialised to 0 every action ties at first, and always taking the first would bias the
car to the left. The one-run and batch functions do the same float64 operations in the same
order, so they agree bit for bit.
"""

from __future__ import annotations

import numpy as np

__all__ = ["epsilon_greedy", "epsilon_greedy_batch", "q_update", "q_update_batch", "row_max"]


def epsilon_greedy(q_row: np.ndarray, u: np.ndarray, epsilon: float) -> tuple[int, str]:
    """(action, "explore" | "greedy") for one state's Q-values and the step's agent draws."""
    n = q_row.shape[0]
    if u[0] < epsilon:
        return min(int(u[1] * n), n - 1), "explore"
    ties = np.flatnonzero(q_row == q_row.max())
    return int(ties[min(int(u[2] * len(ties)), len(ties) - 1)]), "greedy"


def row_max(rows: np.ndarray) -> np.ndarray:
    """The maximum of each row of a (runs, actions) array.

    Column by column: with a handful of actions this is several times faster than
    ``rows.max(axis=1)``, and a maximum is exact either way.
    """
    out = rows[:, 0]
    for j in range(1, rows.shape[1]):
        out = np.maximum(out, rows[:, j])
    return out


def epsilon_greedy_batch(
    q_rows: np.ndarray, u: np.ndarray, epsilon: np.ndarray | float
) -> tuple[np.ndarray, np.ndarray]:
    """(actions, explored) for Q-rows (runs, actions) and draws (runs, >= 3); as ``epsilon_greedy``."""
    n = q_rows.shape[1]
    explored = u[:, 0] < epsilon
    random_action = np.minimum((u[:, 1] * n).astype(np.int64), n - 1)
    best = row_max(q_rows)
    tied = [q_rows[:, j] == best for j in range(n)]
    count = tied[0].astype(np.int64)
    for t in tied[1:]:
        count += t
    k = np.minimum((u[:, 2] * count).astype(np.int64), count - 1)  # take the k-th tied action
    greedy = np.zeros(len(k), dtype=np.int64)
    seen = np.zeros(len(k), dtype=np.int64)
    for j in range(1, n):
        seen += tied[j - 1]
        greedy[tied[j] & (seen == k)] = j
    return np.where(explored, random_action, greedy), explored


def q_update(
    q: np.ndarray, s: int, a: int, reward: float, s2: int, terminated: bool, alpha: float, gamma: float
) -> None:
    """One Q-learning update of ``q[s, a]`` (no bootstrap from a terminal state)."""
    target = reward if terminated else reward + gamma * q[s2].max()
    q[s, a] = q[s, a] + alpha * (target - q[s, a])


def q_update_batch(
    q: np.ndarray,
    rows: np.ndarray,
    a: np.ndarray,
    reward: np.ndarray,
    rows2: np.ndarray,
    terminated: np.ndarray,
    alpha: np.ndarray | float,
    gamma: np.ndarray | float,
    current: np.ndarray | None = None,
) -> None:
    """``q_update`` for every run at once.

    ``q`` is every run's table stacked as rows (runs * states, actions): run ``i``'s state
    ``s`` is row ``i * states + s``; ``rows``/``rows2`` are the rows of each run's state
    before and after its step. ``alpha``/``gamma`` may differ per run. ``current`` is
    ``q[rows, a]`` when the caller has it already (saves a gather from a large table).
    """
    target = np.where(terminated, reward, reward + gamma * row_max(q[rows2]))
    flat = q.reshape(-1)
    i = rows * q.shape[1] + a
    if current is None:
        current = flat[i]
    flat[i] = current + alpha * (target - current)
