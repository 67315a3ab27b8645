"""The breakpoints screen (``b``): add, list, switch off and remove the points training stops at."""

from __future__ import annotations

from dataclasses import replace

from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Input, Label, OptionList, Static
from textual.widgets.option_list import Option

from rdrkit.tui.breakpoints import Breakpoint, parse_breakpoint
from rdrkit.tui.highlight import RdrHighlighter, rdr_text
from rdrkit.tui.widgets.footer import Footer
from rdrkit.tui.widgets.text_input import TextInput

__all__ = ["BreakpointsScreen"]


class BreakpointsScreen(ModalScreen[tuple[Breakpoint, ...]]):
    """Dismisses with the breakpoints as they are when closed (escape)."""

    BINDINGS = [
        Binding("escape", "done", "Done", priority=True),
        Binding("delete,ctrl+d", "remove", "Remove", key_display="del"),
        Binding("ctrl+t", "toggle_breakpoint", "On/off"),
        Binding("tab", "app.focus_next", "Next", show=False),
    ]

    def __init__(
        self, points: tuple[Breakpoint, ...], features: tuple[str, ...], example: str = "x > 0"
    ) -> None:
        super().__init__()
        self.points = list(points)
        self.features = features
        self.example = example  # a condition on this environment's features, for the hint

    def compose(self) -> ComposeResult:
        with Vertical(id="choice-box"):
            yield Label("Breakpoints: training pauses into step-in when one hits", classes="title")
            yield TextInput(
                placeholder=f"{self.example}   ·   line 7   ·   crash   ·   steps 300",
                id="break-input",
                highlighter=RdrHighlighter(),
            )
            yield Static("enter adds it", id="break-check")
            yield OptionList(id="break-list")
            yield Static("tab to the list: del removes, ctrl+t switches one off and on", classes="dim")
        yield Footer()

    def on_mount(self) -> None:
        self._fill()
        self.query_one(Input).focus()

    @on(Input.Changed)
    def _changed(self, event: Input.Changed) -> None:
        parsed = parse_breakpoint(event.value, self.features)
        check = self.query_one("#break-check", Static)
        if not event.value.strip():
            check.update("enter adds it")
        elif isinstance(parsed, str):
            check.update(Text(f"✗ {parsed}", "bold red"))
        else:
            check.update(Text(f"✓ pauses {parsed.describe()}; enter adds it", "green"))

    @on(Input.Submitted)
    def _submitted(self, event: Input.Submitted) -> None:
        parsed = parse_breakpoint(event.value, self.features)
        if isinstance(parsed, str):
            self.query_one("#break-check", Static).update(Text(f"✗ {parsed}", "bold red"))
            return
        if any(p.text == parsed.text for p in self.points):
            self.query_one("#break-check", Static).update("already set")
            return
        self.points.append(parsed)
        event.input.value = ""
        self._fill()

    def action_remove(self) -> None:
        index = self.query_one(OptionList).highlighted
        if index is not None and index < len(self.points):
            del self.points[index]
            self._fill()

    def action_toggle_breakpoint(self) -> None:
        index = self.query_one(OptionList).highlighted
        if index is not None and index < len(self.points):
            p = self.points[index]
            self.points[index] = replace(p, enabled=not p.enabled)
            self._fill()

    def action_done(self) -> None:
        self.dismiss(tuple(self.points))

    def _fill(self) -> None:
        options = self.query_one(OptionList)
        keep = options.highlighted
        options.clear_options()
        for p in self.points:
            label = Text("● " if p.enabled else "○ ", "bold red" if p.enabled else "dim")
            style = "bold" if p.enabled else "dim"
            # A condition is .rdr, in its colours; "line 12", "crash" and "steps 500" are not.
            label.append_text(rdr_text(p.text, style) if p.kind == "condition" else Text(p.text, style))
            label.append(f"   pauses {p.describe()}" + ("" if p.enabled else " (off)"), "dim")
            options.add_option(Option(label))
        if not self.points:
            options.add_option(Option(Text("no breakpoints yet", "dim"), disabled=True))
        else:
            options.highlighted = min(keep or 0, len(self.points) - 1)
