"""A fast lexer for ``.rdr``, built from the terminals of ``grammars/rdr.lark``.

lark's own lexers create and track much per token; a large knowledge base has hundreds of
thousands of tokens, so this one matches each token (with the spaces before it) by one
regular expression made of the grammar's terminal patterns, in lark's order of preference
(priority, then longest pattern), after the keywords (whole words only). The one context the
language needs is the environment id after ``@env``.

Every repeated group of a terminal is matched possessively (``(...)*+``): Python's regular
expressions keep a backtracking record per repetition of a greedy group, hundreds of bytes
each, so a run of a million blank lines (one ``_NL``) or a megabyte conclusion would cost
gigabytes. No terminal of ``rdr.lark`` needs a repeat to give anything back to match: what
follows a repeat can never start with what the repeat consumed (see ``possessive``).
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from lark import Token
from lark.exceptions import UnexpectedCharacters
from lark.lexer import Lexer, PatternStr

if TYPE_CHECKING:
    from lark.common import LexerConf

__all__ = ["RdrLexer", "possessive"]

# Terminals only valid in one context (never in the shared pattern).
_AFTER = {"AT_ENV": "ENV_ID"}
_CONTEXT_ONLY = {"ENV_ID", "BARE"}
_NEWLINE = "_NL"
# A group's closing ")" and its greedy "*" or "+" (not already possessive or lazy).
_GREEDY_GROUP = re.compile(r"(?<!\\)\)([*+])(?![*+?])")


def possessive(regexp: str) -> str:
    """``regexp`` with every repeated group possessive: same matches for rdr.lark's terminals
    (a repeat there is followed by a line end, a space or an operator it cannot contain), and
    memory that does not grow with the number of repetitions."""
    return _GREEDY_GROUP.sub(r")\1+", regexp)


class RdrLexer(Lexer):
    """lark ``Lexer`` interface: ``lex(lexer_state, parser_state)`` yields tokens."""

    __future_interface__ = 2

    def __init__(self, conf: LexerConf) -> None:
        self.conf = conf
        terminals = [t for t in conf.terminals if t.name not in conf.ignore]
        self.terminals_by_name = {t.name: t for t in conf.terminals}
        self.names = frozenset(t.name for t in terminals)
        strings = [t for t in terminals if isinstance(t.pattern, PatternStr)]
        # Keywords (IF, AND, ...) are whole words: never the start of a longer word.
        word = re.compile(r"[A-Za-z][A-Za-z0-9_-]*\Z")
        keywords = [t for t in strings if word.match(t.pattern.value)]
        shared = [t for t in terminals if t.name not in _CONTEXT_ONLY and t not in keywords]
        shared.sort(key=lambda t: (-t.priority, -t.pattern.max_width, -len(t.pattern.value), t.name))
        body = "|".join(
            [f"(?P<{t.name}>{re.escape(t.pattern.value)}(?![A-Za-z0-9_-]))" for t in keywords]
            + [f"(?P<{t.name}>{possessive(t.pattern.to_regexp())})" for t in shared]
        )
        self.pattern = re.compile(rf"[ \t]*(?:{body})")
        self.spaces = re.compile(r"[ \t]*")
        self.context = {
            before: re.compile(
                rf"[ \t]*(?P<{name}>{possessive(self.terminals_by_name[name].pattern.to_regexp())})"
            )
            for before, name in _AFTER.items()
        }

    def lex(self, lexer_state: Any, parser_state: Any) -> Iterator[Token]:
        text = lexer_state.text.text
        end = len(text)
        pattern, context = self.pattern, self.context
        pos, line, line_start = 0, 1, 0
        new = str.__new__
        last = ""
        while pos < end:
            m = (context.get(last) or pattern).match(text, pos)
            if m is None:
                m = pattern.match(text, pos) if last in context else None
            if m is None:
                spaces = self.spaces.match(text, pos)
                at = spaces.end() if spaces is not None else pos
                if at >= end:
                    return
                raise UnexpectedCharacters(  # type: ignore[no-untyped-call]  # lark's exceptions are not annotated
                    text,
                    at,
                    line,
                    at - line_start + 1,
                    allowed=self.names,
                    state=parser_state,
                    terminals_by_name=self.terminals_by_name,
                )
            kind = m.lastgroup or ""  # every alternative is a named group
            start = m.start(kind)
            value = m.group(kind)
            column = start - line_start + 1
            pos = m.end()
            # Token(...) costs three times this; the fields are lark's Token slots.
            tok = new(Token, value)
            tok.value, tok.start_pos, tok.line, tok.column, tok.end_pos = value, start, line, column, pos
            if kind == _NEWLINE:
                line += value.count("\n")
                line_start = start + value.rfind("\n") + 1
                tok.end_column = pos - line_start + 1
            else:
                tok.end_column = column + len(value)
            tok.type = kind
            tok.end_line = line
            last = kind
            yield tok
