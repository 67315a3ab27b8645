"""What each rule does in training: how often it fired, was followed, and what the agent thinks of it.

A rule *fires* on a step when it is the one that classifies the case (and it gives advice);
it is *followed* when the agent took its advice (``chosen_by == "advice"``).

The figure a teacher reads is the **agent's own estimate** where the rule fired: the
advised action's Q-value minus the best other action's Q-value in that state, averaged
over the firings (the *margin*). Above zero, the agent's experience rates the advised action
best there; below zero, it rates another action higher. The return after following (the
reward from that step to the end of its episode) is kept for the recording, but it is not
shown as the rule's worth: it depends on when in an episode a rule fires (a correct rule
that fires early in long episodes collects a large negative return after it; two correct
Mountain Car rules read -363.7 and -77.3). Rules are keyed by tree path, which stays put as
rules are added (always as leaves); a deleted rule's figures go with it. ``recent`` holds
how often the rule was followed in each of the last ``RECENT`` episodes, for saying which
rules the agent followed while it fell behind the no-rules agent.

Fed from the training thread, read from the UI thread: every change and read holds a lock.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

__all__ = ["RECENT", "RuleFigures", "Telemetry", "advice_margin", "margin_words", "q_margin"]

RECENT = 20  # episodes of per-rule follow counts kept


@dataclass(frozen=True)
class RuleFigures:
    fired: int = 0
    followed: int = 0
    returns: float = 0.0  # the sum of the returns after following
    finished: int = 0  # how many of those have a finished episode
    margins: float = 0.0  # the sum of Q(advised) - max Q(other) where it fired
    measured: int = 0  # how many firings have a margin (a Q-table was there to read)
    recent: tuple[int, ...] = ()  # times followed in each of the last RECENT finished episodes
    now: int = 0  # times followed in the episode running

    @property
    def mean_return(self) -> float | None:
        return self.returns / self.finished if self.finished else None

    @property
    def margin(self) -> float | None:
        """The advised action's value over the best other action's, on average where it fired."""
        return self.margins / self.measured if self.measured else None

    def as_dict(self, path: str, line: int | None) -> dict[str, Any]:
        mean, margin = self.mean_return, self.margin
        return {
            "path": path,
            "line": line,
            "fired": self.fired,
            "followed": self.followed,
            "mean_return_after": None if mean is None else round(mean, 3),
            "q_margin": None if margin is None else round(margin, 4),
        }


def margin_words(f: RuleFigures, action: str) -> str:
    """The margin as a sentence for a domain expert."""
    m = f.margin
    if m is None:
        return "the agent has no estimate yet where this rule fired"
    if abs(m) < 1e-9:
        return f"where this rule fired, the agent rates {action} level with its best other action"
    if m > 0:
        return (
            f"where this rule fired, the agent's own estimate rates {action} {m:.3g} above its best "
            "other action: its experience agrees with the rule"
        )
    return (
        f"where this rule fired, the agent's own estimate rates {action} {-m:.3g} below its best "
        "other action: its experience so far prefers another action there (the rule may be wrong, "
        "or the agent has not learnt enough yet)"
    )


class Telemetry:
    """Per-rule figures for the run, updated after every step."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._figures: dict[str, RuleFigures] = {}
        self._pending: list[tuple[str, float]] = []  # (path followed, return before that step)
        self._episode_return = 0.0
        self.marks: list[int] = []  # episodes in which rules were added
        # Where the figures are counted elsewhere (the trainer's process), forgetting is told there.
        self.relay: Callable[[str | None, bool], None] | None = None

    def on_step(
        self,
        opportunity: Any,
        followed: bool,
        reward: float,
        episode_over: bool,
        no_advice: str,
        margin: float | None = None,
    ) -> None:
        """One step: ``margin`` is Q(advised) - max Q(other) in the step's state, if known."""
        c = getattr(opportunity, "classification", None)
        with self._lock:
            if c is not None and c.conclusion is not None and c.conclusion != no_advice:
                path = c.classification_path
                f = self._figures.get(path, RuleFigures())
                self._figures[path] = replace(
                    f,
                    fired=f.fired + 1,
                    followed=f.followed + followed,
                    now=f.now + followed,
                    margins=f.margins + (margin or 0.0),
                    measured=f.measured + (margin is not None),
                )
                if followed:
                    self._pending.append((path, self._episode_return))
            self._episode_return += reward
            if episode_over:
                for path, before in self._pending:
                    f = self._figures.get(path, RuleFigures())
                    after = self._episode_return - before
                    self._figures[path] = replace(f, returns=f.returns + after, finished=f.finished + 1)
                self._figures = {
                    p: replace(f, recent=(*f.recent, f.now)[-RECENT:], now=0)
                    for p, f in self._figures.items()
                }
                self._pending.clear()
                self._episode_return = 0.0

    def rule_added(self, episode: int) -> None:
        with self._lock:
            if not self.marks or self.marks[-1] != episode:
                self.marks.append(episode)

    def forget(self, path: str | None = None, *, exact: bool = False) -> None:
        """Drop a deleted rule's figures (``exact``: that rule's only, for an edited rule;
        all of them when ``path`` is None: a reload)."""

        def gone(p: str) -> bool:
            return path is None or (p == path if exact else p.startswith(path))

        with self._lock:
            self._figures = {p: f for p, f in self._figures.items() if not gone(p)}
            self._pending = [(p, r) for p, r in self._pending if not gone(p)]
        if self.relay is not None:
            self.relay(path, exact)

    def set_figures(self, figures: dict[str, RuleFigures]) -> None:
        """Take the figures counted elsewhere (the trainer's process)."""
        with self._lock:
            self._figures = dict(figures)

    def figures(self) -> dict[str, RuleFigures]:
        with self._lock:
            return dict(self._figures)


def q_margin(q_row: Any, action: int | None) -> float | None:
    """Q(action) - max Q(other actions) in one state's row of a Q-table (None without one)."""
    if q_row is None or action is None or len(q_row) < 2:
        return None
    others = [float(v) for i, v in enumerate(q_row) if i != action]
    return float(q_row[action]) - max(others)


def advice_margin(trainer: Any, opportunity: Any, schema: Any) -> float | None:
    """The margin of the advice the model gave on ``opportunity``, from ``trainer``'s Q-table."""
    c = getattr(opportunity, "classification", None)
    q = getattr(trainer, "q", None)
    advice = getattr(c, "advice", None)
    if c is None or q is None or advice is None:
        return None
    return q_margin(q[opportunity.state], schema.action_of(advice))
