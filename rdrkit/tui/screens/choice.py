"""A small modal question with a few answers, each a button and a key."""

from __future__ import annotations

from textual import on
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen
from textual.widgets import Button, Label, Static

from rdrkit.tui.widgets.footer import Footer

__all__ = ["ChoiceScreen"]


class ChoiceScreen(ModalScreen[str]):
    """Asks ``question``; dismisses with the key of the answer chosen (escape: the last one)."""

    def __init__(self, title: str, question: str, answers: tuple[tuple[str, str], ...]) -> None:
        super().__init__()
        self.title_text = title
        self.question = question
        self.answers = answers
        for key, label in answers:
            self._bindings.bind(key, f"answer('{key}')", label)
        self._bindings.bind("escape", f"answer('{answers[-1][0]}')", answers[-1][1], show=False)

    def compose(self) -> ComposeResult:
        with Vertical(id="choice-box"):
            yield Label(self.title_text, classes="title")
            yield Static(self.question, id="choice-question")
            with Horizontal(id="choice-buttons"):
                for i, (key, label) in enumerate(self.answers):
                    yield Button(
                        f"{label} [{key}]", id=f"answer-{key}", variant="primary" if i == 0 else "default"
                    )
        yield Footer()

    def action_answer(self, key: str) -> None:
        self.dismiss(key)

    @on(Button.Pressed)
    def _pressed(self, event: Button.Pressed) -> None:
        self.dismiss((event.button.id or "").removeprefix("answer-"))
