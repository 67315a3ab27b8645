"""The transformer methods that build conditions (``Compare``, ``And``, ``Not`` ...).

A mixin of ``RdrTransformer``: one method per grammar rule, named as the rule and the AST
class. Also ``token_span``/``join_spans``, which the whole transformer uses.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any, TypeVar

from lark import Token

from rdrkit.conditions import (
    FLIPPED_OP,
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
    Span,
    Symbol,
    Truth,
)
from rdrkit.syntax.terminals import lower_keywords

__all__ = ["ConditionBuilder", "MAX_CONDITION_DEPTH", "deep_error", "token_span", "join_spans"]

C = TypeVar("C")

# Conditions deeper than this are refused: nothing real nests so deep, and equality and
# evaluation of conditions recurse.
MAX_CONDITION_DEPTH = 100
# Feature names that a Python user may mean as numbers (float("nan") and float("inf") parse).
NOT_FINITE = _NOT_FINITE = frozenset({"nan", "inf", "infinity"})
# The parts of a COMPARISON token, whose shape the grammar checked.
_COMPARISON = re.compile(r"(\S+?)[ \t]*(<=|>=|==|!=|<|>)[ \t]*(\S+)")


# The nodes that hold conditions (depth 2 or more); the others are leaves (depth 1).
_BRANCHES = frozenset({And, Or, Not, Group})


def deep_error(error: Callable[..., Exception], span: Span) -> Exception:
    """The error for a condition nested past ``MAX_CONDITION_DEPTH``, from ``error(message, span, hint)``."""
    return error(
        f"this condition nests more than {MAX_CONDITION_DEPTH} levels deep",
        span,
        hint="split it into simpler rules; nothing needs that many parentheses",
    )


def _item_text(item: Symbol | Number) -> str:
    return item.name if isinstance(item, Symbol) else item.text


def token_span(tok: Token) -> Span:
    # rdrkit's lexer sets every position of a token (lark types them Optional): ``or 0`` only
    # tells the type checker so, at no cost.
    return Span(tok.line or 0, tok.column or 0, tok.end_line or 0, tok.end_column or 0)


def join_spans(first: Span | None, last: Span | None) -> Span | None:
    if first is None or last is None:
        return first or last
    return Span(first.line, first.column, last.end_line, last.end_column)


class ConditionBuilder:
    """Transformer methods for conditions; the host provides ``_error``, ``_depth`` and ``_atoms``.

    A condition line can be nothing but comparisons (``x<1 AND x<1 AND ...``), so what each
    costs is the parse's memory: ``_depth`` holds only depths a node's type does not tell
    (3 and more), for the nodes not yet inside a parent; ``_atoms`` shares one string and one
    float between the operands spelt the same (``velocity``, ``0.5``) in one parse.
    """

    _depth: dict[int, int]  # id(condition) -> nesting depth (>= 3), for the rule being read
    _categories: dict[str, tuple[str, ...]]  # the header's category features, for the file being read
    _atoms: dict[str, str | tuple[str, float]]  # an operand's text -> the name, or (text, float)

    def _error(self, message: str, span: Span, hint: str | None = None) -> Exception:
        raise NotImplementedError  # pragma: no cover - RdrTransformer locates errors

    def _deep(self, made: C, span: Span | None, parts: tuple[object, ...]) -> C:
        # A part not in _depth is a leaf (depth 1) or a node of leaves (depth 2); each part is
        # in one parent only, so its entry is dropped once the parent is made. ``parts`` is
        # the node's own tuple: passing ``*c`` instead cost 24 bytes an operand at the peak.
        pop = self._depth.pop
        depth = 1 + max(pop(id(p), 2 if p.__class__ in _BRANCHES else 1) for p in parts)
        if depth > MAX_CONDITION_DEPTH and span is not None:
            raise deep_error(self._error, span)
        if depth > 2:
            self._depth[id(made)] = depth
        return made

    def or_(self, c: list[Condition]) -> Or:
        made = Or(tuple(c), join_spans(c[0].span, c[-1].span))
        return self._deep(made, made.span, made.operands)

    def and_(self, c: list[Condition]) -> And:
        made = And(tuple(c), join_spans(c[0].span, c[-1].span))
        return self._deep(made, made.span, made.operands)

    def not_(self, c: list[Any]) -> Not:
        tok, operand = c
        made = Not(operand, join_spans(token_span(tok), operand.span))
        return self._deep(made, made.span, (operand,))

    def group(self, c: list[Any]) -> Group:
        lpar, inner, rpar = c
        made = Group(inner, join_spans(token_span(lpar), token_span(rpar)))
        return self._deep(made, made.span, (inner,))

    def truth(self, c: list[Token]) -> Truth:
        return Truth(c[0].type == "TRUE", token_span(c[0]))

    def _atom(self, text: str, span: Span) -> str | tuple[str, float]:
        """The shared name, or (text, value) of a number, for an operand spelt ``text``.

        Checked once per spelling, the first time: a text that fails stops the parse.
        """
        known = self._atoms.get(text)
        if known is None:
            if text[0].isalpha():
                keyword = lower_keywords().get(text)
                if keyword is not None:
                    raise self._error(
                        f"{text!r} is not a feature name here; keywords are upper case",
                        span,
                        hint=f"write {keyword}",
                    )
                known = text
            else:
                value = float(text)
                if value - value != 0:  # inf or nan: 1e999
                    raise self._error(f"the number {text} is too large", span)
                known = (text, value)
            self._atoms[text] = known
        return known

    def feature_test(self, c: list[Token]) -> FeatureTest:
        return FeatureTest(self._name(c[0]), token_span(c[0]))

    def feature(self, c: list[Token]) -> Feature:
        return Feature(self._name(c[0]), token_span(c[0]))

    def number(self, c: list[Token]) -> Number:
        tok = c[0]
        span = token_span(tok)
        atom = self._atom(tok.value, span)
        assert not isinstance(atom, str)  # a NUMBER token starts with a digit, a sign or "."
        return Number(atom[1], atom[0], span)

    def compare(self, c: list[Token]) -> Compare:
        if len(c) == 1:
            made = self._comparison(c[0])
            if isinstance(made.left, Feature) and isinstance(made.right, Feature):
                return self._two_names(made)
            return made
        left_tok, op, right_tok = c
        left = self.feature([left_tok]) if left_tok.type == "NAME" else self.number([left_tok])
        right = self.feature([right_tok]) if right_tok.type == "NAME" else self.number([right_tok])
        made = Compare(left, op.value, right, join_spans(left.span, right.span))
        if isinstance(left, Feature) and isinstance(right, Feature):
            return self._two_names(made)
        return made

    def _two_names(self, made: Compare) -> Compare:
        """``a op b`` between two names: a category and its value, or two features."""
        left, right = made.left, made.right
        assert isinstance(left, Feature) and isinstance(right, Feature)
        for side in (right, left):
            if side.name in _NOT_FINITE:
                raise self._two_features(left, made.op, right)
        categories = self._categories.get(left.name)
        if categories is None:
            return made
        if made.op not in ("==", "!="):
            raise self._error(
                f"{left.name} is a category; {made.op} compares numbers, and categories have no order",
                made.span or Span(0, 0, 0, 0),
                hint=f"write {left.name} == {right.name}, {left.name} != {right.name} "
                f"or {left.name} in {{{right.name}, ...}}",
            )
        return Compare(left, made.op, Symbol(right.name, right.span), made.span)

    def member(self, c: list[Any]) -> Member:
        name, op, _lbrace, items, rbrace = c
        feature = self.feature([name])
        negated = op.value.startswith("not")
        span = join_spans(feature.span, token_span(rbrace))
        seen: set[str | float] = set()
        for item in items:
            key = item.name if isinstance(item, Symbol) else item.value
            if key in seen:
                raise self._error(
                    f"{_item_text(item)} is in the set twice", item.span or span or Span(0, 0, 0, 0)
                )
            seen.add(key)
        return Member(feature, tuple(items), negated, span)

    def member_list(self, c: list[Any]) -> list[Symbol | Number]:
        if len(c) == 1:
            return [self._member_item(c[0])]
        items: list[Symbol | Number] = c[0]
        items.append(self._member_item(c[2]))
        return items

    def _member_item(self, tok: Token) -> Symbol | Number:
        if tok.type == "NUMBER":
            return self.number([tok])
        return Symbol(self._name(tok), token_span(tok))

    def _comparison(self, tok: Token) -> Compare:
        """The ``Compare`` of one COMPARISON token (``velocity <= 0``, ``1==1``)."""
        m = _COMPARISON.match(tok.value)
        assert m is not None  # the grammar's COMPARISON has this shape
        line, col = tok.line or 0, tok.column or 0
        left, op, right = m.group(1, 2, 3)
        start = col + m.start(3)
        end = start + len(right)
        return Compare(
            self._operand(left, line, col, col + len(left)),
            op,
            self._operand(right, line, start, end),
            Span(line, col, line, end),  # its ints shared with the operands' spans
        )

    def _operand(self, text: str, line: int, column: int, end: int) -> Feature | Number:
        span = Span(line, column, line, end)
        atom = self._atoms.get(text) or self._atom(text, span)
        if isinstance(atom, str):
            return Feature(atom, span)
        return Number(atom[1], atom[0], span)

    def _two_features(self, left: Feature, op: str, right: Feature) -> Exception:
        for side in (right, left):
            if side.name in _NOT_FINITE and side.span is not None:
                return self._error(
                    f"{side.name} is not a number in .rdr (numbers are finite)",
                    side.span,
                    hint=f"compare with a finite number, e.g. {left.name} {op} 0"
                    if side is right
                    else f"compare with a finite number, e.g. {right.name} {FLIPPED_OP[op]} 0",
                )
        return self._error(
            f"{left.name} {op} {right.name} compares two features; a comparison is between a "
            "feature and a number",
            join_spans(left.span, right.span) or Span(0, 0, 0, 0),
            hint=f"write a number on one side, e.g. {left.name} {op} 0",
        )

    def _name(self, tok: Token) -> str:
        return str(self._atom(tok.value, token_span(tok)))

    def condition_text(self, c: list[Condition]) -> Condition:
        self._depth.clear()
        return c[0]
