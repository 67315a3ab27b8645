"""Syntax colouring of ``.rdr`` conditions, for the condition editor.

The colours come from the language's one highlighting table (``rdrkit.highlight``), the same
that ``rdrkit show``, the docs and the editor extension use.
"""

from __future__ import annotations

from rich.highlighter import Highlighter
from rich.text import Text

from rdrkit.highlight.terminal import stylize

__all__ = ["RdrHighlighter"]


class RdrHighlighter(Highlighter):
    """Keywords, operators, numbers, feature names and comments of the ``.rdr`` language."""

    def highlight(self, text: Text) -> None:
        stylize(text)
