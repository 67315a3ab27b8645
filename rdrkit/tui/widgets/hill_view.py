"""Mountain Car drawn in text: the hill as a braille curve, the car on it, the flag at the goal."""

from __future__ import annotations

import math
from functools import lru_cache

from rich.text import Text
from textual.reactive import reactive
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


def draw_hill(position: float | None, velocity: float | None, width: int, height: int) -> Text:
    """The picture for a car at ``position`` (None: no car) on a ``width`` x ``height`` canvas."""
    width, height = max(width, 8), max(height, 3)
    rows = [list(row) for row in _hill_rows(width, height)]
    marks: list[tuple[int, int, str]] = []
    gx, gy = _cell_of(_GOAL, width, height)
    rows[max(gy - 1, 0)][gx] = "⚑"
    marks.append((gx, max(gy - 1, 0), "bold green"))
    if position is not None:
        cx, cy = _cell_of(min(max(position, _LOW), _HIGH), width, height)
        arrow = "◀" if velocity is not None and velocity < 0 else "▶" if velocity else "■"
        rows[max(cy - 1, 0)][cx] = arrow
        marks.append((cx, max(cy - 1, 0), "bold red"))
    text = Text("\n".join("".join(row) for row in rows), "blue")
    for x, y, style in marks:
        offset = y * (width + 1) + x
        text.stylize(style, offset, offset + 1)
    return text


class HillView(Widget):
    """The Mountain Car environment, redrawn whenever the car moves."""

    position: reactive[float | None] = reactive(None)
    velocity: reactive[float | None] = reactive(None)

    def render(self) -> Text:
        return draw_hill(self.position, self.velocity, self.size.width, self.size.height)
