"""``rdrkit.engine.classify`` as it was before the lazy trace (0.2), kept for the A/B runs of
``bench_classify.py``: an eager trace step per node, features read again at every node, and
the evaluation of conditions of that time. It returns the same tuple of fields the
``Classification`` of today holds, so both are checked to agree before they are timed.
"""

from __future__ import annotations

from rdrkit.conditions import And, Compare, FeatureTest, Group, Not, Number, Or, Truth, features_read
from rdrkit.engine import TraceStep
from rdrkit.errors import MissingFeatureError


def _compare(a, op, b):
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


def _value(case, name):
    try:
        return case[name]
    except KeyError:
        raise MissingFeatureError(name, tuple(case)) from None


def evaluate(condition, case):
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


def classify(kb, case):
    """(conclusion, advice, classification_path, insertion_path, slot, trace), as 0.2 built them."""
    trace = []
    node = kb.root
    path = ""
    conclusion = None
    classification_path = None
    while node is not None:
        held = evaluate(node.condition, case)
        values = tuple((f, case[f]) for f in features_read(node.condition) if f in case)
        trace.append(TraceStep(path, node, held, values))
        if held:
            conclusion = node.conclusion
            classification_path = path
            node, path = node.true, path + "T"
        else:
            node, path = node.false, path + "F"
    if not trace:
        return (None, None, None, None, None, ())
    last = trace[-1]
    advice = None if conclusion is None or conclusion == kb.no_advice else conclusion
    return (
        conclusion,
        advice,
        classification_path,
        last.path,
        "true" if last.held else "false",
        tuple(trace),
    )
