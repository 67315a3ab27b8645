"""The keyboard of both step-ins: tab in the order one answers, and typing that finds the editor.

A person who has picked the conclusion and starts typing a condition means the condition
field, wherever the cursor is: on the difference list (whose keys are space, the arrows and
``o``), a picker or the suggestions. Typed there, the characters acted as those widgets'
keys (``o`` popped "the side is set by the cornerstone" once a letter) and the field stayed
empty. So a printable key that nothing on the screen binds moves the cursor to the field and
is typed there; keys that are bound (``space`` ticks, ``o``, ``q``, ``?``) keep their meaning
until the cursor is in the field.
"""

from __future__ import annotations

from typing import ClassVar, TypeVar

from textual import events
from textual.binding import Binding, BindingType
from textual.screen import Screen
from textual.widget import Widget
from textual.widgets import Input

__all__ = ["AnswerScreen"]

ResultT = TypeVar("ResultT")


class AnswerScreen(Screen[ResultT]):
    """A screen answered in the order of ``ANSWER_ORDER`` (widget ids), into ``#condition``."""

    ANSWER_ORDER: ClassVar[tuple[str, ...]] = ()
    # Both step-ins' keys. Help and Quit first: a narrow footer drops keys from its end, and at
    # 60 columns it dropped these two (the app's, listed after the screen's own).
    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("question_mark", "app.help", "Help", key_display="?"),
        Binding("q", "app.quit_session", "Quit"),
        Binding("escape", "agree", "Agree", priority=True),
        Binding("ctrl+s", "commit", "Commit", priority=True),
        Binding("ctrl+o", "stop_reviewing", "Stop reviewing", priority=True),
        Binding("ctrl+g", "suggest", "Suggestion", priority=True),
        Binding("ctrl+up", "rewind(-1)", "Rewind", key_display="^↑/↓", priority=True),
        Binding("ctrl+down", "rewind(1)", "Later step", priority=True, show=False),
        Binding("pageup", "rewind(-1)", "Earlier step", priority=True, show=False),
        Binding("pagedown", "rewind(1)", "Later step", priority=True, show=False),
    ]

    @property
    def focus_chain(self) -> list[Widget]:
        # Tab follows the answer, not the layout: the difference list sits in the left column
        # above the tree, and in DOM order tab went from it to the THEN list, not the field.
        rank = {name: i for i, name in enumerate(self.ANSWER_ORDER)}
        return sorted(super().focus_chain, key=lambda w: rank.get(w.id or "", len(rank)))

    def take_paste(self) -> None:
        """Before a paste goes to the focused widget: text pasted on a list is a condition."""
        if not isinstance(self.focused, Input):
            self._to_field()

    def take_typing(self, event: events.Key) -> None:
        """Before ``event`` goes to the focused widget: a printable key that nothing focused
        binds moves the cursor to the condition field, at its end, so the field gets it.

        The app asks this before it forwards the key (``TeachApp.on_event``): moving the
        cursor from a key handler came too late for a burst (fast typing, a paste) that had
        been forwarded to the list already, which took its own ``o`` and space out of it and
        let a key in a handler's queue arrive after the ones that followed it."""
        if isinstance(self.focused, Input) or not event.is_printable or event.character in (None, " "):
            return
        binding = self.active_bindings.get(event.key)
        if binding is not None and binding.enabled:
            return
        self._to_field()

    def _to_field(self) -> None:
        field = self.query_one("#condition", Input)
        field.cursor_position = len(field.value)
        self.set_focus(field)  # at once, not after a refresh: this key and the next go to it
