"""``.rdr`` in colour in the teaching session: every rule, condition and case it shows.

The colours come from the language's one highlighting table (``rdrkit.highlight``), the same
that ``rdrkit show``, the docs and the editor extension use: the rule tree, the rule browser,
the step-in screen (its tree, difference list, editor and suggestions), the edit screen, the
review of changed cornerstones and the breakpoints all draw their ``.rdr`` through here.
"""

from __future__ import annotations

from collections.abc import Mapping

from rich.highlighter import Highlighter
from rich.text import Text

from rdrkit.conditions import Condition
from rdrkit.highlight.terminal import stylize
from rdrkit.kb import Value

__all__ = ["RdrHighlighter", "case_text", "fmt_value", "rdr_text", "rule_line"]


class RdrHighlighter(Highlighter):
    """Keywords, operators, numbers, feature names and comments of the ``.rdr`` language."""

    def highlight(self, text: Text) -> None:
        stylize(text)


def rdr_text(source: str, style: str = "", state: str = "root") -> Text:
    """``source`` (a rule or a condition; a case with ``state="case"``) in colour, with
    ``style`` beneath: it colours what the syntax leaves plain, and dim, bold or a background
    apply to the whole."""
    text = Text(source)
    stylize(text, state)
    if style:
        text.stylize_before(style)
    return text


def rule_line(condition: Condition, conclusion: str, style: str = "") -> Text:
    """``IF condition: CONCLUSION`` as the file writes it (a label that is not bare words in
    quotes), in colour."""
    from rdrkit.syntax import format_condition
    from rdrkit.syntax.formatter import format_conclusion

    return rdr_text(f"IF {format_condition(condition)}: {format_conclusion(conclusion)}", style)


def fmt_value(value: Value | None) -> str:
    """A feature's value to read (six significant digits; a category by its name)."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return value  # a category value, by name
    return f"{value:.6g}"


def case_text(case: Mapping[str, Value], style: str = "") -> Text:
    """``position=-0.52, velocity=0.0031``, coloured as a cornerstone line colours a case."""
    return rdr_text(", ".join(f"{k}={fmt_value(v)}" for k, v in case.items()), style, "case")
