"""``.rdr`` in colour on a terminal: rich styles for the highlighting kinds.

``rdrkit show`` and the teaching session's rule views (rdrkit/tui/highlight.py) colour with these, so a rule
looks the same in both and in the docs (the Pygments lexer gives the same kinds).
"""

from __future__ import annotations

from functools import cache

from rich.color import ColorSystem
from rich.style import Style
from rich.text import Text

from rdrkit.highlight.rules import ROOT, Kind, tokenize

__all__ = ["STYLE_OF", "highlighted", "stylize", "ansi", "ansi_styled"]

# The condition editor's colours from before there was a lexer, kept so that its screens read
# the same: keywords magenta, operators yellow, numbers cyan, feature names green.
STYLE_OF: dict[Kind, str] = {
    Kind.KEYWORD: "bold magenta",
    Kind.CONSTANT: "bold magenta",
    Kind.NAME: "green",
    Kind.NUMBER: "cyan",
    Kind.OPERATOR: "bold yellow",
    Kind.CONCLUSION: "bold blue",
    Kind.STRING: "yellow",
    Kind.DIRECTIVE: "magenta",
    Kind.ENV: "underline cyan",
    Kind.PUNCTUATION: "",
    Kind.COMMENT: "dim italic",
    Kind.SPACE: "",
    Kind.ERROR: "bold red",
}


def stylize(text: Text, state: str = ROOT, start: int = 0, end: int | None = None) -> None:
    """Colour ``text[start:end]`` in place as ``.rdr`` (``state="case"`` for a cornerstone case)."""
    plain = text.plain[start:end]
    for a, b, kind in tokenize(plain, state):
        if style := STYLE_OF[kind]:
            text.stylize(style, start + a, start + b)


def highlighted(source: str, state: str = ROOT) -> Text:
    """``source`` as a coloured rich ``Text``."""
    text = Text(source)
    stylize(text, state)
    return text


@cache
def _style(style: str) -> Style:
    return Style.parse(style)


def ansi_styled(text: str, style: str) -> str:
    """``text`` in the rich ``style``, as ANSI escape codes for a 16-colour terminal."""
    return _style(style).render(text, color_system=ColorSystem.STANDARD) if style else text


def ansi(source: str, state: str = ROOT) -> str:
    """``source`` highlighted with ANSI escape codes (what ``rdrkit show`` prints to a terminal).

    Written directly rather than through a rich ``Console``: a tree of thousands of rules is
    thousands of lines, and the console's layout work would cost more than the tree.
    """
    return "".join(ansi_styled(source[a:b], STYLE_OF[kind]) for a, b, kind in tokenize(source, state))
