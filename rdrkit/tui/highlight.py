"""Syntax colouring of ``.rdr`` conditions, for the condition editor."""

from __future__ import annotations

import re

from rich.highlighter import Highlighter
from rich.text import Text

__all__ = ["RdrHighlighter"]

# Later patterns win where they overlap (numbers inside a feature name are re-coloured green).
_PATTERNS: tuple[tuple[re.Pattern[str], str], ...] = (
    (re.compile(r"(?<![\w-])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"), "cyan"),
    (re.compile(r"\b[a-z][a-z0-9_]*(?:-[a-z0-9_]+)*"), "green"),
    (re.compile(r"\b(?:IF|AND|OR|NOT|TRUE|FALSE)\b"), "bold magenta"),
    (re.compile(r"<=|>=|==|!=|<|>"), "bold yellow"),
    (re.compile(r"#.*$"), "dim italic"),
)


class RdrHighlighter(Highlighter):
    """Keywords, operators, numbers, feature names and comments of the ``.rdr`` language."""

    def highlight(self, text: Text) -> None:
        plain = text.plain
        for pattern, style in _PATTERNS:
            for m in pattern.finditer(plain):
                text.stylize(style, m.start(), m.end())
