"""A text field whose footer says what still works while it has the focus.

In a field, ``q`` and ``?`` are letters, not Quit and Help (the app hides those two then),
so the field offers its own ``ctrl+c`` Quit and ``f1`` Help, shown in the footer.
"""

from __future__ import annotations

from textual.binding import Binding
from textual.widgets import Input

__all__ = ["TextInput"]


class TextInput(Input):
    BINDINGS = [
        Binding("ctrl+c", "app.quit_typing", "Quit", key_display="^c"),
        Binding("f1", "app.help_typing", "Help"),
    ]
