"""Save the session's tree under another name when its own file cannot be written."""

from __future__ import annotations

from pathlib import Path

from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.widgets import Input, Label, Static

from rdrkit.tui.widgets.footer import Footer
from rdrkit.tui.widgets.text_input import TextInput

__all__ = ["SaveAsScreen"]


class SaveAsScreen(ModalScreen[Path | None]):
    """Asks for a file name; dismisses with it (enter), or None (escape: keep it in the session)."""

    BINDINGS = [
        Binding("escape", "cancel", "Keep in session"),
        Binding("enter", "save", "Save here", show=True),
    ]

    def __init__(self, reason: str, proposal: Path) -> None:
        super().__init__()
        self.reason = reason
        self.proposal = proposal

    def compose(self) -> ComposeResult:
        with Vertical(id="choice-box"):
            yield Label("Save the knowledge base elsewhere", classes="title")
            yield Static(self.reason, id="save-reason")
            yield TextInput(str(self.proposal), id="save-path")
            yield Static(
                "enter saves there and goes on with that file; escape keeps the rules in the session"
            )
        yield Footer()

    def on_mount(self) -> None:
        self.query_one(Input).focus()

    @on(Input.Submitted)
    def action_save(self) -> None:
        text = self.query_one(Input).value.strip()
        self.dismiss(Path(text).expanduser() if text else None)

    def action_cancel(self) -> None:
        self.dismiss(None)
