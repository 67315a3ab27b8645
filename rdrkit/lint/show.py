"""Conditions and cases written out for messages, when no source text is at hand.

Uses the formatter of ``rdrkit.syntax`` when it is importable, so messages read exactly like
the language; the fallback here covers trees built in code before the parser existed.
"""

from __future__ import annotations

from collections.abc import Mapping

from rdrkit.conditions import (
    And,
    Compare,
    Condition,
    Feature,
    FeatureTest,
    Group,
    Not,
    Number,
    Or,
    Symbol,
    Truth,
)

__all__ = ["show_condition", "show_case", "show_value"]


def show_condition(c: Condition) -> str:
    """``velocity > 0 AND NOT front``: a condition in the language's syntax."""
    try:
        from rdrkit.syntax import format_condition
    except ImportError:
        return _show(c)
    return format_condition(c)


def _show(c: Condition) -> str:
    if isinstance(c, Compare):
        return f"{_operand(c.left)} {c.op} {_operand(c.right)}"
    if isinstance(c, Truth):
        return "TRUE" if c.value else "FALSE"
    if isinstance(c, FeatureTest):
        return c.name
    if isinstance(c, Not):
        return f"NOT {_show(c.operand)}"
    if isinstance(c, Group):
        return f"({_show(c.inner)})"
    if isinstance(c, (And, Or)):
        joiner = " AND " if isinstance(c, And) else " OR "
        return joiner.join(_show(o) for o in c.operands)
    return repr(c)


def _operand(o: Feature | Number | Symbol) -> str:
    return o.text if isinstance(o, Number) else o.name


def show_value(v: object) -> str:
    """``true``/``false`` for Booleans, the shortest exact spelling for numbers."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:g}" if float(f"{v:g}") == v else repr(v)
    return str(v)


def show_case(case: Mapping[str, object] | None) -> str:
    """``position=-0.6, velocity=0``: a case as ``rdrkit classify --case`` takes it."""
    if case is None:
        return ""
    return ", ".join(f"{k}={show_value(v)}" for k, v in case.items())
