"""The condition editor: one line of ``.rdr`` with colouring, and the live verdict under it."""

from __future__ import annotations

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Vertical
from textual.widgets import Input, Static

from rdrkit.tui.highlight import RdrHighlighter
from rdrkit.tui.rulecheck import Check
from rdrkit.tui.widgets.text_input import TextInput

__all__ = ["ConditionEditor", "check_text"]


def _flag(ok: bool | None, yes: str, no: str) -> Text:
    if ok is None:
        return Text("")
    return Text(f"✓ {yes}", "green") if ok else Text(f"✗ {no}", "bold red")


def check_text(check: Check, has_cornerstone: bool) -> Text:
    """The verdict as a line or two: the syntax error (with its column), or the two tests."""
    if check.condition is None:
        where = f" (column {check.column})" if check.column else ""
        return Text(f"✗ {check.error}{where}", "bold red")
    text = Text("✓ valid  ", "green")
    text.append_text(_flag(check.holds_on_case, "holds on this case", "does not hold on this case"))
    if has_cornerstone:
        text.append("  ")
        text.append_text(
            _flag(
                not check.holds_on_cornerstone,
                "excludes the cornerstone",
                "also holds on the cornerstone (its conclusion would change)",
            )
        )
    return text


class ConditionEditor(Vertical):
    """``IF [condition]`` with live checking; the screen reacts to the Input's messages."""

    def __init__(self, value: str = "", *, example: str = "x > 0", id: str | None = None) -> None:
        super().__init__(id=id)
        self._value = value
        self._example = example  # a condition on the environment's own features

    def compose(self) -> ComposeResult:
        yield TextInput(
            self._value,
            placeholder=f"condition, e.g. {self._example}",
            highlighter=RdrHighlighter(),
            id="condition",
            select_on_focus=False,
        )
        yield Static("", id="check")

    @property
    def value(self) -> str:
        return self.query_one("#condition", Input).value

    @value.setter
    def value(self, text: str) -> None:
        field = self.query_one("#condition", Input)
        field.value = text
        field.cursor_position = len(text)

    def show_check(self, check: Check, has_cornerstone: bool) -> None:
        self.query_one("#check", Static).update(check_text(check, has_cornerstone))
