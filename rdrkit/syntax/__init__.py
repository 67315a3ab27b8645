"""The ``.rdr`` language: parse text into the model, format the model back, explain errors.

``parse``/``parse_file`` read a whole knowledge base, ``parse_condition``/``parse_case`` the
pieces the TUI and the command line read; ``format_kb`` writes the canonical layout and
``format_checked`` refuses to return text that would not read back the same.
``render_syntax_error`` shows an ``RdrSyntaxError`` as ``FILE:LINE:COL: message``, the line,
a caret and a hint. The grammar is ``grammars/rdr.lark``.
"""

from rdrkit.syntax.bundled import BUNDLED, bundled_kb, bundled_path, bundled_text
from rdrkit.syntax.diagnostics import render_syntax_error
from rdrkit.syntax.formatter import (
    FormatCheckError,
    count_comments,
    format_case,
    format_checked,
    format_conclusion,
    format_condition,
    format_kb,
    format_provenance,
)
from rdrkit.syntax.parser import (
    parse,
    parse_case,
    parse_condition,
    parse_counting_comments,
    parse_file,
    source_lines,
)

__all__ = [
    "parse",
    "parse_file",
    "parse_condition",
    "parse_case",
    "parse_counting_comments",
    "source_lines",
    "format_kb",
    "format_condition",
    "format_case",
    "format_conclusion",
    "format_provenance",
    "format_checked",
    "count_comments",
    "FormatCheckError",
    "render_syntax_error",
    "bundled_kb",
    "bundled_path",
    "bundled_text",
    "BUNDLED",
]
