"""Breakpoints: when training pauses into step-in by itself.

A breakpoint is written as one line, the same on the command line (``--break``) and in the
breakpoints screen (``b``):

- a condition in the ``.rdr`` condition language, checked on every step's case (on
  Mountain Car ``position < -1``, ``velocity > 0 AND position > 0.3``);
- ``line N``: the rule at line N of the file is the one that classified the case;
- ``crash``: the step before ended in a crash (the self-driving car);
- ``steps N``: the episode has run N steps.

Parsing is pure and never raises on bad input: it returns the error to show.
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from dataclasses import dataclass
from typing import Any

from rdrkit.conditions import Condition, evaluate
from rdrkit.errors import MissingFeatureError

__all__ = ["Breakpoint", "parse_breakpoint"]


@dataclass(frozen=True)
class Breakpoint:
    """One breakpoint: ``kind`` is ``condition``, ``line``, ``crash`` or ``steps``."""

    kind: str
    text: str
    condition: Condition | None = None
    number: int = 0
    enabled: bool = True

    def hits(self, opportunity: Any, lines: Callable[[], Collection[int | None]] | None = None) -> bool:
        """Whether training pauses at this step (``crash`` is told by the loop, after a step).

        ``lines``: the lines of the rules that give the case its conclusions, where the
        opportunity carries no classification (a ``@kind multiple`` model: any of them hits)."""
        if not self.enabled:
            return False
        if self.kind == "condition" and self.condition is not None:
            try:
                return evaluate(self.condition, opportunity.case)
            except (MissingFeatureError, KeyError, TypeError):
                return False
        if self.kind == "line":
            c = opportunity.classification
            if c is None and lines is not None:
                return self.number in lines()
            node = None if c is None else c.classification_node
            return node is not None and node.line == self.number
        if self.kind == "steps":
            return opportunity.step == self.number
        return False

    def describe(self) -> str:
        return {
            "condition": f"when {self.text}",
            "line": f"when the rule at line {self.number} classifies the case",
            "crash": "after a crash",
            "steps": f"when an episode reaches {self.number} steps",
        }[self.kind]


def parse_breakpoint(text: str, features: tuple[str, ...] = ()) -> Breakpoint | str:
    """The breakpoint ``text`` writes, or a message saying what is wrong with it."""
    from rdrkit.tui.rulecheck import parse_checked

    words = text.split()
    if not words:
        return "type a condition on the features, line N, crash, or steps N"
    head = words[0].lower()
    if head in ("line", "steps"):
        if len(words) != 2 or not words[1].isdigit() or int(words[1]) < 1:
            return f"{head} takes a whole number from 1 up, e.g. {head} 7"
        return Breakpoint(head, f"{head} {int(words[1])}", number=int(words[1]))
    if head == "crash" and len(words) == 1:
        return Breakpoint("crash", "crash")
    condition = parse_checked(text, features)
    if isinstance(condition, str):
        return condition + " (or: line N, crash, steps N)"
    return Breakpoint("condition", text.strip(), condition)
