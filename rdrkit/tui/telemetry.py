"""What each rule does in training: how often it fired, was followed, and the return after.

A rule *fires* on a step when it is the one that classifies the case (and it gives advice);
it is *followed* when the agent took its advice (``chosen_by == "advice"``). The return
after following is the reward from that step to the end of its episode, averaged over the
times it was followed. Rules are keyed by tree path, which stays put as rules are added
(always as leaves); a deleted rule's figures go with it.

Fed from the training thread, read from the UI thread: every change and read holds a lock.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

__all__ = ["RuleFigures", "Telemetry"]


@dataclass(frozen=True)
class RuleFigures:
    fired: int = 0
    followed: int = 0
    returns: float = 0.0  # the sum of the returns after following
    finished: int = 0  # how many of those have a finished episode

    @property
    def mean_return(self) -> float | None:
        return self.returns / self.finished if self.finished else None

    def as_dict(self, path: str, line: int | None) -> dict[str, Any]:
        mean = self.mean_return
        return {
            "path": path,
            "line": line,
            "fired": self.fired,
            "followed": self.followed,
            "mean_return_after": None if mean is None else round(mean, 3),
        }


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
        self, opportunity: Any, followed: bool, reward: float, episode_over: bool, no_advice: str
    ) -> None:
        c = getattr(opportunity, "classification", None)
        with self._lock:
            if c is not None and c.conclusion is not None and c.conclusion != no_advice:
                path = c.classification_path
                f = self._figures.get(path, RuleFigures())
                self._figures[path] = RuleFigures(f.fired + 1, f.followed + followed, f.returns, f.finished)
                if followed:
                    self._pending.append((path, self._episode_return))
            self._episode_return += reward
            if episode_over:
                for path, before in self._pending:
                    f = self._figures.get(path, RuleFigures())
                    after = self._episode_return - before
                    self._figures[path] = RuleFigures(f.fired, f.followed, f.returns + after, f.finished + 1)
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
