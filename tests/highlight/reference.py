"""The parser's own token classes, character by character: what highlighting must agree with.

The text is cut by rdrkit's real lexer (``rdrkit.syntax.lexer.RdrLexer``, the one the parser
reads from); each token's terminal gives the class. The four terminals that are whole lines or
comparisons are cut into parts with the grammar's own sub-terminals.
"""

from __future__ import annotations

import re
from pathlib import Path
from types import SimpleNamespace

from rdrkit.highlight.rules import Kind
from rdrkit.syntax.lexer import RdrLexer
from rdrkit.syntax.parser import built_lark
from rdrkit.syntax.terminals import provenance_pair, regexp

ROOT = Path(__file__).resolve().parents[2]

_BY_TERMINAL = {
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
    "ENV_ID": Kind.ENV,
}


def parser_tokens(text: str) -> list[tuple[str, int, int]]:
    """``(terminal, start, end)`` of every token rdrkit's lexer reads in ``text``."""
    lexer = RdrLexer(built_lark().lexer_conf)
    state = SimpleNamespace(text=SimpleNamespace(text=text))
    return [(t.type, t.start_pos, t.end_pos) for t in lexer.lex(state, None)]


def parser_kinds(text: str) -> list[Kind]:
    """The class of every character of ``text`` (``SPACE`` between tokens)."""
    kinds = [Kind.SPACE] * len(text)

    def mark(start: int, end: int, kind: Kind) -> None:
        kinds[start:end] = [kind] * (end - start)

    name, number, op = regexp("NAME"), regexp("NUMBER"), regexp("COMPARE_OP")
    side = f"(?:{number}|{name})"
    for terminal, start, end in parser_tokens(text):
        value = text[start:end]
        if terminal in _BY_TERMINAL:
            mark(start, end, _BY_TERMINAL[terminal])
        elif terminal.startswith("AT_"):
            mark(start, end, Kind.DIRECTIVE)
        elif terminal == "COMPARISON":
            m = re.fullmatch(f"({side})[ \t]*({op})[ \t]*({side})", value)
            assert m is not None, value
            for group in (1, 3):
                whole = re.fullmatch(number, m[group])
                mark(start + m.start(group), start + m.end(group), Kind.NUMBER if whole else Kind.NAME)
            mark(start + m.start(2), start + m.end(2), Kind.OPERATOR)
        elif terminal == "CORNERSTONE_LINE":
            mark(start, start + len("@cornerstone"), Kind.DIRECTIVE)
            pair = f"({name})[ \t]*(=)[ \t]*({number}|{name})"
            for m in re.finditer(pair, value):
                mark(start + m.start(1), start + m.end(1), Kind.NAME)
                mark(start + m.start(2), start + m.end(2), Kind.PUNCTUATION)
                constant = m[3] in ("true", "false")
                named = re.fullmatch(name, m[3]) is not None  # a category value
                kind = Kind.CONSTANT if constant else Kind.NAME if named else Kind.NUMBER
                mark(start + m.start(3), start + m.end(3), kind)
            for m in re.finditer(",", value):
                mark(start + m.start(), start + m.end(), Kind.PUNCTUATION)
        elif terminal == "PROVENANCE_LINE":
            mark(start, start + len("@added"), Kind.DIRECTIVE)
            for m in re.finditer(provenance_pair(), value):
                key = m.group().index("=")
                mark(start + m.start(), start + m.start() + key, Kind.NAME)
                mark(start + m.start() + key, start + m.start() + key + 1, Kind.PUNCTUATION)
                mark(start + m.start() + key + 1, start + m.end(), Kind.STRING)
        elif terminal == "_NL":
            for m in re.finditer(r"#[^\n]*", value):
                mark(start + m.start(), start + m.end(), Kind.COMMENT)
        else:  # the one- and two-sign terminals
            assert not any(ch.isalnum() for ch in value), (terminal, value)
            mark(start, end, Kind.PUNCTUATION)
    return kinds


def samples() -> dict[str, str]:
    """Every bundled knowledge base, every docs example, and the test's every-terminal file."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("rdr_examples", ROOT / "docs" / "hooks" / "rdr_examples.py")
    assert spec is not None and spec.loader is not None
    hook = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hook)
    found = {
        str(p.relative_to(ROOT)): p.read_text(encoding="utf-8")
        for p in sorted((ROOT / "knowledge_bases").rglob("*.rdr"))
    }
    for page in sorted([*(ROOT / "docs").rglob("*.md"), ROOT / "README.md"]):
        for i, (_m, text, _tagged) in enumerate(hook.examples(page.read_text(encoding="utf-8"))):
            found[f"{page.relative_to(ROOT)}#{i + 1}"] = text
    every = ROOT / "editors" / "vscode" / "tests" / "snap" / "every_terminal.rdr"
    found[str(every.relative_to(ROOT))] = every.read_text(encoding="utf-8")
    return found
