"""The stack machine that runs ``rdrkit.classifier.programs`` in compiled code (numba).

It adds no meaning of its own: each opcode does what its ``Lowered`` node says, and
``compare`` applies the operator whose code (index in ``rdrkit.classifier.conditions.OPS``)
an instruction carries. Imported by compiled engines only, so numba loads with them.
"""

from __future__ import annotations

from rdrkit._jit import compiled
from rdrkit.classifier.programs import AND, NOT, PUSH_CONST, PUSH_LIT, PUSH_PAIR

__all__ = ["compare", "holds"]


@compiled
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


@compiled
def holds(code, consts, start, j, f, stack) -> bool:
    """Whether condition ``j`` of the programs holds on the feature vector ``f``.

    ``stack`` is scratch of at least ``Programs.depth`` Booleans. A program of one
    comparison or one constant (most of the users' conditions) is answered without the stack.
    """
    first = start[j]
    if start[j + 1] - first == 1:
        if code[first, 0] == PUSH_LIT:
            return compare(f[code[first, 1]], code[first, 2], consts[first])
        if code[first, 0] == PUSH_CONST:
            return consts[first] != 0.0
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
