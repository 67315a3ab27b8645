"""The counters of a training run: episode, step, interactions, rules, speed, file state."""

from __future__ import annotations

from rich.table import Table
from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

from rdrkit.tui.training_loop import Snapshot

__all__ = ["StatsPanel"]


def _speed(speed: float | None) -> str:
    return "max" if speed is None else f"{speed:g}/s"


class StatsPanel(Widget):
    """Numbers about training and the knowledge base, one per line."""

    snapshot: reactive[Snapshot | None] = reactive(None)
    rules: reactive[int] = reactive(0)
    file_state: reactive[str] = reactive("saved")
    review: reactive[str] = reactive("")

    def render(self) -> Table:
        s = self.snapshot
        table = Table.grid(padding=(0, 1))
        table.add_column(style="bold", no_wrap=True)
        table.add_column(no_wrap=True, overflow="ellipsis")
        state = (
            Text("running", "bold green") if s is not None and s.running else Text("paused", "bold yellow")
        )
        table.add_row("state", state)
        if s is not None:
            table.add_row("episode", str(s.episode + 1))
            table.add_row("step", str(s.episode_step))
            table.add_row("total", str(s.total_steps))
            table.add_row("advised", f"{s.interactions} times")
            if s.reuse is not None:
                table.add_row("reuse", f"{s.reuse:.0%} chance to follow")
            table.add_row("speed", _speed(s.speed))
            if s.last_action:
                table.add_row("action", f"{s.last_action} ({s.chosen_by})")
            if s.model:
                table.add_row("model", s.model)
        table.add_row("rules", str(self.rules))
        style = "green" if self.file_state == "saved" else "bold red"
        table.add_row("file", Text(self.file_state, style))
        if self.review:
            table.add_row("review", self.review)
        return table
