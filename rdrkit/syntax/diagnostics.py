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
    "IF": "IF",
    "_AND": "AND",
    "_OR": "OR",
    "NOT": "NOT",
    "TRUE": "TRUE",
    "FALSE": "FALSE",
    "NO_TRUE_NODE": "NO TRUE NODE",
    "NO_FALSE_NODE": "NO FALSE NODE",
    "NAME": "a feature name",
    "CONCLUSION": "a conclusion (upper-case words such as GO LEFT)",
    "COMPARISON": "a comparison such as velocity > 0",
    "NUMBER": "a number",
    "COMPARE_OP": "a comparison (<, <=, >, >=, ==, !=)",
    "STRING": 'a quoted string ("...")',
    "ENV_ID": "an environment id such as rdrkit/MountainCar-v0",
    "BARE": "a value",
    "COLON": "':'",
    "COMMA": "','",
    "EQUALS": "'='",
    "ARROW": "'->'",
    "LPAR": "'('",
    "RPAR": "')'",
    "LSQB": "'['",
    "RSQB": "']'",
    "LBRACE": "'{'",
    "RBRACE": "'}'",
    "_NL": "the end of the line",
    "_INDENT": "an indented line",
    "_DEDENT": "a less indented line",
    "$END": "the end of the file",
}
AT_KEYS = {
    "AT_TITLE": "@title",
    "AT_DESCRIPTION": "@description",
    "AT_ENV": "@env",
    "AT_SOURCE": "@source",
    "AT_FEATURE": "@feature",
    "AT_CONCLUSION": "@conclusion",
    "AT_NO_ADVICE": "@no-advice",
    "AT_META": "@meta",
    "AT_CORNERSTONE": "@cornerstone",
    "AT_ADDED": "@added",
}
WORDS.update(AT_KEYS)
_CONDITION_START = {"NAME", "NUMBER", "LPAR", "NOT", "TRUE", "FALSE", "COMPARISON"}
_HEADER_KEYS = {
    "AT_TITLE",
    "AT_DESCRIPTION",
    "AT_ENV",
    "AT_SOURCE",
    "AT_FEATURE",
    "AT_CONCLUSION",
    "AT_NO_ADVICE",
    "AT_META",
}
_KEYWORD_TOKENS = {"IF", "_AND", "_OR", "NOT", "TRUE", "FALSE"}
_LOWER_KEYWORDS = {"and": "AND", "or": "OR", "not": "NOT", "if": "IF", "true": "TRUE", "false": "FALSE"}
_PYTHON = re.compile(r"__|\blambda\b|\bimport\b|\bdef\b|\b[a-z_][\w.]*\(|[a-z)\]]\.[a-z_]|['\[\];]|\*\*")
_STRONG_PYTHON = re.compile(r"__|\blambda\b|\bimport\b|\bdef\b|\b[a-z_][\w.]*\(")
_CONDITION_HINT = (
    "conditions are data, not Python: compare a feature with a number (velocity > 0), "
    "test a Boolean feature by name (left), combine with AND, OR, NOT and parentheses"
)


def expected_words(names: set[str] | frozenset[str]) -> str:
    """``names`` (lark terminal names) as an English list, never lark's internal names."""
    names = set(names)
    words: list[str] = []
    if _CONDITION_START - {"COMPARISON"} <= names:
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


_FOUND = {"_NL": "end of line", "$END": "end of file", "_INDENT": "indentation", "_DEDENT": "dedent"}


def _found(err: UnexpectedInput, line_text: str, column: int) -> str:
    if isinstance(err, UnexpectedToken) and err.token.type in _FOUND:
        return _FOUND[err.token.type]
    if isinstance(err, UnexpectedCharacters) and not err.char.isprintable():
        return f"character {err.char!r}" if err.char != "\x00" else "NUL byte"
    piece = re.match(r"\S{1,24}", line_text[column - 1 :])
    return repr(piece.group(0)) if piece else "a space"


def _hint(
    err: UnexpectedInput, line_text: str, column: int, expected: set[str]
) -> tuple[str | None, str | None]:
    """(a better message, a hint) for the common slips; either may be None."""
    here = line_text[column - 1 :]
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
            return f"unknown line {word}", (
                f"did you mean {guess}?" if guess else "header lines are " + ", ".join(known[:8])
            )
        if word in ("@cornerstone", "@added"):
            return (
                f"{word} belongs under its rule",
                f"write {word} one level deeper than the rule, before its children",
            )
        if column == 1 or kind in AT_KEYS:
            return f"{word} is a header line", "header lines go at the top of the file, before the root rule"
    if kind in ("NO_TRUE_NODE", "NO_FALSE_NODE") and "IF" in expected and "_DEDENT" not in expected:
        return (
            "a placeholder cannot stand here",
            "NO TRUE NODE / NO FALSE NODE hold an empty child slot; the root is a rule such as IF 1==1: EXPLORE",
        )
    if kind == "IF" and expected <= {"$END"}:
        return (
            "a knowledge base has one root rule; this is a second rule at the top level",
            "indent it under the root to make it a child",
        )
    if kind == "_INDENT":
        return (
            "unexpected indentation",
            "only a rule's children (and its @cornerstone/@added lines) are indented, one level deeper than the rule",
        )
    if kind in _KEYWORD_TOKENS and (expected <= {"_NL"} or "CONCLUSION" in expected):
        return None, "a conclusion is upper-case words that are not keywords (IF, AND, OR, NOT, TRUE, FALSE)"
    if _STRONG_PYTHON.search(line_text):
        return None, _CONDITION_HINT
    if "RPAR" in expected and _open_parens(line_text, column) > 0 and kind != "RPAR":
        if kind in ("_NL", "$END", "COLON", "CONCLUSION", "_DEDENT", "_INDENT"):
            return "a '(' is not closed", "add the missing ')'"
    if kind in ("_NL", "$END", "_INDENT", "_DEDENT") and "CONCLUSION" in expected:
        return (
            "this rule has no conclusion",
            "a rule line is IF <condition>: <CONCLUSION>; to continue on the next line, end this one with ':'",
        )
    if kind == "NAME" and token.value in _LOWER_KEYWORDS:
        return None, f"keywords are upper case: write {_LOWER_KEYWORDS[token.value]}"
    if kind == "NAME" and "CONCLUSION" in expected and "COMPARE_OP" not in expected:
        return None, "conclusions are upper-case words (GO RIGHT, TURN LEFT)"
    if kind == "RPAR":
        return "this ')' has no matching '('", None
    if "IF" in expected and kind in ("NAME", "CONCLUSION", "NUMBER"):
        return None, "a rule line starts with IF: IF <condition>: <CONCLUSION>"
    if here[:1] and here[:1] in "-+*/%" and "NUMBER" not in expected:
        return None, "conditions have no arithmetic; compare a feature with a number"
    if here[:1] == "\u00a0":
        return "a non-breaking space", "replace it with an ordinary space"
    if _PYTHON.search(line_text):
        return None, _CONDITION_HINT
    return None, None


def _open_parens(line_text: str, column: int) -> int:
    before = line_text[: column - 1]
    return before.count("(") - before.count(")")


def _state_expects(err: UnexpectedInput) -> set[str] | None:
    """The terminals the parser would take where a lexer error happened (lark's own list also
    holds the terminals every state's lexer accepts, such as the line end)."""
    state = getattr(err, "state", None)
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
        pair = re.compile(r'[ \t]+[a-z][a-z0-9_]*(?:-[a-z0-9_]+)*=(?:"(?:[^"\\\n]|\\.)*"|[^\s"#=]+)')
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
    if _open_parens(line_text, column) <= 0:
        expected.discard("RPAR")  # LALR merges states: ')' may be listed where none is open
    if not line_text[: column - 1].strip():
        expected.discard("_NL")  # at the start of a line, "the end of the line" helps nobody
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
