"""The condition language of a rule, as frozen values, and its exact evaluation.

A condition is a tree of these nodes. Grammar rule names in ``grammars/rdr.lark`` are the
snake-case of the class names here (``Compare`` <- ``compare``), and so are the methods of
the transformer that builds them.

Evaluation is a pure function of the condition and a case (a mapping from feature name to
a number or a bool). Nothing here, and nothing anywhere in rdrkit, hands rule text to
``eval``/``exec``: rules are data.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from rdrkit.errors import MissingFeatureError
from rdrkit.span import Span

__all__ = [
    "Span",
    "Feature",
    "Number",
    "Compare",
    "Truth",
    "FeatureTest",
    "Not",
    "And",
    "Or",
    "Group",
    "Condition",
    "Operand",
    "COMPARISON_OPS",
    "FLIPPED_OP",
    "evaluate",
    "features_read",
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


Operand = Feature | Number

COMPARISON_OPS = ("<", "<=", ">", ">=", "==", "!=")
# ``a OP b`` is the same test as ``b FLIPPED_OP[OP] a``.
FLIPPED_OP = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "==": "==", "!=": "!="}


@dataclass(frozen=True, slots=True)
class Compare:
    """``left op right`` between a feature and a number (either side), or two numbers (``1==1``)."""

    left: Operand
    op: str
    right: Operand
    span: Span | None = _NO_SPAN

    def normalised(self) -> tuple[str | None, str, float]:
        """(feature, op, number) with the feature on the left; feature None for ``1==1``."""
        if isinstance(self.left, Feature) and isinstance(self.right, Number):
            return self.left.name, self.op, self.right.value
        if isinstance(self.right, Feature) and isinstance(self.left, Number):
            return self.right.name, FLIPPED_OP[self.op], self.left.value
        assert isinstance(self.left, Number) and isinstance(self.right, Number)
        return None, self.op, self.left.value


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


Condition = Compare | Truth | FeatureTest | Not | And | Or | Group


def _number_text(value: float) -> str:
    if value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(float(value))


def _compare(a: float, op: str, b: float) -> bool:
    if op == "<":
        return a < b
    if op == "<=":
        return a <= b
    if op == ">":
        return a > b
    if op == ">=":
        return a >= b
    if op == "==":
        return a == b
    if op == "!=":
        return a != b
    raise ValueError(f"unknown comparison operator {op!r}")


def _value(case: Mapping[str, float | bool], name: str) -> float | bool:
    try:
        return case[name]
    except KeyError:
        raise MissingFeatureError(name, tuple(case)) from None


def evaluate(condition: Condition, case: Mapping[str, float | bool]) -> bool:
    """Whether ``condition`` holds on ``case``. Reads only the features it needs."""
    c = condition
    while isinstance(c, Group):
        c = c.inner
    if isinstance(c, Compare):
        left = c.left.value if isinstance(c.left, Number) else _value(case, c.left.name)
        right = c.right.value if isinstance(c.right, Number) else _value(case, c.right.name)
        return _compare(left, c.op, right)
    if isinstance(c, FeatureTest):
        return bool(_value(case, c.name))
    if isinstance(c, Truth):
        return c.value
    if isinstance(c, Not):
        return not evaluate(c.operand, case)
    if isinstance(c, And):
        return all(evaluate(o, case) for o in c.operands)
    if isinstance(c, Or):
        return any(evaluate(o, case) for o in c.operands)
    raise TypeError(f"not a condition: {c!r}")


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
    seen: dict[str, None] = {}
    for c in walk(condition):
        if isinstance(c, FeatureTest):
            seen.setdefault(c.name)
        elif isinstance(c, Compare):
            for side in (c.left, c.right):
                if isinstance(side, Feature):
                    seen.setdefault(side.name)
    return tuple(seen)
