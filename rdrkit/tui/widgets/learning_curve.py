"""The learning curve: one bar per finished episode, rule marks below, a baseline as dots.

What is plotted depends on the environment (``curve_metric``): steps per episode for Mountain
Car (fewer is better), the return for the others (more is better), so "best" is right for
both.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import groupby

from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

__all__ = ["Curve", "LearningCurve", "curve_text"]

_BLOCKS = " ▁▂▃▄▅▆▇█"


@dataclass(frozen=True)
class Curve:
    """What the widget draws: the values of the last episodes and where rules were added.

    ``first`` is the episode number (from 0) of ``values[0]``; ``marks`` are episode numbers
    in which rules were added; ``baseline`` the same metric for the run without rules.
    """

    values: tuple[float, ...] = ()
    first: int = 0
    label: str = "steps/episode"
    higher_better: bool = False
    marks: tuple[int, ...] = ()
    baseline: tuple[float, ...] = ()


def curve_text(values: tuple[float, ...], width: int, rows: int, baseline: tuple[float, ...] = ()) -> Text:
    """The last ``width`` values as bars ``rows`` high, scaled from 0 to the largest value.

    Scaling from zero (not from the minimum) keeps 156 and 158 steps looking alike. Where a
    baseline is given, its value is a ``•`` in the bar's column.
    """
    shown = values[-max(width, 1) :]
    base = baseline[-max(width, 1) :] if baseline else ()
    top = max((abs(v) for v in (*shown, *base)), default=0.0) or 1.0
    levels = [round(abs(v) / top * rows * 8) for v in shown]
    dots = [min(max(round(abs(v) / top * rows + 0.5), 1), rows) for v in base]
    text = Text()
    for row in range(rows, 0, -1):
        floor = (row - 1) * 8
        chars = [_BLOCKS[min(max(level - floor, 0), 8)] for level in levels]
        for i, dot in enumerate(dots[: len(chars)]):
            if dot == row:
                chars[i] = "•"
        # One span per run of a style, not one per cell: the widget turns every span into
        # styled segments on each redraw, several times a second.
        for dot, run in groupby(chars, key=lambda ch: ch == "•"):
            text.append("".join(run), "magenta" if dot else "cyan")
        if row > 1:
            text.append("\n")
    return text


class LearningCurve(Widget):
    """The curve with its last, best and mean, and ``▲`` under episodes where rules were added."""

    curve: reactive[Curve] = reactive(Curve)

    def render(self) -> Text:
        c = self.curve
        if not c.values:
            return Text(f"{c.label} appear here as episodes finish", "dim")
        values = c.values
        recent = values[-10:]
        best = max(values) if c.higher_better else min(values)
        total = c.first + len(values)
        text = Text(no_wrap=True, overflow="ellipsis")
        text.append(f"{c.label}  last {values[-1]:g}  best {best:g}  mean of {len(recent)} ")
        text.append(f"{sum(recent) / len(recent):.0f}  episodes {total}")
        if c.baseline:
            text.append(f"  • no rules {c.baseline[-1]:g}", "magenta")
        text.append("\n")
        width = max(self.size.width, 1)
        rows = max(self.size.height - 2, 1)
        shown = values[-width:]
        start = total - len(shown)
        text.append_text(curve_text(values, width, rows, c.baseline[-len(shown) :] if c.baseline else ()))
        text.append("\n")
        marks = {m - start for m in c.marks if start <= m < total}
        text.append("".join("▲" if i in marks else " " for i in range(len(shown))), "bold yellow")
        return text
