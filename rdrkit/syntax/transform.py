"""The transformer that builds rdrkit's frozen model straight from lark's LALR reductions.

It runs inline (passed to ``Lark(transformer=...)``), so no parse tree is built and nothing
recurses: a node is made when its rule is reduced, after its children. One method per grammar
rule, named as the rule (and as the AST class it builds, in snake case). Comments recorded by
the postlexer are attached here, by line: see ``RdrTransformer._comments``.
"""

from __future__ import annotations

import math
import re
import sys
from dataclasses import dataclass, replace
from functools import cache
from typing import Any

from lark import Token

from rdrkit.conditions import Span
from rdrkit.kb import Case, Comments, Header, KnowledgeBase, Node, Provenance, Value
from rdrkit.syntax import terminals
from rdrkit.syntax.build_conditions import ConditionBuilder, token_span
from rdrkit.syntax.header import (
    Categories,
    HeaderLine,
    build_header,
    categories_of,
    header_line,
    number,
    provenance_from_items,
    quoted_conclusion,
)
from rdrkit.syntax.postlex import SourceLines

__all__ = ["RdrTransformer", "cornerstone_case", "provenance_of"]


@cache
def _case_pair() -> re.Pattern[str]:
    """A name=value pair of a CORNERSTONE_LINE token (whose shape the grammar checked)."""
    return re.compile(rf"({terminals.regexp('NAME')})[ \t]*=[ \t]*([^,\s]+)")


@cache
def _provenance_pair() -> re.Pattern[str]:
    """A key=value pair of a PROVENANCE_LINE token: the grammar's PROVENANCE_PAIR, in groups."""
    name = terminals.regexp("NAME")
    return re.compile(f"({name})=({terminals.provenance_pair()[len(name) + 1 :]})")


@dataclass(slots=True)
class _Conclusion:
    text: str
    span: Span


@dataclass(slots=True)
class _Meta:
    kind: str  # "cornerstone" | "provenance"
    value: Case | Provenance
    line: int
    column: int


@dataclass(slots=True)
class _Placeholder:
    slot: str  # "true" | "false"
    comments: Comments
    line: int
    column: int


@dataclass(slots=True)
class _Body:
    cornerstone: Case | None
    provenance: Provenance | None
    true: Node | None
    false: Node | None
    true_comments: Comments
    false_comments: Comments
    last_meta_line: int


class RdrTransformer(ConditionBuilder):
    """Builds ``KnowledgeBase``/``Node``/conditions/``Case`` values; ``lines`` is set per parse."""

    def __init__(self) -> None:
        self.lines = SourceLines("<string>", "")
        self._depth: dict[int, int] = {}
        self._atoms: dict[str, str | tuple[str, float]] = {}
        self._categories: dict[str, tuple[str, ...]] = {}
        # The header's @kind, known before the first rule is reduced (the header is reduced
        # when the parser meets the root's IF); reset for every parse.
        self.tree_kind: str | None = None

    # ---- helpers ----------------------------------------------------------------------

    def _error(self, message: str, span: Span, hint: str | None = None) -> Exception:
        return self.lines.error_at(message, span, hint)

    def _comments(self, first: int, rule_end: int, last: int) -> Comments:
        """The comments of a piece of syntax on lines ``first``..``last``.

        Comment lines between the previous code line and ``first`` lead it; a comment at the
        end of line ``rule_end`` trails it; comments on its other lines (a wrapped rule's
        inner lines, its @cornerstone/@added lines) are kept as leading comments too.
        """
        lines = self.lines
        prev = lines.previous_code_line(first)
        leading, trailing = lines.comments_between(prev + 1, last, rule_end)
        blank = prev > 0 and lines.blank_between(prev + 1, first - 1)
        if not leading and trailing is None and not blank:
            return _NO_COMMENTS
        return Comments(tuple(leading), trailing, blank)

    # ---- the file ---------------------------------------------------------------------

    def start(self, children: list[Any]) -> KnowledgeBase:
        header, root = children
        lines = self.lines
        last_code = lines.code_lines[-1] if lines.code_lines else 0
        trailing = tuple(lines.comments_between(last_code + 1, 1 << 62)[0])
        return KnowledgeBase(root, header or _NO_HEADER, trailing, lines.source)

    def header(self, children: list[HeaderLine]) -> Header:
        comments = [self._comments(item.line, item.line, item.line) for item in children]
        header = build_header(children, comments, self.lines)
        self._categories = categories_of(header)
        self.tree_kind = header.kind
        return header

    def title(self, c: list[Any]) -> HeaderLine:
        return header_line("title", c, self.lines)

    def description(self, c: list[Any]) -> HeaderLine:
        return header_line("description", c, self.lines)

    def env(self, c: list[Any]) -> HeaderLine:
        return header_line("env", c, self.lines)

    def source(self, c: list[Any]) -> HeaderLine:
        return header_line("source", c, self.lines)

    def kind(self, c: list[Any]) -> HeaderLine:
        return header_line("kind", c, self.lines)

    def feature_spec(self, c: list[Any]) -> HeaderLine:
        return header_line("feature", c, self.lines)

    def conclusion_spec(self, c: list[Any]) -> HeaderLine:
        return header_line("conclusion", c, self.lines)

    def no_advice(self, c: list[Any]) -> HeaderLine:
        return header_line("no-advice", c, self.lines)

    def meta(self, c: list[Any]) -> HeaderLine:
        return header_line("meta", c, self.lines)

    def range(self, c: list[Token]) -> tuple[Token, Token]:
        return (c[1], c[3])

    def values(self, c: list[Any]) -> tuple[float, ...]:
        return tuple(c[1])

    def value_list(self, c: list[Any]) -> list[float]:
        if len(c) == 1:
            return [number(c[0], self.lines)]
        numbers: list[float] = c[0]
        numbers.append(number(c[2], self.lines))
        return numbers

    def categories(self, c: list[Any]) -> Categories:
        return Categories(c[1], c[0])

    def name_list(self, c: list[Any]) -> list[Token]:
        if len(c) == 1:
            return [c[0]]
        names: list[Token] = c[0]
        names.append(c[2])
        return names

    def bins(self, c: list[Token]) -> tuple[Token, Token]:
        return (c[0], c[2])

    # ---- nodes ------------------------------------------------------------------------

    def node(self, c: list[Any]) -> Node:
        if_tok, condition, _colon, conclusion, body = c
        end = conclusion.span.end_line
        last = body.last_meta_line if body is not None and body.last_meta_line else end
        comments = self._comments((if_tok.line or 0), end, last)
        span = Span((if_tok.line or 0), (if_tok.column or 0), end, conclusion.span.end_column)
        if body is None:
            body = _NO_BODY
        return Node(
            condition,
            conclusion.text,
            body.true,
            body.false,
            body.cornerstone,
            body.provenance,
            comments,
            body.true_comments,
            body.false_comments,
            span,
            conclusion.span,
        )

    def body(self, items: list[Any]) -> _Body:
        metas: dict[str, _Meta] = {}
        children: list[Node | _Placeholder] = []
        for item in items:
            if isinstance(item, _Meta):
                if item.kind in metas:
                    raise self.lines.error(
                        f"a rule has one @{_META_WORD[item.kind]} line; this is a second",
                        item.line,
                        item.column,
                    )
                metas[item.kind] = item
            else:
                children.append(item)
        if self.tree_kind == "multiple":
            return self._exceptions(metas, children)
        if len(children) > 2:
            third = children[2]
            if isinstance(third, Node):
                span = third.span or Span(0, 0, 0, 0)  # a parsed node always has its span
                line, column = span.line, span.column
            else:
                line, column = third.line, third.column
            raise self.lines.error(
                "a rule has at most two children (its TRUE child, then its FALSE child); this is a third",
                line,
                column,
                hint="indent this rule under one of the two children above, or move it to a different parent",
            )
        slots: list[Node | None] = [None, None]
        slot_comments = [_NO_COMMENTS, _NO_COMMENTS]
        for i, child in enumerate(children):
            if isinstance(child, _Placeholder):
                want = "true" if i == 0 else "false"
                if child.slot != want:
                    word = "TRUE" if want == "true" else "FALSE"
                    raise self.lines.error(
                        f"NO {child.slot.upper()} NODE stands in the {word} child's place",
                        child.line,
                        child.column,
                        hint=f"children come TRUE first, then FALSE; write NO {word} NODE here",
                    )
                slot_comments[i] = child.comments
            else:
                slots[i] = child
        cornerstone = metas["cornerstone"].value if "cornerstone" in metas else None
        provenance = metas["provenance"].value if "provenance" in metas else None
        last_meta = max((m.line for m in metas.values()), default=0)
        return _Body(
            cornerstone if isinstance(cornerstone, Case) else None,
            provenance if isinstance(provenance, Provenance) else None,
            slots[0],
            slots[1],
            slot_comments[0],
            slot_comments[1],
            last_meta,
        )

    def _exceptions(self, metas: dict[str, _Meta], children: list[Node | _Placeholder]) -> _Body:
        """The body of a rule under ``@kind multiple``: any number of children, all exceptions.

        They are held as a chain (docs/language.md, "Multiple classification"): the first
        child in the TRUE slot, each next one in the FALSE slot of the one before it.
        """
        chain: Node | None = None
        for child in reversed(children):
            if isinstance(child, _Placeholder):
                word = "TRUE" if child.slot == "true" else "FALSE"
                raise self.lines.error(
                    f"NO {word} NODE has no place under @kind multiple: a rule's children are all exceptions",
                    child.line,
                    child.column,
                    hint="delete this line; under @kind multiple children are written one after another",
                )
            chain = child if chain is None else replace(child, false=chain)
        cornerstone = metas["cornerstone"].value if "cornerstone" in metas else None
        provenance = metas["provenance"].value if "provenance" in metas else None
        return _Body(
            cornerstone if isinstance(cornerstone, Case) else None,
            provenance if isinstance(provenance, Provenance) else None,
            chain,
            None,
            _NO_COMMENTS,
            _NO_COMMENTS,
            max((m.line for m in metas.values()), default=0),
        )

    def placeholder(self, c: list[Token]) -> _Placeholder:
        tok = c[0]
        slot = "true" if tok.type == "NO_TRUE_NODE" else "false"
        return _Placeholder(
            slot,
            self._comments((tok.line or 0), (tok.line or 0), (tok.line or 0)),
            (tok.line or 0),
            (tok.column or 0),
        )

    def conclusion(self, c: list[Token]) -> _Conclusion:
        self._depth.clear()  # the rule's condition is complete
        tok = c[0]
        if tok.type == "STRING":
            return _Conclusion(sys.intern(quoted_conclusion(tok, self.lines)), token_span(tok))
        text = tok.value if " " not in tok.value and "\t" not in tok.value else " ".join(tok.value.split())
        return _Conclusion(sys.intern(text), token_span(tok))  # one string per conclusion

    def cornerstone(self, c: list[Token]) -> _Meta:
        tok = c[0]
        line, column = tok.line or 0, tok.column or 0
        return _Meta("cornerstone", cornerstone_case(tok.value, line, column, self.lines), line, column)

    def provenance(self, c: list[Token]) -> _Meta:
        tok = c[0]
        line, column = tok.line or 0, tok.column or 0
        return _Meta("provenance", provenance_of(tok.value, line, column, self.lines), line, column)

    # ---- cases ------------------------------------------------------------------------

    def case(self, c: list[Any]) -> Case:
        items = [x for x in c if not isinstance(x, Token)]
        seen: set[str] = set()
        for name, _value, tok in items:
            if name in seen:
                raise self._error(f"the case gives {name} twice", token_span(tok))
            seen.add(name)
        return Case(tuple((n, v) for n, v, _ in items))

    def case_item(self, c: list[Token]) -> tuple[str, Value, Token]:
        name, _eq, value = c
        if value.type == "NUMBER":
            number = float(value.value)
            if not math.isfinite(number):
                raise self._error(f"the number {value.value} is too large", token_span(value))
            return name.value, number, name
        if value.value in ("true", "false"):
            return name.value, value.value == "true", name
        return name.value, sys.intern(value.value), name  # a category value, by name

    def case_text(self, c: list[Case]) -> Case:
        return c[0]


def cornerstone_case(value: str, line: int, column: int, lines: SourceLines) -> Case:
    """The case of a CORNERSTONE_LINE token (``value``, at ``line``, ``column``)."""
    values: dict[str, Value] = {}
    for m in _case_pair().finditer(value, len("@cornerstone")):
        name, raw = m.group(1, 2)
        if raw == "true" or raw == "false":
            number: Value = raw == "true"
        elif "a" <= raw[0] <= "z":
            number = sys.intern(raw)  # a category value, by name
        else:
            number = float(raw)
            if not math.isfinite(number):
                raise lines.error(f"the number {raw} is too large", line, column + m.start(2))
        if name in values:
            raise lines.error(f"the case gives {name} twice", line, column + m.start(1))
        values[name] = number
    return Case(tuple(values.items()))


def provenance_of(value: str, line: int, column: int, lines: SourceLines) -> Provenance:
    """The provenance of a PROVENANCE_LINE token (``value``, at ``line``, ``column``)."""
    pairs = [
        (m.group(1), column + m.start(1), m.group(2), column + m.start(2))
        for m in _provenance_pair().finditer(value, len("@added"))
    ]
    return provenance_from_items(line, column, pairs, lines)


_NO_COMMENTS = Comments()
_META_WORD = {"cornerstone": "cornerstone", "provenance": "added"}
_NO_HEADER = Header()
_NO_BODY = _Body(None, None, None, None, _NO_COMMENTS, _NO_COMMENTS, 0)
