"""The main screen: the environment drawn live, the counters, the learning curve, the events."""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from typing import Any

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal
from textual.css.query import NoMatches
from textual.screen import Screen
from textual.widgets import RichLog, Static

from rdrkit.tui.env_views import MOUNTAIN_CAR, env_title, make_view, show_on
from rdrkit.tui.messages import MainScreenReady
from rdrkit.tui.training_loop import Snapshot
from rdrkit.tui.widgets.footer import Footer
from rdrkit.tui.widgets.learning_curve import Curve, LearningCurve
from rdrkit.tui.widgets.stats_panel import StatsPanel

__all__ = ["MainScreen"]

_LOG_LINES = 200


class MainScreen(Screen[None]):
    """What the person watches while the agent learns (the app's default screen)."""

    def __init__(
        self, env_id: str, title: Text, line_of: Callable[[Any], int | None] = lambda anchor: None
    ) -> None:
        super().__init__()
        self.env_id = env_id
        self.title_text = title
        self.marks: tuple[int, ...] = ()
        # The log's lines as (text, style, rule anchors): a line that names a rule is written
        # with "{line}" ("{line0}", "{line1}" ... for several) and drawn with that rule's line *now* (line_of its anchor, a stable id),
        # so later edits never leave a stale number; the log is redrawn when the tree changes
        # and when it is resized.
        self.line_of = line_of
        # The .rdr a line quotes (a rule) is coloured as the file colours it.
        self._entries: list[tuple[str, str, tuple[Any, ...], str]] = []

    def compose(self) -> ComposeResult:
        yield Static(self.title_text, id="title-bar")
        with Horizontal(id="top"):
            yield make_view(self.env_id)
            yield StatsPanel(id="stats")
        yield LearningCurve(id="learning")
        yield Static("", id="standing")  # the taught agent against the baseline, when behind
        # min_width 1: RichLog's default (78) wraps at 78 columns and cuts what a narrower log hides.
        yield RichLog(id="events", max_lines=_LOG_LINES, markup=False, wrap=True, min_width=1)
        yield Footer()

    def on_mount(self) -> None:
        self.query_one("#env").border_title = env_title(self.env_id)
        self.query_one("#learning").border_title = "learning curve (▲ rules added)"
        self.query_one("#standing").display = False
        self.post_message(MainScreenReady())

    @property
    def standing(self) -> str:
        return str(getattr(self, "_standing", ""))

    @standing.setter
    def standing(self, text: str) -> None:
        """The status line under the curve: shown only while there is something to say."""
        if text == self.standing:
            return
        self._standing = text
        with contextlib.suppress(NoMatches):
            line = self.query_one("#standing", Static)
            line.update(Text(text, "bold yellow"))
            line.display = bool(text)

    @property
    def map_size(self) -> tuple[int, int]:
        """The car map's size in cells; read from the training thread (a size is immutable)."""
        size = self.query_one("#env").size
        return max(size.width, 20), max(size.height - 3, 6)

    def show(self, s: Snapshot) -> None:
        """Draw one snapshot of training (nothing while the screen is being taken down)."""
        try:
            env = self.query_one("#env")
            curve = self.query_one(LearningCurve)
            stats = self.query_one(StatsPanel)
        except NoMatches:
            return
        show_on(env, s)
        curve.curve = self._curve(s)
        stats.snapshot = s

    def _curve(self, s: Snapshot) -> Curve:
        steps = self.env_id == MOUNTAIN_CAR  # fewer steps is better; elsewhere more return is
        values: tuple[float, ...] = tuple(map(float, s.episode_steps)) if steps else s.episode_rewards
        baseline: tuple[float, ...] = tuple(map(float, s.baseline_steps)) if steps else s.baseline_rewards
        return Curve(
            values,
            s.episodes - len(values),
            "steps/episode" if steps else "return/episode",
            not steps,
            self.marks,
            baseline,
        )

    def show_state(self, *, rules: int, file_state: str, review: str, title: Text | None = None) -> None:
        try:
            stats = self.query_one(StatsPanel)
            bar = self.query_one("#title-bar", Static)
        except NoMatches:
            return
        stats.rules, stats.file_state, stats.review = rules, file_state, review
        if title is not None and title != self.title_text:
            # Only when it changed, and without a layout: the bar is one line high whatever it
            # says, and a layout redraws the whole screen (about 50 ms of the UI's core each time,
            # twice a second at full speed, in which a key waits).
            self.title_text = title
            bar.update(title, layout=False)

    def note(
        self, line: str, style: str = "", *, rule: Any = None, rules: tuple[Any, ...] = (), rdr: str = ""
    ) -> None:
        """Add a line to the event log; with ``rule`` (an anchor ``line_of`` knows), ``{line}``
        in it is that rule's current line; with ``rules``, ``{line0}``, ``{line1}`` ... are;
        ``rdr``, a part of the line that is ``.rdr`` (a rule), is drawn in the language's colours."""
        anchors = (rule,) if rule is not None else tuple(rules)
        self._entries.append((line, style, anchors, rdr))
        del self._entries[:-_LOG_LINES]
        with contextlib.suppress(NoMatches):
            self.query_one("#events", RichLog).write(self._entry_text(line, style, anchors, rdr))

    def relabel(self) -> None:
        """Redraw the log with the rules' current lines (the tree changed)."""
        if not any(anchors for _, _, anchors, _ in self._entries):
            return
        self._rewrite()

    def _rewrite(self) -> None:
        try:
            log = self.query_one("#events", RichLog)
        except NoMatches:
            return
        log.clear()
        for entry in self._entries:
            log.write(self._entry_text(*entry))

    def on_resize(self) -> None:
        self.call_after_refresh(self._rewrite)  # lines wrap anew at the new width

    def _entry_text(self, line: str, style: str, anchors: tuple[Any, ...], rdr: str = "") -> Text:
        for i, anchor in enumerate(anchors):
            n = self.line_of(anchor)
            now = f"line {n}" if n is not None else "no longer in the tree"
            line = line.replace(f"{{line{i}}}", now)
            if i == 0:
                line = line.replace("{line}", now)
        at = line.find(rdr) if rdr else -1
        if at < 0:
            return Text(line, style)
        from rdrkit.tui.highlight import rdr_text

        # the line's style beneath (a refused save stays red), the syntax's colours on top
        text = Text(line[:at], style)
        text.append_text(rdr_text(rdr, style))
        text.append(line[at + len(rdr) :], style)
        return text
