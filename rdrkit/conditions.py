"""The condition language of a rule, as frozen values, and its exact evaluation.

A condition is a tree of these nodes. Grammar rule names in ``grammars/rdr.lark`` are the
snake-case of the class names here (``Compare`` <- ``compare``), and so are the methods of
the transformer that builds them.

Evaluation is a pure function of the condition and a case (a mapping from feature name to
a number or a bool). Nothing here, and nothing anywhere in rdrkit, hands rule text to
``eval``/``exec``: rules are data.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Collection, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from rdrkit.errors import CategoryOrderError, MissingFeatureError
from rdrkit.span import Span

__all__ = [
    "Span",
    "Feature",
    "Number",
    "Symbol",
    "Compare",
    "Member",
    "Truth",
    "FeatureTest",
    "Not",
    "And",
    "Or",
    "Group",
    "Condition",
    "Operand",
    "Value",
    "COMPARISON_OPS",
    "FLIPPED_OP",
    "evaluate",
    "features_read",
    "resolve_categories",
    "walk",
]


_NO_SPAN = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Feature:
    """A feature named in a comparison (``velocity`` in ``velocity > 0``)."""

    name: str
    span: Span | None = _NO_SPAN


@dataclass(frozen=True, slots=True)
class Number:
    """A number literal; ``text`` keeps the spelling so formatting does not rewrite it."""

    value: float
    text: str = ""
    span: Span | None = _NO_SPAN

    def __post_init__(self) -> None:
        if not self.text:
            object.__setattr__(self, "text", _number_text(self.value))


@dataclass(frozen=True, slots=True)
class Symbol:
    """A category value named in a condition (``rain`` in ``weather == rain``)."""

    name: str
    span: Span | None = _NO_SPAN


Operand = Feature | Number | Symbol
#: A feature's value in a case: a number, a Boolean, or a category value by name.
Value = float | bool | str

COMPARISON_OPS = ("<", "<=", ">", ">=", "==", "!=")
# ``a OP b`` is the same test as ``b FLIPPED_OP[OP] a``.
FLIPPED_OP = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "==": "==", "!=": "!="}


@dataclass(frozen=True, slots=True)
class Compare:
    """``left op right``: a feature and a number (either side), two numbers (``1==1``), two
    features (``left-distance < right-distance``), or a category feature and one of its values
    (``weather == rain``: ``right`` a ``Symbol``, or a ``Feature`` that names a value of the
    category, which ``evaluate`` reads as one when the case gives the left feature a name).
    """

    left: Operand
    op: str
    right: Operand
    span: Span | None = _NO_SPAN

    @property
    def numeric(self) -> bool:
        """Whether this compares a feature with a number (either side), or two numbers: the
        comparisons ``normalised`` describes (not two features, nor a category and its value)."""
        return isinstance(self.left, Number) or isinstance(self.right, Number)

    def normalised(self) -> tuple[str | None, str, float]:
        """(feature, op, number) with the feature on the left; feature None for ``1==1``.

        Only for a ``numeric`` comparison.
        """
        if isinstance(self.left, Feature) and isinstance(self.right, Number):
            return self.left.name, self.op, self.right.value
        if isinstance(self.right, Feature) and isinstance(self.left, Number):
            return self.right.name, FLIPPED_OP[self.op], self.left.value
        if not (isinstance(self.left, Number) and isinstance(self.right, Number)):
            raise ValueError(f"not a comparison with a number: {self!r}")
        return None, self.op, self.left.value


@dataclass(frozen=True, slots=True)
class Member:
    """``feature in {a, b}`` (``negated``: ``feature not in {a, b}``): one of a set of values.

    ``items`` are category values (``Symbol``) or numbers (``Number``), as written.
    """

    feature: Feature
    items: tuple[Symbol | Number, ...]
    negated: bool = False
    span: Span | None = _NO_SPAN

    def values(self) -> frozenset[str | float]:
        """The set's values: the names of its symbols and the numbers' values."""
        return frozenset(i.name if isinstance(i, Symbol) else i.value for i in self.items)


@dataclass(frozen=True, slots=True)
class Truth:
    """The constants ``TRUE`` and ``FALSE``."""

    value: bool
    span: Span | None = _NO_SPAN


@dataclass(frozen=True, slots=True)
class FeatureTest:
    """A bare feature name: holds when the (Boolean) feature is true."""

    name: str
    span: Span | None = _NO_SPAN


@dataclass(frozen=True, slots=True)
class Not:
    """``NOT operand``."""

    operand: Condition
    span: Span | None = _NO_SPAN


@dataclass(frozen=True, slots=True)
class And:
    """``a AND b AND ...``: two or more operands, kept flat."""

    operands: tuple[Condition, ...]
    span: Span | None = _NO_SPAN


@dataclass(frozen=True, slots=True)
class Or:
    """``a OR b OR ...``: two or more operands, kept flat."""

    operands: tuple[Condition, ...]
    span: Span | None = _NO_SPAN


@dataclass(frozen=True, slots=True)
class Group:
    """A parenthesised condition, kept so that formatting keeps the author's parentheses."""

    inner: Condition
    span: Span | None = _NO_SPAN


Condition = Compare | Member | Truth | FeatureTest | Not | And | Or | Group


def _number_text(value: float) -> str:
    if value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(float(value))


# The comparison operators, as functions: one dict lookup, where a chain of ``if op == ...``
# cost up to six string comparisons a test.
_OPS: dict[str, Callable[[Any, Any], Any]] = {
    "<": operator.lt,
    "<=": operator.le,
    ">": operator.gt,
    ">=": operator.ge,
    "==": operator.eq,
    "!=": operator.ne,
}


def _compare(a: Value, op: str, b: Value) -> bool:
    test = _operator(op)
    if test is None:
        raise ValueError(f"unknown comparison operator {op!r}")
    result: bool = test(a, b)
    return result


def evaluate(condition: Condition, case: Mapping[str, Value]) -> bool:
    """Whether ``condition`` holds on ``case``. Reads only the features it needs.

    The commonest conditions (a comparison, a bare feature, ``AND``/``OR``) are read first and
    inline: ``classify`` calls this once per node on the way down. A feature the case lacks
    is a ``MissingFeatureError``.
    """
    c = condition
    if c.__class__ is Compare:
        left, right = c.left, c.right
        a: Value
        b: Value
        if isinstance(left, Number):
            a = left.value
        else:
            try:
                a = case[left.name]
            except KeyError:
                raise MissingFeatureError(left.name, tuple(case)) from None
        if isinstance(right, Number):
            b = right.value
        else:
            b = _right_value(a, right, case, c.op)
        try:
            test = _OPS.get(c.op)
        except TypeError:  # an unhashable op (a Compare built by hand): unknown, as any other
            test = None
        if test is None:
            raise ValueError(f"unknown comparison operator {c.op!r}")
        try:
            result: bool = test(a, b)
        except TypeError:  # a category value ordered against a number: weather < 3
            raise CategoryOrderError(_name_of(left), c.op) from None
        return result
    if c.__class__ is FeatureTest:
        try:
            value = case[c.name]
        except KeyError:
            raise MissingFeatureError(c.name, tuple(case)) from None
        return bool(value)
    if c.__class__ is And:  # a loop, not all(): no generator a test
        for o in c.operands:  # noqa: SIM110
            if not evaluate(o, case):
                return False
        return True
    if c.__class__ is Or:
        for o in c.operands:  # noqa: SIM110
            if evaluate(o, case):
                return True
        return False
    if c.__class__ is Member:
        return _member(c, case)
    # Groups, negations, constants, and any subclass of the classes above.
    while isinstance(c, Group):
        c = c.inner
    if isinstance(c, Compare):
        left = c.left
        if isinstance(left, Feature):
            left_value: Value = _value(case, left.name)
        else:
            left_value = left.value if isinstance(left, Number) else left.name
        if isinstance(c.right, Number):
            right_value: Value = c.right.value
        else:
            right_value = _right_value(left_value, c.right, case, c.op)
        try:
            return _compare(left_value, c.op, right_value)
        except TypeError:
            raise CategoryOrderError(_name_of(left), c.op) from None
    if isinstance(c, FeatureTest):
        return bool(_value(case, c.name))
    if isinstance(c, Truth):
        return c.value
    if isinstance(c, Not):
        return not evaluate(c.operand, case)
    if isinstance(c, And):  # a loop, not all(): no generator a test
        for o in c.operands:  # noqa: SIM110
            if not evaluate(o, case):
                return False
        return True
    if isinstance(c, Or):
        for o in c.operands:  # noqa: SIM110
            if evaluate(o, case):
                return True
        return False
    if isinstance(c, Member):
        return _member(c, case)
    raise TypeError(f"not a condition: {c!r}")


def _right_value(a: Value, right: Feature | Symbol, case: Mapping[str, Value], op: str) -> Value:
    """The value of a comparison's right-hand name, given the left-hand value ``a``.

    A ``Symbol`` is a category value; so is a ``Feature`` when ``a`` is one (a category is
    compared with one of its values, ``weather == rain``, where the parser did not know
    ``weather`` as a category); otherwise it is the feature's value in the case.
    """
    if right.__class__ is Symbol or a.__class__ is str:
        if op != "==" and op != "!=":
            raise CategoryOrderError(None, op)
        return right.name
    b = _value(case, right.name)
    if b.__class__ is str and op != "==" and op != "!=":
        raise CategoryOrderError(right.name, op)
    return b


def _name_of(o: Operand) -> str | None:
    return o.name if isinstance(o, Feature) else None


def _member(c: Member, case: Mapping[str, Value]) -> bool:
    v = _value(case, c.feature.name)
    for item in c.items:
        if v == (item.name if item.__class__ is Symbol else item.value):  # type: ignore[union-attr]  # a Number when not a Symbol
            return not c.negated
    return c.negated


def _operator(op: str) -> Callable[[Any, Any], Any] | None:
    try:
        return _OPS.get(op)
    except TypeError:  # an unhashable op (a Compare built by hand): unknown, as any other
        return None


def _value(case: Mapping[str, Value], name: str) -> Value:
    try:
        return case[name]
    except KeyError:
        raise MissingFeatureError(name, tuple(case)) from None


def walk(condition: Condition) -> Iterator[Condition]:
    """Every node of a condition, parents before children (iterative: any depth)."""
    stack: list[Condition] = [condition]
    while stack:
        c = stack.pop()
        yield c
        if isinstance(c, (Not,)):
            stack.append(c.operand)
        elif isinstance(c, Group):
            stack.append(c.inner)
        elif isinstance(c, (And, Or)):
            stack.extend(reversed(c.operands))


def features_read(condition: Condition) -> tuple[str, ...]:
    """The feature names a condition mentions, in order of first appearance."""
    c = condition
    if c.__class__ is Compare:  # the commonest condition, without the walk
        left, right = c.left, c.right
        kinds = (left.__class__, right.__class__)
        if kinds == (Feature, Number):
            return (left.name,)  # type: ignore[union-attr]  # a Feature
        if kinds == (Number, Feature):
            return (right.name,)  # type: ignore[union-attr]  # a Feature
        if kinds == (Number, Number):
            return ()
    seen: dict[str, None] = {}
    for c in walk(condition):
        if isinstance(c, FeatureTest):
            seen.setdefault(c.name)
        elif isinstance(c, Compare):
            for side in (c.left, c.right):
                if isinstance(side, Feature):
                    seen.setdefault(side.name)
        elif isinstance(c, Member):
            seen.setdefault(c.feature.name)
    return tuple(seen)


def resolve_categories(condition: Condition, categories: Collection[str]) -> Condition:
    """``condition`` with the right-hand name of each comparison whose left feature is one of
    ``categories`` read as a category value (``Symbol``), as the parser reads it when the
    file's header declares the category; ``condition`` itself when nothing changes.

    For a schema known apart from the text (an environment's, a case's): ``weather == rain``
    parsed without it compares two features.
    """
    if not categories:
        return condition
    c = condition
    if isinstance(c, Compare):
        if isinstance(c.left, Feature) and isinstance(c.right, Feature) and c.left.name in categories:
            return Compare(c.left, c.op, Symbol(c.right.name, c.right.span), c.span)
        return c
    if isinstance(c, Not):
        inner = resolve_categories(c.operand, categories)
        return c if inner is c.operand else Not(inner, c.span)
    if isinstance(c, Group):
        inner = resolve_categories(c.inner, categories)
        return c if inner is c.inner else Group(inner, c.span)
    if isinstance(c, (And, Or)):
        parts = tuple(resolve_categories(o, categories) for o in c.operands)
        if all(a is b for a, b in zip(parts, c.operands, strict=True)):
            return c
        return type(c)(parts, c.span)
    return c
