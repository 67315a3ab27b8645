"""What each piece of ``.rdr`` text is, for highlighting: one table made from the grammar's terminals.

The Pygments lexer, the terminal colours of ``rdrkit show`` and the teaching session, and the
TextMate grammar of the editor extension are all made from this table, and the table is made
from the terminals of ``grammars/rdr.lark`` as lark loaded them, in the order the parser's own
lexer tries them (``rdrkit/syntax/lexer.py``): so they cannot drift from the language, and a
terminal the grammar gains without a kind here is an error, not a silent gap.

Highlighting is more tolerant than parsing: text the grammar rejects still gets a kind for
every character (``ERROR`` for one that no terminal matches), so a half-typed condition colours.
Four terminals are lines the parser reads as one token; here they are cut into their parts:
``COMPARISON`` (name or number, operator, name or number), ``@cornerstone`` lines (a case),
``@added`` lines (key=value pairs) and ``_NL`` (line ends with their comments).
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from enum import StrEnum
from functools import cache

__all__ = ["Kind", "Rule", "states", "tokenize", "ROOT"]

ROOT = "root"


class Kind(StrEnum):
    """The classes of ``.rdr`` tokens that highlighting tells apart."""

    KEYWORD = "keyword"  # IF, AND, OR, NOT, NO TRUE NODE, NO FALSE NODE
    CONSTANT = "constant"  # TRUE and FALSE; true and false in a cornerstone case
    NAME = "name"  # a feature name, a feature kind, a metadata key
    NUMBER = "number"
    OPERATOR = "operator"  # < <= == != >= >, in and not in before a {set}
    CONCLUSION = "conclusion"  # GO LEFT, EXPLORE
    STRING = "string"  # "quoted", and the bare values of an @added line
    DIRECTIVE = "directive"  # @title ... @cornerstone, @added
    ENV = "env"  # the environment id after @env
    PUNCTUATION = "punctuation"  # : , = -> ( ) [ ] { }
    COMMENT = "comment"
    SPACE = "space"
    ERROR = "error"  # a character no terminal matches


@dataclass(frozen=True)
class Rule:
    """One alternative of a state: a regular expression (Python's and Oniguruma's syntax alike),
    the kind of what it matches, and the state it enters until the end of the line."""

    pattern: str
    kind: Kind
    enter: str | None = None


# Every terminal of the grammar, by the kind of its text. A terminal missing from both maps is
# an error when the table is built (a new terminal must be given a kind).
KIND_OF: Mapping[str, Kind] = {
    "IF": Kind.KEYWORD,
    "_AND": Kind.KEYWORD,
    "_OR": Kind.KEYWORD,
    "NOT": Kind.KEYWORD,
    "NO_TRUE_NODE": Kind.KEYWORD,
    "NO_FALSE_NODE": Kind.KEYWORD,
    "TRUE": Kind.CONSTANT,
    "FALSE": Kind.CONSTANT,
    "NAME": Kind.NAME,
    "NUMBER": Kind.NUMBER,
    "COMPARE_OP": Kind.OPERATOR,
    "IN_OP": Kind.OPERATOR,
    "CONCLUSION": Kind.CONCLUSION,
    "STRING": Kind.STRING,
    "BARE": Kind.STRING,
    "ENV_ID": Kind.ENV,
    "WS": Kind.SPACE,
}
# Lines the parser reads as one token, highlighted by their parts (see the module docstring).
COMPOSITE = frozenset({"COMPARISON", "CORNERSTONE_LINE", "PROVENANCE_LINE", "_NL"})
# The directives that start a state of their own, to the end of their line.
_LINE_STATES = {"AT_ENV": "env", "CORNERSTONE_LINE": "case", "PROVENANCE_LINE": "provenance"}
_COMMENT = Rule(r"#[^\n]*", Kind.COMMENT)
_SPACES = Rule(r"[ \t]+", Kind.SPACE)
_NEWLINE = Rule(r"\n", Kind.SPACE)


def _kind(name: str, literal: str | None) -> Kind:
    if name.startswith("AT_") or name in _LINE_STATES:
        return Kind.DIRECTIVE
    if name in KIND_OF:
        return KIND_OF[name]
    if literal is not None and not any(ch.isalnum() for ch in literal):
        return Kind.PUNCTUATION
    raise AssertionError(f"terminal {name} of rdr.lark has no highlighting kind (rdrkit/highlight/rules.py)")


@cache
def states() -> Mapping[str, tuple[Rule, ...]]:
    """The highlighting states: ``root``, and the line states ``env``, ``case`` and ``provenance``."""
    from rdrkit.syntax.parser import built_lark
    from rdrkit.syntax.terminals import meta_keys

    terminals = [t for t in built_lark().terminals]
    by_name = {t.name: t for t in terminals}
    word = re.compile(r"[A-Za-z][A-Za-z0-9_-]*\Z")
    # rdrkit/syntax/lexer.py's order: whole-word keywords, then by priority and width.
    keywords = [t for t in terminals if t.pattern.type == "str" and word.match(t.pattern.value)]
    others = [t for t in terminals if t not in keywords and t.name != "ENV_ID"]
    others.sort(key=lambda t: (-t.priority, -t.pattern.max_width, -len(t.pattern.value), t.name))
    root = [
        Rule(re.escape(t.pattern.value) + "(?![A-Za-z0-9_-])", _kind(t.name, t.pattern.value))
        for t in keywords
    ]
    for t in others:
        literal = t.pattern.value if t.pattern.type == "str" else None
        if t.name in _LINE_STATES:
            key = literal if literal is not None else meta_keys()[t.name]
            root.append(Rule(re.escape(key) + r"(?![^\s#])", Kind.DIRECTIVE, _LINE_STATES[t.name]))
        elif t.name == "_NL":
            root += [_COMMENT, _NEWLINE]
        elif t.name not in COMPOSITE:
            root.append(Rule(t.pattern.to_regexp(), _kind(t.name, literal)))
    pattern = {name: by_name[name].pattern.to_regexp() for name in ("NAME", "NUMBER", "STRING", "ENV_ID")}
    pattern["BARE"] = _bare(pattern["NAME"], pattern["STRING"])
    if f"|{pattern['NAME']})(?![A-Za-z0-9_.-])" not in by_name["CORNERSTONE_LINE"].pattern.to_regexp():
        raise AssertionError("a cornerstone value is no longer a number or a name (rdr.lark's CASE_PAIR)")
    line_end = [_SPACES, _COMMENT]
    case = [
        Rule(pattern["NAME"] + r"(?=[ \t]*=)", Kind.NAME),
        Rule("=", Kind.PUNCTUATION),
        Rule(",", Kind.PUNCTUATION),
        Rule(pattern["NUMBER"], Kind.NUMBER),
        Rule(r"(?:false|true)(?![A-Za-z0-9_.-])", Kind.CONSTANT),
        Rule(pattern["NAME"], Kind.NAME),  # a category value, by name
    ]
    provenance = [
        Rule(pattern["NAME"] + "(?==)", Kind.NAME),
        Rule("=", Kind.PUNCTUATION),
        Rule(pattern["STRING"], Kind.STRING),
        Rule(pattern["BARE"], Kind.STRING),
    ]
    return {
        ROOT: tuple(root),
        "env": (*line_end, Rule(pattern["ENV_ID"], Kind.ENV)),
        "case": (*line_end, *case),
        "provenance": (*line_end, *provenance),
    }


def _bare(name: str, string: str) -> str:
    """BARE, the unquoted value of an ``@added`` pair: lark inlines it into PROVENANCE_LINE."""
    from rdrkit.syntax.terminals import provenance_pair

    pair, head = provenance_pair(), f"{name}=(?:{string}|"
    if not (pair.startswith(head) and pair.endswith(")")):
        raise AssertionError(f'PROVENANCE_PAIR is no longer NAME "=" (STRING | BARE): {pair}')
    return pair[len(head) : -1]


@cache
def _compiled(state: str) -> tuple[re.Pattern[str], tuple[Rule, ...]]:
    rules = states()[state]
    alternatives = "|".join(f"(?P<r{i}>{rule.pattern})" for i, rule in enumerate(rules))
    return re.compile(alternatives), rules


def tokenize(text: str, state: str = ROOT) -> Iterator[tuple[int, int, Kind]]:
    """``(start, end, kind)`` for every piece of ``text``, in order and covering all of it.

    ``state`` is where the first line starts: ``"case"`` reads ``k=v, ...`` as a cornerstone.
    """
    pos, end = 0, len(text)
    while pos < end:
        if text[pos] == "\n":
            state = ROOT
            yield pos, pos + 1, Kind.SPACE
            pos += 1
            continue
        pattern, rules = _compiled(state)
        m = pattern.match(text, pos)
        if m is None or m.end() == pos:
            yield pos, pos + 1, Kind.ERROR
            pos += 1
            continue
        rule = rules[int((m.lastgroup or "r0")[1:])]
        yield pos, m.end(), rule.kind
        pos = m.end()
        if rule.enter is not None:
            state = rule.enter
