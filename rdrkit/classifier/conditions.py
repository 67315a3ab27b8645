"""The one condition compiler: a rule's condition lowered, once, to one form every backend reads.

``lower`` is the only place where rdrkit decides how a compiled condition computes: the
parentheses go, a comparison is normalised with its feature on the left (``3 > x`` is
``x < 3``), a comparison of two numbers and the constants become ``Const``, a bare feature
``f`` becomes ``f != 0`` (what ``bool(f)`` is for numbers, NaN included, and for Booleans
read as True/False or 1.0/0.0), and constants are folded out of NOT, AND and OR. What it
gives (``Lowered``: ``Const``, ``Lit``, ``Pair``, ``Neg``, ``Join``) is read by three
backends, each a plain reading of those five nodes with the operators of ``OPS``:

- ``compile_condition`` (here): a function of a mapping from feature name to value, using
  only Python's operators, which NumPy applies elementwise: given plain values (one case) it
  answers a bool, given arrays (one column per feature) a Boolean array. A constant compiles
  to ``always`` or ``never``, which answer a plain bool whatever they are given, so batch
  callers broadcast them. Both classifiers (``single``, ``batch``) and the agents' NumPy
  engine use it;
- ``rdrkit.classifier.single``: its closures inline a ``Lit``'s operator;
- ``rdrkit.classifier.programs``: postfix programs over a float64 feature vector, for the
  compiled (numba) engine, which cannot call these closures.

A compiled condition gives exactly what ``rdrkit.conditions.evaluate`` gives on every
complete case, but it does not short-circuit: a case lacking a feature that ``evaluate``
would not have read may raise. Negation is never pushed into a comparison (``NOT x < 3`` is
not ``x >= 3`` when ``x`` is NaN). This module does not import NumPy.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from rdrkit.conditions import (
    COMPARISON_OPS,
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
    Symbol,
    Truth,
    resolve_categories,
)
from rdrkit.conditions import features_read as _features_read
from rdrkit.errors import MissingFeatureError, RdrValueError

__all__ = [
    "OPS",
    "Categories",
    "Columns",
    "Const",
    "Join",
    "Lit",
    "Lowered",
    "Neg",
    "Pair",
    "Test",
    "always",
    "check_features",
    "category_code",
    "compile_condition",
    "literal",
    "lower",
    "never",
    "strip",
]

#: The comparison operators of the language as functions (scalars and arrays alike), in the
#: order of ``rdrkit.conditions.COMPARISON_OPS``: an operator's code is its index here.
OPS: dict[str, Callable[[Any, Any], Any]] = dict(
    zip(
        COMPARISON_OPS,
        (operator.lt, operator.le, operator.gt, operator.ge, operator.eq, operator.ne),
        strict=True,
    )
)

Columns = Mapping[str, Any]
Test = Callable[[Columns], Any]


@dataclass(frozen=True, slots=True)
class Const:
    """A condition that holds on every case (``value`` True) or on none."""

    value: bool


@dataclass(frozen=True, slots=True)
class Lit:
    """``feature op number``: a comparison with its feature on the left, or a bare feature.

    A category test (``weather == rain``) is a ``Lit`` too: its ``number`` is the value's code
    when ``lower`` was given the categories (a backend over feature vectors), else its name
    (a backend over cases, whose values are names).
    """

    feature: str
    op: str
    number: float | str


@dataclass(frozen=True, slots=True)
class Pair:
    """``left op right`` between two features."""

    left: str
    op: str
    right: str


@dataclass(frozen=True, slots=True)
class Neg:
    """``NOT inner`` (``inner`` is never a ``Const``)."""

    inner: Lowered


@dataclass(frozen=True, slots=True)
class Join:
    """``AND`` (``conjunction``) or ``OR`` of two or more parts, none of them a ``Const``."""

    conjunction: bool
    parts: tuple[Lowered, ...]


Lowered = Const | Lit | Pair | Neg | Join


def strip(c: Condition) -> Condition:
    """``c`` without the parentheses around it (they change nothing in evaluation)."""
    while isinstance(c, Group):
        c = c.inner
    return c


Categories = Mapping[str, Sequence[str]]


def category_code(feature: str, value: str, categories: Categories | None) -> float | str:
    """A category value as a backend reads it: its code (position) where ``categories`` are
    given, its name otherwise; a value the feature does not have is refused."""
    if categories is None:
        return value
    names = categories.get(feature)
    if names is None:
        raise RdrValueError(f"{feature} is compared with {value}, but it is not a category feature")
    if value not in names:
        raise RdrValueError(f"{value} is not a category of {feature} ({', '.join(names)})")
    return float(list(names).index(value))


def lower(condition: Condition, categories: Categories | None = None) -> Lowered:
    """``condition`` in the one form the backends read (see the module docstring).

    ``categories`` (feature -> its values, in code order) are given by a backend that reads
    category features as codes; a name compared with a category feature is then its value.
    """
    c = strip(condition)
    if isinstance(c, Compare):
        left, right = c.left, c.right
        if isinstance(left, Number) and isinstance(right, Number):
            return Const(bool(OPS[c.op](left.value, right.value)))
        if isinstance(left, Feature) and (
            isinstance(right, Symbol)
            or (isinstance(right, Feature) and categories is not None and left.name in categories)
        ):
            return Lit(left.name, c.op, category_code(left.name, right.name, categories))
        if isinstance(left, Feature) and isinstance(right, Feature):
            return Pair(left.name, c.op, right.name)
        if isinstance(left, Symbol) and isinstance(right, Feature):
            return Lit(right.name, FLIPPED_OP[c.op], category_code(right.name, left.name, categories))
        name, op, number = c.normalised()
        assert name is not None
        return Lit(name, op, float(number))
    if isinstance(c, Member):
        name = c.feature.name
        tests: tuple[Lowered, ...] = tuple(
            Lit(name, "==", category_code(name, i.name, categories) if isinstance(i, Symbol) else i.value)
            for i in c.items
        )
        inner: Lowered = tests[0] if len(tests) == 1 else Join(False, tests)
        return Neg(inner) if c.negated else inner
    if isinstance(c, FeatureTest):
        return Lit(c.name, "!=", 0.0)
    if isinstance(c, Truth):
        return Const(bool(c.value))
    if isinstance(c, Not):
        negated = lower(c.operand, categories)
        return Const(not negated.value) if isinstance(negated, Const) else Neg(negated)
    if isinstance(c, (And, Or)):
        conjunction = isinstance(c, And)
        lowered: tuple[Lowered, ...] = tuple(lower(o, categories) for o in c.operands)
        if Const(not conjunction) in lowered:  # FALSE in an AND, TRUE in an OR
            return Const(not conjunction)
        parts = tuple(p for p in lowered if not isinstance(p, Const))
        if not parts:
            return Const(conjunction)
        return parts[0] if len(parts) == 1 else Join(conjunction, parts)
    raise TypeError(f"not a condition: {c!r}")


def literal(c: Condition) -> tuple[str, Callable[[Any, Any], Any], float | str] | None:
    """(feature, operator, number) when ``c`` lowers to a ``Lit``, else None."""
    lowered = lower(c)
    return (lowered.feature, OPS[lowered.op], lowered.number) if isinstance(lowered, Lit) else None


def check_features(
    condition: Condition, features: Collection[str], categories: Categories | None = None
) -> None:
    """Refuse now (``MissingFeatureError``) a condition reading a feature not in ``features``
    (a name compared with one of ``categories`` is its value, not a feature)."""
    if categories:
        condition = resolve_categories(condition, categories)
    for name in _features_read(condition):
        if name not in features:
            raise MissingFeatureError(name, tuple(features))


def always(cols: Columns) -> bool:
    """The compiled form of a condition that holds on every case."""
    return True


def never(cols: Columns) -> bool:
    """The compiled form of a condition that holds on no case."""
    return False


def compile_condition(
    condition: Condition, features: Collection[str] | None = None, categories: Categories | None = None
) -> Test:
    """A function of the columns that is true exactly where ``condition`` holds.

    With ``features``, a condition reading a feature not among them is refused now
    (``MissingFeatureError``) rather than failing with a KeyError mid-run. With
    ``categories``, category features are read as codes (see ``lower``).
    """
    if features is not None:
        check_features(condition, features, categories)
    return _closure(lower(condition, categories))


def _closure(c: Lowered) -> Test:
    if isinstance(c, Lit):
        name, op, number = c.feature, OPS[c.op], c.number
        return lambda cols: op(cols[name], number)
    if isinstance(c, Pair):
        lname, rname, op = c.left, c.right, OPS[c.op]
        return lambda cols: op(cols[lname], cols[rname])
    if isinstance(c, Const):
        return always if c.value else never
    if isinstance(c, Neg):
        inner = _closure(c.inner)
        return lambda cols: inner(cols) ^ True  # ``not`` for a bool, elementwise for an array
    return _junction(tuple(_closure(p) for p in c.parts), c.conjunction)


def _junction(parts: tuple[Test, ...], conjunction: bool) -> Test:
    """``a AND b ...`` (or ``OR``) of compiled parts (two or more, none constant)."""
    # In place after the first part: each part answers a new array (or a plain bool), so
    # ``&=`` spares an allocation per rule on a batch and is plain ``&`` on one case.
    join = operator.iand if conjunction else operator.ior
    if len(parts) == 2:
        a, b = parts
        return lambda cols: join(a(cols), b(cols))
    first, rest = parts[0], parts[1:]

    def joined(cols: Columns) -> Any:
        out = first(cols)
        for part in rest:
            out = join(out, part(cols))
        return out

    return joined
