"""The one condition compiler: a rule's condition turned, once, into a function of columns.

Both of rdrkit's compiled classifiers (one case at a time, ``rdrkit.classifier.single``; a
batch, ``rdrkit.classifier.batch``) and the agents' batch engine evaluate conditions through
``compile_condition``. The function it returns takes a mapping from feature name to value and
uses only Python's operators, which NumPy applies elementwise: given plain values (one case)
it answers a bool, given arrays (one column per feature) a Boolean array. A constant condition
(``1==1``, ``TRUE``) compiles to ``always`` or ``never``, which answer a plain bool whatever
they are given, so batch callers broadcast them.

It gives exactly what ``rdrkit.conditions.evaluate`` gives on every complete case (NaN
included: a bare feature holds when its value is non-zero, as ``bool(x)`` does), but it does
not short-circuit: a case lacking a feature that ``evaluate`` would not have read may raise.
This module does not import NumPy.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Collection, Mapping
from typing import Any

from rdrkit.conditions import And, Compare, Condition, Feature, FeatureTest, Group, Not, Number, Or, Truth
from rdrkit.conditions import features_read as _features_read
from rdrkit.errors import MissingFeatureError

__all__ = ["OPS", "Columns", "Test", "always", "never", "strip", "literal", "compile_condition"]

#: The comparison operators of the language as functions (scalars and arrays alike).
OPS: dict[str, Callable[[Any, Any], Any]] = {
    "<": operator.lt,
    "<=": operator.le,
    ">": operator.gt,
    ">=": operator.ge,
    "==": operator.eq,
    "!=": operator.ne,
}

Columns = Mapping[str, Any]
Test = Callable[[Columns], Any]


def always(cols: Columns) -> bool:
    """The compiled form of a condition that holds on every case."""
    return True


def never(cols: Columns) -> bool:
    """The compiled form of a condition that holds on no case."""
    return False


def strip(c: Condition) -> Condition:
    """``c`` without the parentheses around it (they change nothing in evaluation)."""
    while isinstance(c, Group):
        c = c.inner
    return c


def literal(c: Condition) -> tuple[str, Callable[[Any, Any], Any], float] | None:
    """(feature, operator, number) for a feature-number comparison or a bare feature, else None.

    A bare feature ``f`` is ``f != 0``: what ``bool(f)`` is for numbers, NaN included.
    """
    c = strip(c)
    if isinstance(c, Compare) and isinstance(c.left, Feature) != isinstance(c.right, Feature):
        name, op, v = c.normalised()
        assert name is not None
        return name, OPS[op], v
    if isinstance(c, FeatureTest):
        return c.name, operator.ne, 0.0
    return None


def compile_condition(condition: Condition, features: Collection[str] | None = None) -> Test:
    """A function of the columns that is true exactly where ``condition`` holds.

    With ``features``, a condition reading a feature not among them is refused now
    (``MissingFeatureError``) rather than failing with a KeyError mid-run.
    """
    if features is not None:
        for name in _features_read(condition):
            if name not in features:
                raise MissingFeatureError(name, tuple(features))
    return _compile(condition)


def _compile(condition: Condition) -> Test:
    c = strip(condition)
    lit = literal(c)
    if lit is not None:
        name, op, number = lit
        return lambda cols: op(cols[name], number)
    if isinstance(c, Compare):
        left, right, op = c.left, c.right, OPS[c.op]
        if isinstance(left, Number) and isinstance(right, Number):
            return always if op(left.value, right.value) else never
        lname, rname = left.name, right.name  # type: ignore[union-attr]  # feature vs number went to literal() above: two features
        return lambda cols: op(cols[lname], cols[rname])
    if isinstance(c, Truth):
        return always if c.value else never
    if isinstance(c, Not):
        inner = _compile(c.operand)
        if inner is always or inner is never:
            return never if inner is always else always
        return lambda cols: inner(cols) ^ True  # ``not`` for a bool, elementwise for an array
    if isinstance(c, (And, Or)):
        return _junction(tuple(_compile(o) for o in c.operands), isinstance(c, And))
    raise TypeError(f"not a condition: {c!r}")


def _junction(parts: tuple[Test, ...], conjunction: bool) -> Test:
    """``a AND b ...`` (or ``OR``) of compiled parts, constants folded away."""
    absorbing, neutral = (never, always) if conjunction else (always, never)
    if absorbing in parts:
        return absorbing
    parts = tuple(p for p in parts if p is not neutral)
    if not parts:
        return neutral
    if len(parts) == 1:
        return parts[0]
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
