"""Mountain Car drawn in text: the hill as a braille curve, the car on it, the flag at the goal."""

from __future__ import annotations

import math
from functools import lru_cache

from rich.segment import Segment
from rich.style import Style
from rich.text import Text
from textual.reactive import reactive
from textual.strip import Strip
from textual.widget import Widget

__all__ = ["HillView", "draw_hill"]

_LOW, _HIGH, _GOAL = -1.2, 0.6, 0.5
# Braille dot bits by (column within cell, row within cell).
_DOTS = ((0x01, 0x02, 0x04, 0x40), (0x08, 0x10, 0x20, 0x80))


def _cell_of(x: float, width: int, height: int) -> tuple[int, int]:
    """The (column, row) of the character cell the hill passes through at position ``x``."""
    px = round((x - _LOW) / (_HIGH - _LOW) * (2 * width - 1))
    y = math.sin(3 * x)
    py = round((1 - (y + 1) / 2) * (4 * height - 1))
    return min(max(px // 2, 0), width - 1), min(max(py // 4, 0), height - 1)


@lru_cache(maxsize=8)
def _hill_rows(width: int, height: int) -> tuple[str, ...]:
    """The hill alone, as rows of braille characters (drawn once per canvas size)."""
    cells = [[0] * width for _ in range(height)]
    last_py = None
    for px in range(2 * width):
        x = _LOW + (_HIGH - _LOW) * px / (2 * width - 1)
        py = round((1 - (math.sin(3 * x) + 1) / 2) * (4 * height - 1))
        # Join steep stretches so the curve has no gaps.
        span = range(py, py + 1) if last_py is None else range(min(py, last_py), max(py, last_py) + 1)
        for y in span:
            cells[y // 4][px // 2] |= _DOTS[px % 2][y % 4]
        last_py = py
    return tuple("".join(chr(0x2800 + bits) for bits in row) for row in cells)


def _hill_marks(
    position: float | None, velocity: float | None, width: int, height: int
) -> tuple[tuple[int, int, str, str], ...]:
    """The flag and the car as (column, row, character, style) on the canvas."""
    gx, gy = _cell_of(_GOAL, width, height)
    marks = [(gx, max(gy - 1, 0), "⚑", "bold green")]
    if position is not None:
        cx, cy = _cell_of(min(max(position, _LOW), _HIGH), width, height)
        arrow = "◀" if velocity is not None and velocity < 0 else "▶" if velocity else "■"
        marks.append((cx, max(cy - 1, 0), arrow, "bold red"))
    return tuple(marks)


def draw_hill(position: float | None, velocity: float | None, width: int, height: int) -> Text:
    """The picture for a car at ``position`` (None: no car) on a ``width`` x ``height`` canvas."""
    width, height = max(width, 8), max(height, 3)
    rows = [list(row) for row in _hill_rows(width, height)]
    marks = _hill_marks(position, velocity, width, height)
    for x, y, char, _ in marks:
        rows[y][x] = char
    text = Text("\n".join("".join(row) for row in rows), "blue")
    for x, y, _, style in marks:
        offset = y * (width + 1) + x
        text.stylize(style, offset, offset + 1)
    return text


class HillView(Widget):
    """The Mountain Car environment, redrawn whenever the car moves.

    Drawn line by line from the cached hill (Textual's line API) rather than as one rich
    ``Text``: it is redrawn several times a second and the text path costs milliseconds."""

    position: reactive[float | None] = reactive(None)
    velocity: reactive[float | None] = reactive(None)

    def render_line(self, y: int) -> Strip:
        width, height = self.size.width, self.size.height
        if width < 8 or height < 3:
            return Strip.blank(width, self.rich_style)
        if y >= height:
            return Strip.blank(width, self.rich_style)
        base = self.rich_style
        row = _hill_rows(width, height)[y]
        hill = base + Style(color="blue")
        # The car is drawn after the flag, so it wins a shared cell (as in draw_hill).
        here = {
            x: (char, style)
            for x, my, char, style in _hill_marks(self.position, self.velocity, width, height)
            if my == y
        }
        segments: list[Segment] = []
        at = 0
        for x in sorted(here):
            char, style = here[x]
            segments.append(Segment(row[at:x], hill))
            segments.append(Segment(char, base + Style.parse(style)))
            at = x + 1
        segments.append(Segment(row[at:], hill))
        return Strip(segments, width)
