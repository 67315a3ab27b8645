"""The keyboard of both step-ins: tab in the order one answers, and typing that finds the editor.

A person who has picked the conclusion and starts typing a condition means the condition
field, wherever the cursor is: on the difference list (whose keys are space, the arrows and
``o``), a picker or the suggestions. Typed there, the characters acted as those widgets'
keys (``o`` popped "the side is set by the cornerstone" once a letter) and the field stayed
empty. So a printable key that nothing on the screen binds moves the cursor to the field and
is typed there; keys that are bound (``space`` ticks, ``o``, ``q``, ``?``) keep their meaning.
"""

from __future__ import annotations

from typing import ClassVar, TypeVar

from textual import events, on
from textual.screen import Screen
from textual.widget import Widget
from textual.widgets import Input

__all__ = ["AnswerScreen"]

ResultT = TypeVar("ResultT")


class AnswerScreen(Screen[ResultT]):
    """A screen answered in the order of ``ANSWER_ORDER`` (widget ids), into ``#condition``."""

    ANSWER_ORDER: ClassVar[tuple[str, ...]] = ()

    @property
    def focus_chain(self) -> list[Widget]:
        # Tab follows the answer, not the layout: the difference list sits in the left column
        # above the tree, and in DOM order tab went from it to the THEN list, not the field.
        rank = {name: i for i, name in enumerate(self.ANSWER_ORDER)}
        return sorted(super().focus_chain, key=lambda w: rank.get(w.id or "", len(rank)))

    # Set by the first key sent on to the field, until the cursor goes elsewhere: keys typed
    # fast (or pasted) were already on their way to the list when the field took the cursor,
    # and the list took its own space and ``o`` out of the condition.
    _typing = False

    def on_key(self, event: events.Key) -> None:
        if isinstance(self.focused, Input) and not self._typing:
            return
        if not event.is_printable or event.character is None:
            self._typing = False  # an arrow, tab, enter: the person does something else
            return
        binding = self.active_bindings.get(event.key)
        if not self._typing and (event.character == " " or (binding is not None and binding.enabled)):
            return
        self._typing = True
        field = self.query_one("#condition", Input)
        field.focus()
        field.cursor_position = len(field.value)
        field.insert_text_at_cursor(event.character)
        event.stop()
        event.prevent_default()

    @on(events.DescendantFocus)
    def _cursor_moved(self, event: events.DescendantFocus) -> None:
        if not isinstance(event.widget, Input):
            self._typing = False
