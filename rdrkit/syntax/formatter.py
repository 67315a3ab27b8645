"""The canonical layout of a knowledge base, and the checked format run that ``rdrkit fmt`` uses.

Canonical: header lines in a fixed order, two-space indentation, one space around operators,
``IF <condition>: <CONCLUSION>`` on one line, a placeholder only where it is needed (``NO TRUE
NODE`` before a FALSE child with no TRUE child; either one where it carries a comment),
comments kept, at most one blank line. Number literals keep their spelling.

Nothing here recurses over nodes: trees may be thousands of levels deep.
"""

from __future__ import annotations

import json
import math
import re
from functools import cache
from typing import Any

from rdrkit.conditions import (
    And,
    Compare,
    Condition,
    Feature,
    FeatureTest,
    Group,
    Member,
    Not,
    Number,
    Or,
    Symbol,
    Truth,
)
from rdrkit.errors import RdrkitError, RdrValueError
from rdrkit.kb import Case, Comments, Header, KnowledgeBase, Node, Provenance

__all__ = [
    "format_kb",
    "format_condition",
    "format_case",
    "format_provenance",
    "format_conclusion",
    "format_checked",
    "count_comments",
    "FormatCheckError",
    "INDENT",
]

INDENT = "  "
_NONE = Comments()
_BARE = re.compile(r'[^\s"#=]+')


@cache
def _terminal(name: str) -> re.Pattern[str]:
    """The grammar's terminal ``name`` (NAME, CONCLUSION), to tell what may be written bare."""
    from rdrkit.syntax import terminals

    return re.compile(terminals.regexp(name))


class FormatCheckError(RdrkitError, RuntimeError):
    """The formatted text would not read back as the same knowledge base: nothing is written."""


# ---- values -----------------------------------------------------------------------------


def _number(value: float) -> str:
    if isinstance(value, bool) or not math.isfinite(value):
        raise RdrValueError(f"cannot write {value!r} as a number in a .rdr file")
    if value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(float(value))


def _string(text: str) -> str:
    return json.dumps(text, ensure_ascii=False)


def _bare_or_string(text: str) -> str:
    return text if _BARE.fullmatch(text) else _string(text)


def _case_value(v: float | bool | str) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        if not _terminal("NAME").fullmatch(v) or v in ("true", "false"):
            raise RdrValueError(f"cannot write {v!r} as a category value in a .rdr file (a lower-case name)")
        return v
    return _number(v)


def format_case(case: Case) -> str:
    """``position=-0.52, velocity=0.0031`` (Booleans ``true``/``false``, categories by name);
    reads back exactly."""
    return ", ".join(f"{k}={_case_value(v)}" for k, v in case.items())


def format_conclusion(label: str) -> str:
    """A conclusion as the language writes it: bare upper-case words (``GO LEFT``) where the
    label is such words, single-spaced; in quotes otherwise (``"Iris-setosa"``, ``"1"``)."""
    if _terminal("CONCLUSION").fullmatch(label) and " ".join(label.split()) == label:
        return label
    return _string(label)  # "" too, which does not read back: format_checked refuses it


def format_provenance(p: Provenance) -> str:
    """``by=sim:MC-FULL at=2026-12-13T10:00:00Z episode=3 step=120`` (the ``@added`` fields)."""
    parts = [f"by={_bare_or_string(p.by)}"]
    if p.at is not None:
        parts.append(f"at={_bare_or_string(p.at)}")
    if p.episode is not None:
        parts.append(f"episode={p.episode}")
    if p.step is not None:
        parts.append(f"step={p.step}")
    if p.note is not None:
        parts.append(f"note={_string(p.note)}")
    return " ".join(parts)


# ---- conditions -------------------------------------------------------------------------


def _operand(o: Feature | Number | Symbol) -> str:
    return o.text or _number(o.value) if isinstance(o, Number) else o.name


def _sub(c: Condition, parent: type) -> str:
    # Parentheses only where the tree needs them (an Or inside an And, an And/Or under NOT, a
    # nested And in an And): the parser keeps the author's own as Group nodes.
    text = format_condition(c)
    if isinstance(c, Or) or (isinstance(c, And) and parent is not Or):
        return f"({text})"
    return text


def format_condition(c: Condition) -> str:
    """A condition in canonical spelling: ``velocity > 0 AND NOT (left OR right)``."""
    if isinstance(c, Compare):
        return f"{_operand(c.left)} {c.op} {_operand(c.right)}"
    if isinstance(c, FeatureTest):
        return c.name
    if isinstance(c, Member):
        items = ", ".join(_operand(i) for i in c.items)
        return f"{c.feature.name} {'not in' if c.negated else 'in'} {{{items}}}"
    if isinstance(c, Truth):
        return "TRUE" if c.value else "FALSE"
    if isinstance(c, Group):
        return f"({format_condition(c.inner)})"
    if isinstance(c, Not):
        return "NOT " + _sub(c.operand, Not)
    if isinstance(c, And):
        return " AND ".join(_sub(o, And) for o in c.operands)
    if isinstance(c, Or):
        return " OR ".join(_sub(o, Or) for o in c.operands)
    raise TypeError(f"not a condition: {c!r}")


# ---- the file ---------------------------------------------------------------------------


def _emit(out: list[str], indent: str, comments: Comments, line: str) -> None:
    if comments.blank_before and out:
        out.append("")
    out.extend(f"{indent}#{text}" for text in comments.leading)
    out.append(line if comments.trailing is None else f"{line}  #{comments.trailing}")


def _header_lines(h: Header) -> list[tuple[str, str]]:
    """(key, text) of each header line, in canonical order."""
    lines: list[tuple[str, str]] = []
    if h.title is not None:
        lines.append(("title", f"@title {_string(h.title)}"))
    if h.description is not None:
        lines.append(("description", f"@description {_string(h.description)}"))
    if h.source is not None:
        lines.append(("source", f"@source {_string(h.source)}"))
    if h.env is not None:
        lines.append(("env", f"@env {h.env}"))
    if h.kind is not None:
        lines.append(("kind", f"@kind {h.kind}"))
    for f in h.features:
        text = f"@feature {f.name} {f.type}"
        if f.low is not None or f.high is not None:
            text += f" [{_number(f.low if f.low is not None else -math.inf)}, {_number(f.high if f.high is not None else math.inf)}]"
        if f.values is not None:
            text += " {" + ", ".join(_number(v) for v in f.values) + "}"
        if f.categories is not None:
            text += " {" + ", ".join(f.categories) + "}"
        if f.bins is not None:
            text += f" bins={f.bins}"
        if f.description is not None:
            text += f" {_string(f.description)}"
        lines.append((f"feature:{f.name}", text))
    for c in h.conclusions:
        text = f"@conclusion {format_conclusion(c.name)}"
        if c.action is not None:
            text += f" -> {c.action}"
        if c.description is not None:
            text += f" {_string(c.description)}"
        lines.append((f"conclusion:{c.name}", text))
    if h.no_advice is not None:
        lines.append(("no-advice", f"@no-advice {format_conclusion(h.no_advice)}"))
    for key, value in h.meta:
        lines.append((f"meta:{key}", f"@meta {key} {_string(value)}"))
    return lines


def _format_header(h: Header, out: list[str]) -> None:
    out.extend(f"#{t}" for t in h.comments.leading)
    comments = dict(h.line_comments)
    for key, text in _header_lines(h):
        _emit(out, "", comments.get(key, _NONE), text)


def format_kb(kb: KnowledgeBase) -> str:
    """The canonical text of ``kb`` (empty for an empty knowledge base with no header)."""
    out: list[str] = []
    _format_header(kb.header, out)
    if kb.root is not None:
        _format_nodes(kb.root, out, kb.header.multiple)
    if kb.trailing_comments:
        if out:
            out.append("")
        out.extend(f"#{t}" for t in kb.trailing_comments)
    return "\n".join(out) + "\n" if out else ""


def _format_nodes(root: Node, out: list[str], multiple: bool = False) -> None:
    # Work items: (depth, node) for a rule, or (depth, slot word, comments) for a placeholder.
    # Under @kind multiple a FALSE slot holds the next sibling: written at the node's own depth.
    stack: list[tuple[Any, ...]] = [(0, root)]
    while stack:
        item = stack.pop()
        indent = INDENT * item[0]
        if len(item) == 3:
            _emit(out, indent, item[2], f"{indent}NO {item[1]} NODE")
            continue
        node = item[1]
        _emit(
            out,
            indent,
            node.comments,
            f"{indent}IF {format_condition(node.condition)}: {format_conclusion(node.conclusion)}",
        )
        inner = indent + INDENT
        if node.cornerstone is not None:
            out.append(f"{inner}@cornerstone {format_case(node.cornerstone)}".rstrip())
        if node.provenance is not None:
            out.append(f"{inner}@added {format_provenance(node.provenance)}")
        depth = item[0] + 1
        if multiple:
            if node.false is not None:
                stack.append((item[0], node.false))
            if node.true is not None:
                stack.append((depth, node.true))
            continue
        write_false = node.false is not None or node.false_comments != _NONE
        write_true = node.true is not None or node.true_comments != _NONE or write_false
        if write_false:
            stack.append(
                (depth, node.false) if node.false is not None else (depth, "FALSE", node.false_comments)
            )
        if write_true:
            stack.append((depth, node.true) if node.true is not None else (depth, "TRUE", node.true_comments))


def count_comments(kb: KnowledgeBase) -> int:
    """How many comments ``kb`` holds (the checked format run compares it with the source's)."""

    def n(c: Comments) -> int:
        return len(c.leading) + (c.trailing is not None)

    total = n(kb.header.comments) + sum(n(c) for _, c in kb.header.line_comments) + len(kb.trailing_comments)
    for _, node in kb.nodes():
        total += n(node.comments) + n(node.true_comments) + n(node.false_comments)
    return total


def format_checked(kb: KnowledgeBase, source_comments: int | None = None) -> str:
    """``format_kb(kb)``, after checking the text reads back as ``kb`` with every comment.

    ``source_comments`` is the number of comments in the text ``kb`` was parsed from (when
    known). Raises ``FormatCheckError`` rather than return a text that would change the tree,
    lose a comment, or format differently a second time.
    """
    from rdrkit.syntax.parser import parse

    text = format_kb(kb)
    have = count_comments(kb)
    if source_comments is not None and have != source_comments:
        raise FormatCheckError(
            f"{kb.source}: {source_comments - have} comment(s) would be lost; not formatting"
        )
    try:
        again = parse(text, kb.source)
    except RdrkitError as err:
        raise FormatCheckError(
            f"{kb.source}: the formatted text would not parse ({err}); not formatting"
        ) from None
    if again != kb:
        raise FormatCheckError(
            f"{kb.source}: the formatted text would read back as a different tree; not formatting"
        )
    if count_comments(again) != have or format_kb(again) != text:
        raise FormatCheckError(f"{kb.source}: formatting is not stable for this file; not formatting")
    return text
