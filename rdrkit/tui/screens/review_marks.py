"""Choosing the advice to review: step in automatically when the model gives these conclusions."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Label, SelectionList
from textual.widgets.selection_list import Selection

from rdrkit.tui.widgets.footer import Footer

__all__ = ["ReviewMarksScreen"]


class ReviewMarksScreen(ModalScreen[frozenset[str]]):
    """A ticked conclusion makes the session stop and show the case whenever the model gives it."""

    BINDINGS = [
        Binding("escape", "done", "Done", priority=True),
        Binding("enter", "done", "Done", priority=True),
        Binding("space", "toggle_mark", "Tick", priority=True),
    ]

    def __init__(self, conclusions: tuple[str, ...], marked: frozenset[str]) -> None:
        super().__init__()
        self.conclusions = conclusions
        self.marked = marked

    def compose(self) -> ComposeResult:
        with Vertical(id="marks-box"):
            yield Label("Step in automatically when the advice model concludes:", classes="title")
            yield SelectionList[str](
                *(Selection(c, c, c in self.marked) for c in self.conclusions), id="marks"
            )
            yield Label("space ticks, enter or escape closes", classes="dim")
        yield Footer()

    def on_mount(self) -> None:
        self.query_one(SelectionList).focus()

    def action_toggle_mark(self) -> None:
        marks = self.query_one(SelectionList)
        if marks.highlighted is not None:
            marks.toggle(marks.get_option_at_index(marks.highlighted).value)

    def action_done(self) -> None:
        self.dismiss(frozenset(self.query_one(SelectionList).selected))
