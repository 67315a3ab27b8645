"""Better messages and hints for the common slips in ``.rdr`` text.

Each hint rule is one small function from the place of a parse error (a ``Slip``) to a
(message, hint) pair, or None when it does not apply; ``HINT_RULES`` lists them in the order
they are tried, most specific first. Keywords, header keys and metadata keys come from the
grammar (``rdrkit.syntax.terminals``), never from copies.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

from rdrkit.errors import did_you_mean
from rdrkit.syntax import terminals

__all__ = ["Slip", "HINT_RULES", "hint_for", "CONDITION_HINT"]

Result = tuple[str | None, str | None]  # (a better message, a hint); either may be None

_PYTHON = re.compile(r"__|\blambda\b|\bimport\b|\bdef\b|\b[a-z_][\w.]*\(|[a-z)\]]\.[a-z_]|['\[\];]|\*\*")
_STRONG_PYTHON = re.compile(r"__|\blambda\b|\bimport\b|\bdef\b|\b[a-z_][\w.]*\(")
_NOT_FINITE = re.compile(r"[+-]?(?:inf(?:inity)?|nan)\b", re.IGNORECASE)
_LINE_ENDS = ("_NL", "$END", "_INDENT", "_DEDENT")
CONDITION_HINT = (
    "conditions are data, not Python: compare a feature with a number (velocity > 0), "
    "test a Boolean feature by name (left), combine with AND, OR, NOT and parentheses"
)


@dataclass(frozen=True, slots=True)
class Slip:
    """Where a parse error happened: the line, what starts at the error, what was expected."""

    line_text: str
    column: int
    expected: frozenset[str]
    kind: str | None  # the unexpected token's terminal name; None for a lexer error
    value: str  # the unexpected token's text ("" for a lexer error)
    ends_wrapped_line: bool = False  # the previous code line ended in ':' (a wrapped rule)

    @property
    def here(self) -> str:
        return self.line_text[self.column - 1 :]

    @property
    def stripped(self) -> str:
        return self.line_text.strip()

    @property
    def open_parens(self) -> int:
        before = self.line_text[: self.column - 1]
        return before.count("(") - before.count(")")


def _misspelt_operator(s: Slip) -> Result | None:
    if s.here.startswith(("=>", "=<")):
        return None, f"did you mean {'>=' if s.here.startswith('=>') else '<='}?"
    if s.here.startswith("<>"):
        return None, "did you mean !=?"
    if s.here.startswith("=") and not s.here.startswith("==") and "COMPARE_OP" in s.expected:
        return None, "equality is written =="
    return None


def _not_finite(s: Slip) -> Result | None:
    if ("NUMBER" in s.expected or "COMPARISON" in s.expected) and _NOT_FINITE.match(s.here):
        word = _NOT_FINITE.match(s.here).group(0)  # type: ignore[union-attr]  # the if above matched it
        return f"{word} is not a number in .rdr (numbers are finite)", (
            "leave the range out for a feature without bounds"
            if s.stripped.startswith("@")
            else "compare with a finite number, e.g. velocity > 0"
        )
    return None


def _at_line(s: Slip) -> Result | None:
    if not s.stripped.startswith("@") or s.kind in ("_NL", "$END"):
        return None
    word = re.match(r"@[\w-]*", s.stripped).group(0)  # type: ignore[union-attr]  # the line starts with '@', so it matches
    known = terminals.at_keys()
    header = tuple(terminals.header_keys().values())
    if word not in known:
        guess = did_you_mean(word, known)
        return f"unknown line {word}", f"did you mean {guess}?" if guess else "header lines are " + ", ".join(
            header
        )
    if word not in header:
        return (
            f"{word} belongs under its rule",
            f"write {word} one level deeper than the rule, before its children",
        )
    if s.column == 1 or s.kind in terminals.header_keys():
        return f"{word} is a header line", "header lines go at the top of the file, before the root rule"
    return None


def _placeholder_as_root(s: Slip) -> Result | None:
    if s.kind in ("NO_TRUE_NODE", "NO_FALSE_NODE") and "IF" in s.expected and "_DEDENT" not in s.expected:
        return (
            "a placeholder cannot stand here",
            "NO TRUE NODE / NO FALSE NODE hold an empty child slot; the root is a rule such as IF 1==1: EXPLORE",
        )
    return None


def _second_root(s: Slip) -> Result | None:
    if s.kind == "IF" and s.expected <= {"$END"}:
        return (
            "a knowledge base has one root rule; this is a second rule at the top level",
            "indent it under the root to make it a child",
        )
    return None


def _indentation(s: Slip) -> Result | None:
    if s.kind == "_INDENT":
        return (
            "unexpected indentation",
            "only a rule's children (and its @cornerstone/@added lines) are indented, one level deeper than the rule",
        )
    return None


def _keyword_as_conclusion(s: Slip) -> Result | None:
    if s.kind in terminals.keywords() and (s.expected <= {"_NL"} or "CONCLUSION" in s.expected):
        words = ", ".join(terminals.keywords().values())
        return (
            None,
            f'a conclusion is upper-case words that are not keywords ({words}), or a label in quotes ("IF")',
        )
    return None


def _python(s: Slip) -> Result | None:
    if _STRONG_PYTHON.search(s.line_text):
        return None, CONDITION_HINT
    return None


def _unclosed_paren(s: Slip) -> Result | None:
    if "RPAR" in s.expected and s.open_parens > 0 and s.kind in (*_LINE_ENDS, "COLON", "CONCLUSION"):
        return "a '(' is not closed", "add the missing ')'"
    return None


def _no_conclusion(s: Slip) -> Result | None:
    if s.kind not in _LINE_ENDS or "CONCLUSION" not in s.expected:
        return None
    if s.ends_wrapped_line:
        return "this rule has no conclusion", (
            "its line ends in ':', so the conclusion is expected on the next line; "
            "write it after the ':' (IF velocity > 0: GO LEFT)"
        )
    return "this rule has no conclusion", (
        "a rule line is IF <condition>: <CONCLUSION>; to continue on the next line, end this one with ':'"
    )


def _lower_case_word(s: Slip) -> Result | None:
    if s.kind != "NAME":
        return None
    if s.value in terminals.lower_keywords():
        return None, f"keywords are upper case: write {terminals.lower_keywords()[s.value]}"
    if "CONCLUSION" in s.expected and "COMPARE_OP" not in s.expected:
        return (
            None,
            'conclusions are upper-case words (GO RIGHT, TURN LEFT), or any label in quotes ("Iris-setosa")',
        )
    return None


def _unquoted_label(s: Slip) -> Result | None:
    """``IF x: Iris-setosa``: the capital I reads as a conclusion, the rest as a name."""
    if s.kind != "NAME" or s.column < 2 or not s.line_text[s.column - 2].isalnum():
        return None
    start = s.column - 1
    while start > 0 and not s.line_text[start - 1].isspace() and s.line_text[start - 1] != ":":
        start -= 1
    word = s.line_text[start:].split()[0] if s.line_text[start:].split() else s.value
    return (
        f"{word!r} is not a conclusion as it stands",
        f'a conclusion that is not upper-case words is written in quotes: "{word}"',
    )


def _unmatched_paren(s: Slip) -> Result | None:
    return ("this ')' has no matching '('", None) if s.kind == "RPAR" else None


def _rule_without_if(s: Slip) -> Result | None:
    if "IF" in s.expected and s.kind in ("NAME", "CONCLUSION", "NUMBER"):
        return None, "a rule line starts with IF: IF <condition>: <CONCLUSION>"
    return None


def _arithmetic(s: Slip) -> Result | None:
    if s.here[:1] and s.here[:1] in "-+*/%" and "NUMBER" not in s.expected:
        return None, "conditions have no arithmetic; compare a feature with a number"
    return None


def _odd_space(s: Slip) -> Result | None:
    return ("a non-breaking space", "replace it with an ordinary space") if s.here[:1] == "\u00a0" else None


def _python_like(s: Slip) -> Result | None:
    if not s.stripped.startswith("@") and _PYTHON.search(s.line_text):
        return None, CONDITION_HINT
    return None


HINT_RULES: tuple[Callable[[Slip], Result | None], ...] = (
    _misspelt_operator,
    _not_finite,
    _at_line,
    _placeholder_as_root,
    _second_root,
    _indentation,
    _keyword_as_conclusion,
    _python,
    _unclosed_paren,
    _no_conclusion,
    _unquoted_label,
    _lower_case_word,
    _unmatched_paren,
    _rule_without_if,
    _arithmetic,
    _odd_space,
    _python_like,
)


def hint_for(slip: Slip) -> Result:
    """The first hint rule's (message, hint) for ``slip``; (None, None) when none applies."""
    for rule in HINT_RULES:
        found = rule(slip)
        if found is not None:
            return found
    return None, None
