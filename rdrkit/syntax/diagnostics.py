"""Turning lark's parse errors into located, readable ``RdrSyntaxError``s, and showing them.

lark reports terminals by their grammar names (``_NL``, ``CWORD``); users see words ("the end
of the line", "a conclusion"). Common slips get a hint: ``=>`` for ``>=``, a missing
conclusion, a placeholder as the root, a second root, Python code where a condition goes.
"""

from __future__ import annotations

import re
from functools import cache
from typing import Any

from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from rdrkit.errors import RdrSyntaxError, SourceLocation, caret_line
from rdrkit.syntax import terminals
from rdrkit.syntax.hints import Slip, hint_for
from rdrkit.syntax.postlex import SourceLines

__all__ = ["diagnose", "render_syntax_error", "words", "expected_words"]

# How messages name the terminals that are not a literal word or sign of the grammar (those,
# such as IF, @title or ':', are named by what they are: see ``words``).
_DESCRIBED = {
    "NO_TRUE_NODE": "NO TRUE NODE",
    "NO_FALSE_NODE": "NO FALSE NODE",
    "NAME": "a feature name",
    "CONCLUSION": "a conclusion (upper-case words such as GO LEFT)",
    "COMPARISON": "a comparison such as velocity > 0",
    "IN_OP": "in {...} or not in {...}",
    "NUMBER": "a number",
    "COMPARE_OP": "a comparison (<, <=, >, >=, ==, !=)",
    "STRING": 'a quoted string ("...")',
    "ENV_ID": "an environment id such as rdrkit/MountainCar-v0",
    "BARE": "a value",
    "_NL": "the end of the line",
    "_INDENT": "an indented line",
    "_DEDENT": "a less indented line",
    "$END": "the end of the file",
}
_CONDITION_START = {"NAME", "NUMBER", "LPAR", "NOT", "TRUE", "FALSE", "COMPARISON"}


@cache
def words() -> dict[str, str]:
    """Terminal name -> how a message names it, in the order messages list them."""
    named = dict(terminals.keywords())
    ends = ("_NL", "_INDENT", "_DEDENT", "$END")
    named.update((k, v) for k, v in _DESCRIBED.items() if k not in ends)
    named.update((name, f"'{terminals.literal(name)}'") for name in terminals.punctuation())
    named.update((k, _DESCRIBED[k]) for k in ends)
    named.update(terminals.header_keys())
    named.update(terminals.meta_keys())
    return named


def expected_words(names: set[str] | frozenset[str]) -> str:
    """``names`` (lark terminal names) as an English list, never lark's internal names."""
    names = set(names)
    # A quoted conclusion is a conclusion, and "in {...}" a comparison, to the reader: the
    # longer descriptions of CONCLUSION and COMPARE_OP name them.
    if "CONCLUSION" in names:
        names.discard("STRING")
    if "COMPARE_OP" in names:
        names.discard("IN_OP")
    listed: list[str] = []
    if _CONDITION_START - {"COMPARISON"} <= names:
        names -= _CONDITION_START
        listed.append("a condition (a feature, a number, TRUE, FALSE, NOT or '(')")
    header = set(terminals.header_keys())
    if len(names & header) > 2:
        names -= header
        listed.append("a header line (@title, @env, @feature, @conclusion, ...)")
    named = words()
    order = list(named)
    for name in sorted(names, key=lambda n: order.index(n) if n in order else len(order)):
        listed.append(named.get(name, name.strip("_").lower().replace("_", " ")))
    if not listed:
        return "nothing more"
    return listed[0] if len(listed) == 1 else ", ".join(listed[:-1]) + " or " + listed[-1]


_FOUND = {"_NL": "end of line", "$END": "end of file", "_INDENT": "indentation", "_DEDENT": "dedent"}


def _found(err: UnexpectedInput, line_text: str, column: int) -> str:
    if isinstance(err, UnexpectedToken) and err.token.type in _FOUND:
        return _FOUND[err.token.type]
    if isinstance(err, UnexpectedCharacters) and not err.char.isprintable():
        return f"character {err.char!r}" if err.char != "\x00" else "NUL byte"
    piece = re.match(r"\S{1,24}", line_text[column - 1 :])
    return repr(piece.group(0)) if piece else "a space"


def _state_expects(err: UnexpectedInput) -> set[str] | None:
    """The terminals the parser would take where a lexer error happened (lark's own list also
    holds the terminals every state's lexer accepts, such as the line end)."""
    state: Any = getattr(err, "state", None)
    try:
        actions = state.parse_conf.parse_table.states[state.position]
    except AttributeError:
        return None
    return {name for name in actions if name.isupper() or name.startswith("$")}


def _bad_meta_line(lines: SourceLines, line: int, line_text: str) -> RdrSyntaxError | None:
    """What is wrong with a malformed ``@cornerstone``/``@added`` line, or None if not one."""
    body = line_text.lstrip(" \t")
    indent = len(line_text) - len(body)
    if body.startswith("@cornerstone"):
        from rdrkit.syntax.parser import parse_case

        rest = body[len("@cornerstone") :]
        try:
            parse_case(rest, lines.source)
        except RdrSyntaxError as inner:
            column = indent + len("@cornerstone") + inner.location.column
            end = inner.location.end_column
            message = inner.message.replace("end of file", "end of line").replace(
                "the end of the file", "the end of the line"
            )
            return RdrSyntaxError(
                f"in @cornerstone: {message}",
                _location(
                    lines.source, line, column, None if end is None else end + column - inner.location.column
                ),
                line_text,
                inner.hint or "a cornerstone is written @cornerstone name=value, name=value",
            )
        return None
    if body.startswith("@added"):
        pair = re.compile(rf"[ \t]+(?:{terminals.provenance_pair()})")
        pos = len("@added")
        while (m := pair.match(body, pos)) is not None:
            pos = m.end()
        if not body[pos:].strip() or body[pos:].lstrip().startswith("#"):
            return None
        return RdrSyntaxError(
            'in @added: expected key=value pairs (by=..., at=..., episode=..., step=..., note="...")',
            _location(
                lines.source, line, indent + pos + 1 + (len(body[pos:]) - len(body[pos:].lstrip())), None
            ),
            line_text,
            'write values with spaces or quotes inside "..."',
        )
    return None


def diagnose(err: UnexpectedInput, lines: SourceLines, start: str = "start") -> RdrSyntaxError:
    """The located ``RdrSyntaxError`` for a lark error raised while parsing ``lines.text``."""
    expected = _state_expects(err)
    if isinstance(err, UnexpectedToken):
        if expected is None:
            expected = set(err.expected) - {"WS"}
        tok = err.token
        line, column = tok.line or 1, tok.column or 1
        end = tok.end_column if tok.end_line == tok.line and tok.type not in ("_NL",) else None
        if tok.type == "$END":
            line, column, end = _end_of_text(lines.text)
    elif isinstance(err, UnexpectedCharacters):
        if expected is None:
            expected = set(err.allowed or ()) - {"WS"}
        line, column, end = err.line, err.column, None
    else:  # UnexpectedEOF and friends
        expected = expected or set(getattr(err, "expected", ()) or ())
        line, column, end = _end_of_text(lines.text)
    line_text = lines.line_text(line)
    wrapped = False
    past_end = False
    if isinstance(err, UnexpectedToken) and err.token.type in _FOUND and not line_text.strip():
        # A line end, a dedent or the end of the file past the last code line: the error is
        # about that line (a rule cut short), so point at its end and show it. (A dedent there
        # is the one the postlexer makes at the end of the file: the file ends.)
        past_end = err.token.type == "_DEDENT"
        code = lines.previous_code_line(line + 1)
        if code:
            line, line_text = code, lines.line_text(code)
            column, end = len(line_text.rstrip()) + 1, None
            wrapped = line_text.split("#", 1)[0].rstrip().endswith(":")
    if start == "start":
        meta = _bad_meta_line(lines, line, line_text)
        if meta is not None:
            return meta
    # The entry points share the condition grammar's states, so each sees the others' followers.
    if start == "start":
        if "CONCLUSION" in expected:
            expected.discard("$END")
        if line_text.lstrip().startswith("IF"):  # what follows a header line's conclusion
            expected -= {"ARROW", "STRING"}
    else:
        expected -= {"CONCLUSION", "COLON", "_NL"}
    open_parens = line_text[: column - 1].count("(") - line_text[: column - 1].count(")")
    if open_parens <= 0:
        expected.discard("RPAR")  # LALR merges states: ')' may be listed where none is open
    if not line_text[: column - 1].strip():
        expected.discard("_NL")  # at the start of a line, "the end of the line" helps nobody
    token = err.token if isinstance(err, UnexpectedToken) else None
    slip = Slip(
        line_text,
        column,
        frozenset(expected),
        token.type if token is not None else None,
        str(token.value) if token is not None else "",
        wrapped,
    )
    message, hint = hint_for(slip)
    found = "end of file" if past_end else _found(err, line_text, column)
    if message is None:
        message = f"unexpected {found}"
    if expected:
        message += f": expected {expected_words(expected)}"
    return RdrSyntaxError(message, _location(lines.source, line, column, end), line_text, hint)


def _location(source: str, line: int, column: int, end: int | None) -> SourceLocation:
    return SourceLocation(source, line, column, line, end)


def _end_of_text(text: str) -> tuple[int, int, None]:
    body = text.rstrip("\n")
    line = body.count("\n") + 1
    return line, len(body) - (body.rfind("\n") + 1) + 1, None


_WINDOW = 100


def render_syntax_error(err: RdrSyntaxError, *, color: bool = False) -> str:
    """``FILE:LINE:COL: message``, the source line, a caret under the place, and the hint."""
    loc = err.location
    text, column = err.source_line, loc.column
    end = loc.end_column
    if len(text) > _WINDOW:  # a megabyte line: show the part around the error
        lo = max(0, column - 1 - _WINDOW // 2)
        text = (
            ("..." if lo else "")
            + text[lo : lo + _WINDOW]
            + ("..." if lo + _WINDOW < len(err.source_line) else "")
        )
        shift = lo - (3 if lo else 0)
        column -= shift
        end = None if end is None else end - shift
    text = "".join(ch if ch.isprintable() or ch == "\t" else "\ufffd" for ch in text)
    bold, red, cyan, reset = ("\x1b[1m", "\x1b[31m", "\x1b[36m", "\x1b[0m") if color else ("", "", "", "")
    out = [f"{bold}{loc}: {err.message}{reset}"]
    if text.strip():
        out.append("  " + text)
        out.append("  " + red + caret_line(text, column, end) + reset)
    if err.hint:
        out.append(f"{cyan}hint: {err.hint}{reset}")
    return "\n".join(out)
