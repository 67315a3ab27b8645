"""Conditions as flat integer programs: the one compiler's lowering, for compiled code.

Compiled code (the agents' numba engine, ``rdrkit.agents.fast``) cannot call the closures of
``compile_condition``; it runs a small stack machine (``rdrkit.classifier.programs_kernel``)
over these arrays instead. Each condition is lowered by ``rdrkit.classifier.conditions.lower``
(the same normalisation, constants and bare-feature reading as every other backend) and its
``Lowered`` form written out in postfix: instructions ``(opcode, a, b, c)`` with a float
constant each. A comparison's operator is its code in ``OPS`` (``b``); features are read
from a float64 vector ordered as ``features`` and valued as ``feature_columns`` values
them (a Boolean feature is 1.0 or 0.0, a category its value's code), so every comparison is
the one-case comparison; a comparison of two features is ``PUSH_PAIR``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from rdrkit.classifier.conditions import (
    OPS,
    Categories,
    Const,
    Lit,
    Lowered,
    Neg,
    Pair,
    check_features,
    lower,
)
from rdrkit.conditions import Condition

__all__ = ["AND", "NOT", "OR", "PUSH_CONST", "PUSH_LIT", "PUSH_PAIR", "Programs", "compile_programs"]

# opcodes: push ``f[a] OP(b) const``, ``f[a] OP(b) f[c]``, ``const != 0``; NOT the top;
# AND / OR of the top ``a`` values
PUSH_LIT, PUSH_PAIR, PUSH_CONST, NOT, AND, OR = range(6)
_CODE = {op: i for i, op in enumerate(OPS)}


@dataclass(frozen=True)
class Programs:
    """Several conditions' programs: ``code`` (k, 4) int64, ``consts`` (k,), and where each starts.

    Condition ``j`` is instructions ``start[j]`` up to ``start[j + 1]``; ``depth`` is the most
    values any of them holds on the stack at once.
    """

    code: np.ndarray
    consts: np.ndarray
    start: np.ndarray
    depth: int


def compile_programs(
    conditions: Sequence[Condition], features: Sequence[str], categories: Categories | None = None
) -> Programs:
    """The programs of ``conditions`` over the feature vector ordered as ``features``.

    A condition reading a feature not in ``features`` is refused (``MissingFeatureError``).
    A category feature is its value's code in the vector (its position in ``categories``):
    ``weather == rain`` is ``f[weather] == 1.0`` for ``{sunny, rain, snow}``.
    """
    codes: Categories = categories or {}
    code: list[tuple[int, int, int, int]] = []
    consts: list[float] = []
    start = [0]
    index = {name: i for i, name in enumerate(features)}
    depth = 1

    def emit(op: int, a: int = 0, b: int = 0, c: int = 0, value: float = 0.0) -> None:
        code.append((op, a, b, c))
        consts.append(value)

    def write(low: Lowered, height: int) -> None:
        """Postfix for ``low``, pushed onto a stack already ``height`` values high."""
        nonlocal depth
        depth = max(depth, height + 1)
        if isinstance(low, Lit):
            assert not isinstance(low.number, str)  # lowered with the categories: codes
            emit(PUSH_LIT, index[low.feature], _CODE[low.op], value=low.number)
        elif isinstance(low, Pair):
            emit(PUSH_PAIR, index[low.left], _CODE[low.op], index[low.right])
        elif isinstance(low, Const):
            emit(PUSH_CONST, value=1.0 if low.value else 0.0)
        elif isinstance(low, Neg):
            write(low.inner, height)
            emit(NOT)
        else:
            for k, part in enumerate(low.parts):
                write(part, height + k)
            emit(AND if low.conjunction else OR, len(low.parts))

    for condition in conditions:
        check_features(condition, index, codes)
        write(lower(condition, codes), 0)
        start.append(len(code))
    return Programs(
        np.array(code, dtype=np.int64).reshape(-1, 4),
        np.array(consts, dtype=np.float64),
        np.array(start, dtype=np.int64),
        depth,
    )
