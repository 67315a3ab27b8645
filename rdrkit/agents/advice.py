"""The one interface between a learning agent and whoever advises it.

A simulated user and the person in the teaching TUI are both an ``Advisor``: on every step
the agent shows its advisor an ``Opportunity`` (the state, what it intends to do and why)
and gets back an ``Advice`` or None (no advice this step).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from rdrkit.conditions import Condition
from rdrkit.engine import Classification
from rdrkit.kb import Case

__all__ = ["ADVISOR_KINDS", "CHOSEN_BY", "Advice", "Advisor", "Opportunity"]

ADVISOR_KINDS: tuple[str, ...] = ("informative", "evaluative", "rules")

#: How the agent picked its intended action: its advice model or retained advice, its
#: greedy policy, or epsilon exploration.
CHOSEN_BY: tuple[str, ...] = ("advice", "greedy", "explore")


@dataclass(frozen=True)
class Opportunity:
    """What the agent shows its advisor on a step, before it acts."""

    env_id: str
    case: Case
    state: int
    intended_action: int
    intended_conclusion: str
    chosen_by: str
    classification: Classification | None
    episode: int
    step: int


@dataclass(frozen=True)
class Advice:
    """An advisor's answer: a recommended action, a supplementary reward, and/or a rule.

    Informative advice sets ``action``; evaluative advice sets ``evaluation`` (a reward for
    the intended action); rule-based advice sets ``condition`` and ``conclusion`` (the rule the
    agent inserts into its advice model) and ``action`` (the conclusion's action).
    ``replaces``: whether a persistent agent keeps this advice in place of advice it already
    holds for the state (state-action); False only from an ``+accumulate`` simulated user's
    right advice (the "wrong advice accumulates" reading: only wrong advice replaces).
    """

    action: int | None = None
    evaluation: float | None = None
    condition: Condition | None = None
    conclusion: str | None = None
    replaces: bool = True


@runtime_checkable
class Advisor(Protocol):
    """Anyone who can advise an agent: a simulated user, or the person at the TUI."""

    kind: str

    def advise(self, opportunity: Opportunity) -> Advice | None:
        """The advice for this step, or None for none."""
        ...
