"""The learning curve: steps per finished episode, as a sparkline with its last and best."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.reactive import reactive
from textual.widget import Widget
from textual.widgets import Label, Sparkline

__all__ = ["LearningCurve"]


class LearningCurve(Widget):
    """Steps per episode (fewer is better in Mountain Car) or reward per episode."""

    steps: reactive[tuple[int, ...]] = reactive(())

    def compose(self) -> ComposeResult:
        yield Label("learning curve: no episode finished yet", id="curve-label")
        yield Sparkline([], id="curve")

    def watch_steps(self, steps: tuple[int, ...]) -> None:
        label = self.query_one("#curve-label", Label)
        spark = self.query_one("#curve", Sparkline)
        if not steps:
            label.update("learning curve: no episode finished yet")
            spark.data = []
            return
        label.update(
            f"steps per episode: last {steps[-1]}, best {min(steps)}, "
            f"mean of last 10 {sum(steps[-10:]) / len(steps[-10:]):.0f} ({len(steps)} episodes)"
        )
        # Sparkline bins to its width itself; keep the recent history only.
        spark.data = list(steps[-200:])
