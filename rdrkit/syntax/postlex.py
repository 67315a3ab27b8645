"""The postlexer: indentation levels, wrapped lines, and the record of comments and blank lines.

lark's lexer gives one ``_NL`` token per line end, carrying any comment lines, blank lines and
the next line's indentation. This module turns those into ``_INDENT``/``_DEDENT`` tokens,
drops the ``_NL`` after a line that ends in ``AND``, ``OR``, ``NOT``, ``(`` or ``:`` (the
paper wraps rules that way, whatever the next line's indentation), and records every comment
and blank line in a ``SourceLines`` so the transformer can attach them to the syntax they
belong to.
"""

from __future__ import annotations

from array import array
from bisect import bisect_left, bisect_right
from collections.abc import Iterator

from lark import Token

from rdrkit.conditions import Span
from rdrkit.errors import RdrSyntaxError, SourceLocation
from rdrkit.syntax.build_conditions import MAX_CONDITION_DEPTH, deep_error, token_span

__all__ = ["SourceLines", "Postlexer", "CONTINUES", "MAX_OPEN"]

# A line ending in one of these continues on the next line (the _NL is dropped).
CONTINUES = frozenset({"_AND", "_OR", "NOT", "LPAR", "COLON"})
# The parser holds every "(" and NOT whose operand is not complete: a line of a million of them
# would cost hundreds of bytes each before the condition's depth is checked (when its innermost
# part is reduced). Past this many open at once, the line is refused at the one that passes it.
MAX_OPEN = 4 * MAX_CONDITION_DEPTH
# Tokens that open a level, and those that close one or complete an operand (and so every
# NOT directly before it): the latter only matter while something is open.
_OPENING = frozenset({"LPAR", "NOT"})
_CLOSING = frozenset({"NAME", "NUMBER", "COMPARISON", "TRUE", "FALSE", "RPAR"})


class SourceLines:
    """What one parse saw besides tokens: comments, blank lines, and the lines that hold code.

    Lines only grow during a parse, so every list here is sorted and searched by bisection.
    Line numbers are kept in typed arrays (8 bytes a line, not the 36 of an ``int`` in a list):
    a file of a million blank or comment lines must not cost gigabytes to parse.
    """

    def __init__(self, source: str, text: str) -> None:
        self.source = source
        self.text = text
        self.code_lines = array("q")
        self.blank_lines = array("q")
        self.comment_lines = array("q")
        self.comment_texts: list[str] = []
        self.comment_own = bytearray()  # 1: a line of its own; 0: after code

    def code(self, line: int) -> None:
        if not self.code_lines or self.code_lines[-1] != line:
            self.code_lines.append(line)

    def comment(self, line: int, text: str, own_line: bool) -> None:
        self.comment_lines.append(line)
        self.comment_texts.append(text.rstrip())
        self.comment_own.append(own_line)

    def previous_code_line(self, line: int) -> int:
        """The last line before ``line`` that holds code (0 when there is none)."""
        i = bisect_left(self.code_lines, line)
        return self.code_lines[i - 1] if i else 0

    def comments_between(self, first: int, last: int, trailing_on: int = 0) -> tuple[list[str], str | None]:
        """The comments on lines ``first``..``last`` inclusive, as (the texts of all but one, in
        order; the text of the comment after code at the end of line ``trailing_on``, or None).

        Built from slices of the stored texts, never a tuple per comment: a run of a million
        comment lines before one rule must stay cheap.
        """
        lo = bisect_left(self.comment_lines, first)
        hi = bisect_right(self.comment_lines, last)
        texts = self.comment_texts
        if trailing_on:
            i = bisect_left(self.comment_lines, trailing_on, lo, hi)
            if i < hi and self.comment_lines[i] == trailing_on and not self.comment_own[i]:
                return texts[lo:i] + texts[i + 1 : hi], texts[i]
        return texts[lo:hi], None

    def blank_between(self, first: int, last: int) -> bool:
        """Whether a blank line lies on lines ``first``..``last`` inclusive."""
        i = bisect_left(self.blank_lines, first)
        return i < len(self.blank_lines) and self.blank_lines[i] <= last

    def line_text(self, line: int) -> str:
        start = 0
        for _ in range(line - 1):
            start = self.text.find("\n", start) + 1
            if start == 0:
                return ""
        end = self.text.find("\n", start)
        return self.text[start:] if end < 0 else self.text[start:end]

    def error_at(self, message: str, span: Span, hint: str | None = None) -> RdrSyntaxError:
        """``error`` at ``span`` (its end column when it ends on its first line)."""
        end = span.end_column if span.end_line == span.line else None
        return self.error(message, span.line, span.column, end, hint)

    def error(
        self, message: str, line: int, column: int, end_column: int | None = None, hint: str | None = None
    ) -> RdrSyntaxError:
        location = SourceLocation(self.source, line, column, line, end_column)
        return RdrSyntaxError(message, location, self.line_text(line), hint)


class _Nesting:
    """How many "(" and NOT are open (a lower bound of the depth the condition will have)."""

    def __init__(self) -> None:
        self.open = 0
        self.nots = 0  # NOTs waiting for their operand, at the current parenthesis level
        self.outer: list[int] = []  # the same, for each enclosing open "("

    def count(self, kind: str) -> int:
        """Account for one token (an _OPENING or _CLOSING kind); return how many are open after it.

        Every condition closes what it opens unless it is a syntax error, which ends the parse:
        so the count starts at 0 for each rule without being reset.
        """
        if kind == "NOT":
            self.nots += 1
            self.open += 1
        elif kind == "LPAR":
            self.outer.append(self.nots)
            self.nots = 0
            self.open += 1
        else:
            if kind == "RPAR" and self.outer:
                self.open -= 1 + self.nots  # a NOT left open inside is a syntax error anyway
                self.nots = self.outer.pop()
            self.open -= self.nots  # an operand completes the NOTs before it
            self.nots = 0
        return self.open


def _token(kind: str, like: Token, line: int, column: int) -> Token:
    return Token(kind, "", like.end_pos, line, column, line, column, like.end_pos)


class Postlexer:
    """lark postlexer for ``.rdr``: see the module docstring. One instance per parser.

    ``lines`` and ``whole_file`` are set before each parse (under the parser's lock).
    """

    always_accept = ("_NL",)

    def __init__(self) -> None:
        self.lines = SourceLines("<string>", "")
        self.whole_file = True

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        lines = self.lines
        levels = [0]
        indent_char = ""
        indent_line = 0
        prev: Token | None = None
        last: Token | None = None
        code_lines = lines.code_lines
        line_start = True  # the next token is the first of its line
        nesting = _Nesting()
        for tok in stream:
            last = tok
            if tok.type != "_NL":
                if line_start:
                    if prev is None and self.whole_file and tok.column != 1:
                        raise lines.error(
                            "the first line must not be indented",
                            tok.line or 0,
                            1,
                            tok.column,
                            hint="the root rule (and the header) start in column 1",
                        )
                    code_lines.append(tok.line or 0)  # rdrkit's lexer sets every position
                    line_start = False
                prev = tok
                yield tok
                kind = tok.type
                opens = kind in _OPENING or (nesting.open and kind in _CLOSING)
                if opens and nesting.count(kind) > MAX_OPEN:
                    raise deep_error(lines.error_at, token_span(tok))
                continue
            line_start = True
            indent = self._record(tok, prev)
            if not self.whole_file or (prev is not None and prev.type in CONTINUES):
                continue  # a wrapped line: its indentation means nothing
            line = tok.end_line or 0
            if indent:
                used = "\t" if indent[0] == "\t" else " "
                other = " " if used == "\t" else "\t"
                if other in indent:
                    col = indent.index(other) + 1
                    raise lines.error(
                        "this indentation mixes tabs and spaces",
                        line,
                        col,
                        col + 1,
                        hint="indent with spaces only (two per level is the canonical layout)",
                    )
                if not indent_char:
                    indent_char, indent_line = used, line
                elif used != indent_char:
                    raise lines.error(
                        f"this line is indented with {'tabs' if used == chr(9) else 'spaces'} but "
                        f"line {indent_line} is indented with {'tabs' if indent_char == chr(9) else 'spaces'}",
                        line,
                        1,
                        len(indent) + 1,
                        hint="do not mix tabs and spaces; indent with spaces only",
                    )
            if prev is None:
                yield tok
                if indent:
                    raise lines.error(
                        "the first line must not be indented",
                        line,
                        1,
                        len(indent) + 1,
                        hint="the root rule (and the header) start in column 1",
                    )
                continue
            yield tok
            width = len(indent)
            if width > levels[-1]:
                levels.append(width)
                yield _token("_INDENT", tok, line, width + 1)
                continue
            if width < levels[-1] and width not in levels:
                below = max(w for w in levels if w < width)
                above = min(w for w in levels if w > width)
                raise lines.error(
                    f"this line is indented by {width}, which matches no open level "
                    f"(the nearest are {below} and {above})",
                    line,
                    1,
                    width + 1,
                    hint="indent a child exactly one level deeper than its parent, "
                    "and a FALSE child at the same depth as the TRUE child before it",
                )
            while width < levels[-1]:
                levels.pop()
                yield _token("_DEDENT", tok, line, width + 1)
        if last is not None:
            for _ in levels[1:]:
                yield _token("_DEDENT", last, last.end_line or 0, 1)

    def _record(self, tok: Token, prev: Token | None) -> str:
        """Record the comments and blank lines inside one ``_NL``; return the next indentation.

        Walks the token line by line (no ``split``): a run of a million blank lines makes no
        list of a million strings.
        """
        lines = self.lines
        value: str = tok.value
        own = prev is None or prev.line != tok.line
        line = tok.line or 0
        start = 0
        while (end := value.find("\n", start)) >= 0:
            hash_at = value.find("#", start, end)
            if hash_at >= 0:  # the grammar's _NL: a line is spaces, then a comment or nothing
                lines.comment(line, value[hash_at + 1 : end], own_line=own)
            elif own:
                lines.blank_lines.append(line)
            own = True  # every line after the first stands on its own
            line += 1
            start = end + 1
        return value[start:]
