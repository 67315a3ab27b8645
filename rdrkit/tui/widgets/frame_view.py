"""Any gymnasium environment drawn in the terminal: its ``rgb_array`` frame as half-block cells.

Each character cell shows two pixels, one above the other: ``▀`` in the top pixel's colour on
the bottom pixel's. The frame is scaled to the widget by nearest neighbour, keeping its aspect
(a cell is about twice as tall as wide, so one cell is one pixel wide and two tall). Without a
frame (no ``rgb_array`` mode, or pygame missing) it shows the features of the current case.
"""

from __future__ import annotations

from typing import Any

from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from rdrkit.kb import Case

__all__ = ["FrameView", "draw_frame", "draw_features", "frame_render_mode"]

_HALF = "▀"


def _fit(height: int, width: int, cols: int, rows: int) -> tuple[int, int]:
    """(columns, pixel rows) of a frame scaled into ``cols`` x ``rows`` cells, aspect kept."""
    scale = min(cols / width, 2 * rows / height)
    return max(int(width * scale), 1), max(int(height * scale) // 2 * 2, 2)


def draw_frame(frame: Any, cols: int, rows: int) -> Text:
    """An ``(H, W, 3)`` uint8 image as ``rows`` lines of at most ``cols`` half-block cells."""
    import numpy as np

    img = np.asarray(frame)
    if img.ndim != 3 or img.shape[2] < 3 or cols < 1 or rows < 1:
        return Text("(no picture)", "dim")
    h, w = img.shape[:2]
    out_w, out_h = _fit(h, w, cols, rows)
    ys = (np.arange(out_h) * h // out_h).clip(0, h - 1)
    xs = (np.arange(out_w) * w // out_w).clip(0, w - 1)
    small = img[ys][:, xs, :3].astype(np.int64)
    text = Text(no_wrap=True, overflow="crop")
    styles: dict[tuple[int, int], str] = {}
    for r in range(0, out_h, 2):
        top, bottom = small[r], small[r + 1]
        keys = (top[:, 0] << 16 | top[:, 1] << 8 | top[:, 2]).tolist()
        low = (bottom[:, 0] << 16 | bottom[:, 1] << 8 | bottom[:, 2]).tolist()
        run_style, run = None, 0
        for a, b in zip(keys, low, strict=True):
            style = styles.get((a, b))
            if style is None:
                style = styles[(a, b)] = f"#{a:06x} on #{b:06x}"
            if style != run_style and run:
                text.append(_HALF * run, run_style)
                run = 0
            run_style = style
            run += 1
        if run:
            text.append(_HALF * run, run_style)
        if r + 2 < out_h:
            text.append("\n")
    return text


def frame_render_mode(env_id: str) -> str | None:
    """The render mode to ask for: rgb_array where the env draws frames and pygame is installed."""
    import importlib.util

    import gymnasium
    from gymnasium.envs.registration import load_env_creator

    try:
        entry = gymnasium.spec(env_id).entry_point
        creator = load_env_creator(entry) if isinstance(entry, str) else entry
        modes = getattr(creator, "metadata", {}).get("render_modes", [])
    except Exception:
        return None
    return "rgb_array" if "rgb_array" in modes and importlib.util.find_spec("pygame") else None


def draw_features(case: Case | None) -> Text:
    """The current case as a two-column table of feature names and values."""
    if case is None:
        return Text("(waiting for the first step)", "dim")
    width = max((len(name) for name in case), default=0)
    text = Text()
    for i, (name, value) in enumerate(case.items()):
        if isinstance(value, str):
            shown = value  # a category value, by name
        else:
            shown = ("true" if value else "false") if isinstance(value, bool) else f"{value:.4g}"
        text.append(f"{name:<{width}}  ", "bold")
        text.append(shown)
        if i + 1 < len(case):
            text.append("\n")
    return text


class FrameView(Widget):
    """The environment's latest frame, else its current features (envs without a bespoke view)."""

    frame: reactive[Any] = reactive(None, always_update=True)
    case: reactive[Case | None] = reactive(None)

    def show_snapshot(self, snapshot: Any) -> None:
        """Take the training thread's latest picture (or None) and case."""
        self.case = snapshot.case
        self.frame = snapshot.frame

    def render(self) -> Text:
        if self.frame is not None and not isinstance(self.frame, str):
            return draw_frame(self.frame, self.size.width, self.size.height)
        return draw_features(self.case)
