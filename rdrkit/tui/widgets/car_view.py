"""The self-driving car's text map, with the sensors that fire lit."""

from __future__ import annotations

from rich.text import Text
from textual.reactive import reactive
from textual.widget import Widget

__all__ = ["CarView"]


class CarView(Widget):
    """The car's ``"ansi"`` picture (when the env draws one) and its sensor panel."""

    frame: reactive[str | None] = reactive(None)
    sensors: reactive[tuple[tuple[str, bool], ...]] = reactive(())

    def render(self) -> Text:
        text = Text()
        if self.sensors:
            text.append("sensors  ")
            for name, on in self.sensors:
                text.append(f" {name} ", "bold black on red" if on else "dim")
            text.append("\n")
        if self.frame:
            lines = self.frame.splitlines()
            room = max(self.size.height - (1 if self.sensors else 0), 1)
            text.append("\n".join(line[: self.size.width] for line in lines[-room:]))
        elif not self.sensors:
            text.append("(waiting for the first step)", "dim")
        return text
