"""The learning curve: steps per finished episode as bars, one column per episode."""

from __future__ import annotations

from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

__all__ = ["LearningCurve", "curve_text"]

_BLOCKS = " ▁▂▃▄▅▆▇█"


def curve_text(values: tuple[float, ...], width: int, rows: int) -> Text:
    """The last ``width`` values as bars ``rows`` high, scaled from 0 to the largest value.

    Scaling from zero (not from the minimum) keeps 156 and 158 steps looking alike.
    """
    shown = values[-max(width, 1) :]
    top = max((abs(v) for v in shown), default=0.0) or 1.0
    levels = [round(abs(v) / top * rows * 8) for v in shown]
    text = Text()
    for row in range(rows, 0, -1):
        base = (row - 1) * 8
        text.append("".join(_BLOCKS[min(max(level - base, 0), 8)] for level in levels), "cyan")
        if row > 1:
            text.append("\n")
    return text


class LearningCurve(Widget):
    """Steps per episode (fewer is better in Mountain Car), with the last, best and mean."""

    steps: reactive[tuple[int, ...]] = reactive(())

    def render(self) -> Text:
        steps = self.steps
        if not steps:
            return Text("steps per episode appear here as episodes finish", "dim")
        recent = steps[-10:]
        text = Text(
            f"steps/episode  last {steps[-1]}  best {min(steps)}  mean of {len(recent)} "
            f"{sum(recent) / len(recent):.0f}  episodes {len(steps)}\n",
            no_wrap=True,
            overflow="ellipsis",
        )
        text.append_text(curve_text(steps, self.size.width, max(self.size.height - 1, 1)))
        return text
