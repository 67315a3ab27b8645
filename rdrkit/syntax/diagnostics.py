"""Turning lark's parse errors into located, readable ``RdrSyntaxError``s, and showing them.

lark reports terminals by their grammar names (``_NL``, ``CWORD``); users see words ("the end
of the line", "a conclusion"). Common slips get a hint: ``=>`` for ``>=``, a missing
conclusion, a placeholder as the root, a second root, Python code where a condition goes.
"""

from __future__ import annotations

import re

from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from rdrkit.errors import RdrSyntaxError, caret_line, did_you_mean
from rdrkit.syntax.postlex import SourceLines

__all__ = ["diagnose", "render_syntax_error", "WORDS", "AT_KEYS"]

WORDS = {
    "IF": "IF", "_AND": "AND", "_OR": "OR", "NOT": "NOT", "TRUE": "TRUE", "FALSE": "FALSE",
    "NO_TRUE_NODE": "NO TRUE NODE", "NO_FALSE_NODE": "NO FALSE NODE",
    "NAME": "a feature name", "CWORD": "a conclusion (upper-case words such as GO LEFT)",
    "NUMBER": "a number", "COMPARE_OP": "a comparison (<, <=, >, >=, ==, !=)",
    "STRING": 'a quoted string ("...")', "ENV_ID": "an environment id such as rdrkit/MountainCar-v0",
    "BARE": "a value", "COLON": "':'", "COMMA": "','", "EQUALS": "'='", "ARROW": "'->'",
    "LPAR": "'('", "RPAR": "')'", "LSQB": "'['", "RSQB": "']'", "LBRACE": "'{'", "RBRACE": "'}'",
    "_NL": "the end of the line", "_INDENT": "an indented line", "_DEDENT": "a less indented line",
    "$END": "the end of the file",
}
AT_KEYS = {
    "AT_TITLE": "@title", "AT_DESCRIPTION": "@description", "AT_ENV": "@env", "AT_SOURCE": "@source",
    "AT_FEATURE": "@feature", "AT_CONCLUSION": "@conclusion", "AT_NO_ADVICE": "@no-advice",
    "AT_META": "@meta", "AT_CORNERSTONE": "@cornerstone", "AT_ADDED": "@added",
}
WORDS.update(AT_KEYS)
_CONDITION_START = {"NAME", "NUMBER", "LPAR", "NOT", "TRUE", "FALSE"}
_HEADER_KEYS = {"AT_TITLE", "AT_DESCRIPTION", "AT_ENV", "AT_SOURCE", "AT_FEATURE", "AT_CONCLUSION",
                "AT_NO_ADVICE", "AT_META"}
_LOWER_KEYWORDS = {"and": "AND", "or": "OR", "not": "NOT", "if": "IF", "true": "TRUE", "false": "FALSE"}
_PYTHON = re.compile(r"__|\blambda\b|\bimport\b|\bdef\b|[A-Za-z_]\w*\s*\(\s*['\"\w]|[a-z)\]]\.[a-z_]|['\[\];]|\+\+|\*\*")
_CONDITION_HINT = (
    "conditions are data, not Python: compare a feature with a number (velocity > 0), "
    "test a Boolean feature by name (left), combine with AND, OR, NOT and parentheses"
)


def expected_words(names: set[str] | frozenset[str]) -> str:
    """``names`` (lark terminal names) as an English list, never lark's internal names."""
    names = set(names)
    words: list[str] = []
    if _CONDITION_START <= names:
        names -= _CONDITION_START
        words.append("a condition (a feature, a number, TRUE, FALSE, NOT or '(')")
    if len(names & _HEADER_KEYS) > 2:
        names -= _HEADER_KEYS
        words.append("a header line (@title, @env, @feature, @conclusion, ...)")
    order = list(WORDS)
    for name in sorted(names, key=lambda n: order.index(n) if n in order else len(order)):
        words.append(WORDS.get(name, name.strip("_").lower().replace("_", " ")))
    if not words:
        return "nothing more"
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


def _found(err: UnexpectedInput, line_text: str, column: int) -> str:
    if isinstance(err, UnexpectedToken) and err.token.type in ("_NL", "$END", "_INDENT", "_DEDENT"):
        return WORDS[err.token.type]
    if isinstance(err, UnexpectedCharacters) and not err.char.isprintable():
        return f"the character {err.char!r}" if err.char != "\x00" else "a NUL byte"
    piece = re.match(r"\S{1,24}", line_text[column - 1:])
    return repr(piece.group(0)) if piece else "a space"


def _hint(err: UnexpectedInput, line_text: str, column: int, expected: set[str]) -> tuple[str | None, str | None]:
    """(a better message, a hint) for the common slips; either may be None."""
    here = line_text[column - 1:]
    stripped = line_text.strip()
    token = err.token if isinstance(err, UnexpectedToken) else None
    kind = token.type if token is not None else None
    if here.startswith(("=>", "=<")):
        op = ">=" if here.startswith("=>") else "<="
        return None, f"did you mean {op}?"
    if here.startswith("<>"):
        return None, "did you mean !=?"
    if here.startswith("=") and not here.startswith("==") and "COMPARE_OP" in expected:
        return None, "equality is written =="
    if stripped.startswith("@") and kind not in ("_NL", "$END"):
        word = re.match(r"@[\w-]*", stripped).group(0)
        known = list(AT_KEYS.values())
        if word not in known:
            guess = did_you_mean(word, known)
            return f"unknown line {word}", (f"did you mean {guess}?" if guess else "header lines are " + ", ".join(known[:8]))
        if word in ("@cornerstone", "@added"):
            return f"{word} belongs under its rule", f"write {word} one level deeper than the rule, before its children"
        if column == 1 or kind in AT_KEYS:
            return f"{word} is a header line", "header lines go at the top of the file, before the root rule"
    if kind in ("NO_TRUE_NODE", "NO_FALSE_NODE") and "IF" in expected and "_DEDENT" not in expected:
        return "a placeholder cannot stand here", "NO TRUE NODE / NO FALSE NODE hold an empty child slot; the root is a rule such as IF 1==1: EXPLORE"
    if kind == "IF" and expected <= {"$END"}:
        return "a knowledge base has one root rule; this is a second rule at the top level", "indent it under the root to make it a child"
    if kind == "_INDENT":
        return "unexpected indentation", "only a rule's children (and its @cornerstone/@added lines) are indented, one level deeper than the rule"
    if kind in ("_NL", "$END", "_INDENT", "_DEDENT") and "CWORD" in expected:
        if "RPAR" in expected:
            return "a '(' is not closed", "add the missing ')'"
        return "this rule has no conclusion", "a rule line is IF <condition>: <CONCLUSION>; to continue on the next line, end this one with ':'"
    if kind == "NAME" and token.value in _LOWER_KEYWORDS:
        return None, f"keywords are upper case: write {_LOWER_KEYWORDS[token.value]}"
    if kind == "NAME" and expected == {"CWORD"} | (expected & {"CWORD"}):
        return None, "conclusions are upper-case words (GO RIGHT, TURN LEFT)"
    if kind == "RPAR":
        return "this ')' has no matching '('", None
    if "IF" in expected and kind in ("NAME", "CWORD", "NUMBER"):
        return None, "a rule line starts with IF: IF <condition>: <CONCLUSION>"
    if here[:1] in "-+*/%" and "NUMBER" not in expected:
        return None, "conditions have no arithmetic; compare a feature with a number"
    if here[:1] == "\u00a0":
        return "a non-breaking space", "replace it with an ordinary space"
    if _PYTHON.search(line_text):
        return None, _CONDITION_HINT
    return None, None


def diagnose(err: UnexpectedInput, lines: SourceLines, start: str = "start") -> RdrSyntaxError:
    """The located ``RdrSyntaxError`` for a lark error raised while parsing ``lines.text``."""
    if isinstance(err, UnexpectedToken):
        expected = set(err.expected) - {"WS"}
        tok = err.token
        line, column = tok.line or 1, tok.column or 1
        end = tok.end_column if tok.end_line == tok.line and tok.type not in ("_NL",) else None
        if tok.type == "$END":
            line, column, end = _end_of_text(lines.text)
    elif isinstance(err, UnexpectedCharacters):
        expected = set(err.allowed or ()) - {"WS"}
        line, column, end = err.line, err.column, None
    else:  # UnexpectedEOF and friends
        expected = set(getattr(err, "expected", ()) or ())
        line, column, end = _end_of_text(lines.text)
    line_text = lines.line_text(line)
    message, hint = _hint(err, line_text, column, expected)
    found = _found(err, line_text, column)
    if message is None:
        message = f"unexpected {found}"
    if expected:
        message += f": expected {expected_words(expected)}"
    return RdrSyntaxError(message, _location(lines.source, line, column, end), line_text, hint)


def _location(source: str, line: int, column: int, end: int | None):
    from rdrkit.errors import SourceLocation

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
        text = ("..." if lo else "") + text[lo:lo + _WINDOW] + ("..." if lo + _WINDOW < len(err.source_line) else "")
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
