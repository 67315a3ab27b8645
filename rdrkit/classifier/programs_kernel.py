"""The stack machine that runs ``rdrkit.classifier.programs`` in compiled code (numba).

It adds no meaning of its own: each opcode does what its ``Lowered`` node says, and
``compare`` applies the operator whose code (index in ``rdrkit.classifier.conditions.OPS``)
an instruction carries. Imported by compiled engines only, so numba loads with them.
"""

from __future__ import annotations

import numba as nb

from rdrkit.classifier.programs import AND, NOT, PUSH_CONST, PUSH_LIT, PUSH_PAIR

__all__ = ["compare", "holds"]


@nb.njit(cache=True)
def compare(x: float, op: int, y: float) -> bool:
    """``x OPS[op] y``; ``!=`` first, the commonest (every bare feature)."""
    if op == 5:
        return x != y
    if op == 0:
        return x < y
    if op == 1:
        return x <= y
    if op == 2:
        return x > y
    if op == 3:
        return x >= y
    return x == y


@nb.njit(cache=True)
def holds(code, consts, start, j, f, stack) -> bool:
    """Whether condition ``j`` of the programs holds on the feature vector ``f``.

    ``stack`` is scratch of at least ``Programs.depth`` Booleans.
    """
    top = 0
    for k in range(start[j], start[j + 1]):
        op, a, b = code[k, 0], code[k, 1], code[k, 2]
        if op == PUSH_LIT:
            stack[top] = compare(f[a], b, consts[k])
            top += 1
        elif op == PUSH_PAIR:
            stack[top] = compare(f[a], b, f[code[k, 3]])
            top += 1
        elif op == PUSH_CONST:
            stack[top] = consts[k] != 0.0
            top += 1
        elif op == NOT:
            stack[top - 1] = not stack[top - 1]
        else:  # AND / OR of the top ``a``
            value = op == AND
            for i in range(top - a, top):
                value = (value and stack[i]) if op == AND else (value or stack[i])
            top -= a
            stack[top] = value
            top += 1
    return stack[0]
