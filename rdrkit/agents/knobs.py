"""The engine's knobs: what the study varies beyond the paper's parameters, in one value.

``ExperimentSpec`` has a field for each (``spec.knobs()`` collects them); the reference
``Trainer`` and the batch engine both take a ``Knobs`` and read every schedule from the
functions here, so both compute the same float64 numbers. The defaults are the engine as
it was before the knobs existed: the same seeds give the same results bit for bit.
docs/agents.md ("Knobs") says what each does and why.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rdrkit.agents.kinds import AgentKind
from rdrkit.agents.ppr import ppr_probability

__all__ = [
    "DEFAULT_TEACH_RETENTION",
    "Knobs",
    "RETENTIONS",
    "PAPER_MC_START",
    "epsilon_at",
    "epsilon_table",
    "mc_start_bounds",
    "reuse_probability",
    "reuse_table",
]

#: The paper's Mountain Car start range, read literally ("-0.6 < x < 0.4").
PAPER_MC_START = (-0.6, 0.4)
#: Gymnasium's start range (the default).
GYMNASIUM_MC_START = (-0.6, -0.4)

#: Advice-retention strategies (docs/agents.md, "Knobs"): the paper's PPR first (the default
#: of every experiment), then those kept beside it. "always" reuses kept advice on every
#: visit (No-PPR, for any agent); "trial" judges each rule by the agent's own returns
#: (``rdrkit.agents.trial``).
RETENTIONS: tuple[str, ...] = ("ppr", "floor", "q-init", "per-visit", "always", "trial")
#: The teaching session's retention (``rdrkit teach``; ``reproduce`` keeps "ppr").
DEFAULT_TEACH_RETENTION = "floor"


@dataclass(frozen=True)
class Knobs:
    """Every knob with its default (docs/agents.md, "Knobs")."""

    ppr_initial: float = 0.8
    ppr_decay: float = 0.05
    ppr_schedule: str = "multiplicative"
    q_init: float = 0.0
    epsilon_schedule: str = "constant"
    epsilon_decay: float = 0.05
    goal_reward: float = -1.0
    mc_start: str = "gymnasium"
    car_start_velocity: str = "fixed"
    retention: str = "ppr"
    reuse_floor: float = 0.2
    retention_bonus: float = 1.0
    trial_growth: float = 5.0
    trial_step: float = 0.25


def epsilon_at(epsilon: float, knobs: Knobs, episode: int) -> float:
    """The exploration rate in ``episode`` (0-based)."""
    if knobs.epsilon_schedule == "constant":
        return epsilon
    return epsilon * (1.0 - knobs.epsilon_decay) ** episode


def epsilon_table(epsilon: float, knobs: Knobs, episodes: int) -> np.ndarray:
    """``epsilon_at`` for episodes ``0 .. episodes - 1`` (the batch engine's table)."""
    return np.array([epsilon_at(epsilon, knobs, e) for e in range(episodes)], dtype=np.float64)


def reuse_probability(kind: AgentKind, knobs: Knobs, episode: int, visits: int) -> float:
    """The probability of reusing kept advice, in ``episode``, in a state visited ``visits``
    times before this step.

    The paper's PPR counts episodes; "per-visit" counts the state's visits instead, so a
    state the agent rarely sees keeps its advice longer; "floor" never lets it fall below
    ``reuse_floor``. An agent without PPR (PI-R No-PPR), or with "always", always reuses.
    "trial" decides per unit of advice and per episode (``rdrkit.agents.trial``), not here:
    its table is all ones, and the engines read the unit's arm instead.
    """
    if not kind.uses_ppr or knobs.retention in ("always", "trial"):
        return 1.0
    count = visits if knobs.retention == "per-visit" else episode
    p = ppr_probability(count, knobs.ppr_initial, knobs.ppr_decay, knobs.ppr_schedule)
    return max(p, knobs.reuse_floor) if knobs.retention == "floor" else p


def reuse_table(kind: AgentKind, knobs: Knobs, length: int) -> np.ndarray:
    """``reuse_probability`` for counts ``0 .. length - 1`` of what the retention counts
    (episodes, or visits with "per-visit"), as the batch engine looks it up."""
    if knobs.retention == "per-visit":
        values = [reuse_probability(kind, knobs, 0, v) for v in range(length)]
    else:
        values = [reuse_probability(kind, knobs, e, 0) for e in range(length)]
    return np.array(values, dtype=np.float64)


def mc_start_bounds(knobs: Knobs) -> tuple[float, float]:
    """Mountain Car's start-position range."""
    return PAPER_MC_START if knobs.mc_start == "paper" else GYMNASIUM_MC_START
