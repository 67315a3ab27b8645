"""Conditions as flat integer programs, so that compiled code can evaluate them on one case.

The compiled engine (``rdrkit.agents.fast``) cannot call the NumPy closures of
``rdrkit.agents.vectorised``; it runs a small stack machine over these arrays instead. A
condition becomes postfix instructions ``(opcode, a, b, c)`` with a float constant each;
features are read from a float64 vector valued as ``feature_columns`` values them (a Boolean
feature is 1.0 or 0.0), so every comparison is the one-case comparison, exactly.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rdrkit.conditions import And, Compare, Condition, Feature, FeatureTest, Group, Not, Number, Or, Truth

__all__ = ["OPS", "Programs", "compile_programs"]

# opcodes
PUSH_FN, PUSH_NF, PUSH_FF, PUSH_CONST, PUSH_TEST, NOT, AND, OR = range(8)
#: Comparison operators by code (the ``b`` operand of a comparison instruction).
OPS = ("<", "<=", ">", ">=", "==", "!=")


class Programs:
    """Several conditions' programs: ``code`` (k, 4) int64, ``consts`` (k,), and where each starts.

    Condition ``j`` is instructions ``start[j]`` up to ``start[j + 1]``.
    """

    def __init__(self, code: np.ndarray, consts: np.ndarray, start: np.ndarray) -> None:
        self.code, self.consts, self.start = code, consts, start


def compile_programs(conditions: Sequence[Condition], features: Sequence[str]) -> Programs:
    """The programs of ``conditions`` over the feature vector ordered as ``features``."""
    code: list[tuple[int, int, int, int]] = []
    consts: list[float] = []
    start = [0]
    index = {name: i for i, name in enumerate(features)}

    def emit(op: int, a: int = 0, b: int = 0, c: int = 0, value: float = 0.0) -> None:
        code.append((op, a, b, c))
        consts.append(value)

    def walk(cond: Condition) -> None:
        while isinstance(cond, Group):
            cond = cond.inner
        if isinstance(cond, Compare):
            op, left, right = OPS.index(cond.op), cond.left, cond.right
            if isinstance(left, Number) and isinstance(right, Number):
                from rdrkit.conditions import evaluate

                emit(PUSH_CONST, value=float(evaluate(cond, {})))
            elif isinstance(left, Feature) and isinstance(right, Number):
                emit(PUSH_FN, index[left.name], op, value=float(right.value))
            elif isinstance(left, Number) and isinstance(right, Feature):
                emit(PUSH_NF, index[right.name], op, value=float(left.value))
            else:
                emit(PUSH_FF, index[left.name], op, index[right.name])  # type: ignore[union-attr]  # neither side is a Number here: both are features
        elif isinstance(cond, FeatureTest):
            emit(PUSH_TEST, index[cond.name])
        elif isinstance(cond, Truth):
            emit(PUSH_CONST, value=1.0 if cond.value else 0.0)
        elif isinstance(cond, Not):
            walk(cond.operand)
            emit(NOT)
        elif isinstance(cond, (And, Or)):
            for operand in cond.operands:
                walk(operand)
            emit(AND if isinstance(cond, And) else OR, len(cond.operands))
        else:
            raise TypeError(f"not a condition: {cond!r}")

    for condition in conditions:
        walk(condition)
        start.append(len(code))
    return Programs(
        np.array(code, dtype=np.int64).reshape(-1, 4),
        np.array(consts, dtype=np.float64),
        np.array(start, dtype=np.int64),
    )
