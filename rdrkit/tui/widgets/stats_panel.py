"""The counters of a training run: episode, step, interactions, rules, speed, file state."""

from __future__ import annotations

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

    def render(self) -> Text:
        # Plain text, not a rich Table: redrawn several times a second, and a table costs
        # the UI process milliseconds a frame that the trainer's core then loses.
        s = self.snapshot
        rows: list[tuple[str, Text | str]] = [
            (
                "state",
                Text("running", "bold green")
                if s is not None and s.running
                else Text("paused", "bold yellow"),
            )
        ]
        if s is not None:
            rows += [
                ("episode", str(s.episode + 1)),
                ("step", str(s.episode_step)),
                ("total", str(s.total_steps)),
                # Advice given, not rules added: the steps on which the model advised, and
                # how many of those the agent followed (retention decides; see "reuse").
                ("advice", f"followed {s.followed} of {s.offered}"),
            ]
            if s.reuse is not None:
                rows.append(("reuse", f"{s.reuse:.0%} chance to follow"))
            rows.append(("speed", _speed(s.speed)))
            if s.last_action:
                rows.append(("action", f"{s.last_action} ({s.chosen_by})"))
            if s.model:
                rows.append(("model", s.model))
        rows.append(("rules", str(self.rules)))
        rows.append(("file", Text(self.file_state, "green" if self.file_state == "saved" else "bold red")))
        if self.review:
            rows.append(("review", self.review))
        width = max(len(label) for label, _ in rows) + 1
        room = max(self.size.width - width, 1)
        text = Text(no_wrap=True, overflow="ellipsis")
        for i, (label, value) in enumerate(rows):
            if i:
                text.append("\n")
            text.append(label.ljust(width), "bold")
            value = Text(value) if isinstance(value, str) else value.copy()
            value.truncate(room, overflow="ellipsis")
            text.append_text(value)
        return text
