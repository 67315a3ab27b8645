"""Fast classification: one case at near hand-written speed, and NumPy batches of cases.

Both give exactly what ``rdrkit.engine.classify`` gives (its conclusion, and for batches the
classification node); they are built from the tree as data, once, with no generated source.

- ``compile_kb(kb)`` turns each rule into a closure specialised for its condition and its
  children (a comparison of a feature with a number is tested inline), chained so that
  classifying a case is one call per rule on its path. Trees deeper than ``_MAX_CHAIN``
  use a loop over the same closures instead, so no depth is too deep.
- ``BatchClassifier(kb, features)`` classifies a float array of cases (one column per
  feature, Booleans as 0/1) by splitting the rows at each rule, block by block.

NumPy is imported only when a ``BatchClassifier`` is made.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Mapping, Sequence

from rdrkit.conditions import And, Compare, Condition, FeatureTest, Group, Not, Or, Truth
from rdrkit.errors import MissingFeatureError, RdrValueError
from rdrkit.kb import KnowledgeBase, Node

__all__ = ["CompiledKB", "compile_kb", "BatchClassifier"]

Case = Mapping[str, float | bool]
Test = Callable[[Case], object]
Run = Callable[..., "str | None"]  # (case, current=default) -> conclusion

# Longest path classified by chained calls; deeper trees use the loop (Python's stack).
_MAX_CHAIN = 200


def _strip(c: Condition) -> Condition:
    while isinstance(c, Group):
        c = c.inner
    return c


def _compare_test(name: str, op: str, v: float) -> Test:
    if op == "<":
        return lambda case: case[name] < v
    if op == "<=":
        return lambda case: case[name] <= v
    if op == ">":
        return lambda case: case[name] > v
    if op == ">=":
        return lambda case: case[name] >= v
    if op == "==":
        return lambda case: case[name] == v
    return lambda case: case[name] != v


def compile_condition(c: Condition) -> Test:
    """A function of a case (a dict is fastest) that is truthy exactly when ``c`` holds."""
    c = _strip(c)
    if isinstance(c, Compare):
        name, op, v = c.normalised()
        if name is None:
            from rdrkit.conditions import evaluate

            return _always if evaluate(c, {}) else _never
        return _compare_test(name, op, v)
    if isinstance(c, FeatureTest):
        name = c.name
        return lambda case: case[name]
    if isinstance(c, Truth):
        return _always if c.value else _never
    if isinstance(c, Not):
        inner = compile_condition(c.operand)
        return lambda case: not inner(case)
    if isinstance(c, (And, Or)):
        parts = tuple(compile_condition(o) for o in c.operands)
        if len(parts) == 2:
            a, b = parts
            return (
                (lambda case: a(case) and b(case))
                if isinstance(c, And)
                else (lambda case: a(case) or b(case))
            )
        if isinstance(c, And):
            return lambda case: all(p(case) for p in parts)
        return lambda case: any(p(case) for p in parts)
    raise TypeError(f"not a condition: {c!r}")


def _keep(case: Case, current: str | None = None) -> str | None:
    return current


def _always(case: Case) -> bool:
    return True


def _never(case: Case) -> bool:
    return False


# One closure per comparison operator and per shape of the children (none, TRUE only, FALSE
# only, both), so that a rule on the path costs one call with its test inlined: that is what
# keeps a compiled tree near a hand-written if/else. ``current`` is the conclusion so far.
def _compare_node(name: str, op: str, v: float, c: str, t: Run, f: Run, d: str | None) -> Run:
    shape = (t is not _keep) * 2 + (f is not _keep)
    if op == "<":
        return (
            lambda case, current=d: c if case[name] < v else current,
            lambda case, current=d: c if case[name] < v else f(case, current),
            lambda case, current=d: t(case, c) if case[name] < v else current,
            lambda case, current=d: t(case, c) if case[name] < v else f(case, current),
        )[shape]
    if op == "<=":
        return (
            lambda case, current=d: c if case[name] <= v else current,
            lambda case, current=d: c if case[name] <= v else f(case, current),
            lambda case, current=d: t(case, c) if case[name] <= v else current,
            lambda case, current=d: t(case, c) if case[name] <= v else f(case, current),
        )[shape]
    if op == ">":
        return (
            lambda case, current=d: c if case[name] > v else current,
            lambda case, current=d: c if case[name] > v else f(case, current),
            lambda case, current=d: t(case, c) if case[name] > v else current,
            lambda case, current=d: t(case, c) if case[name] > v else f(case, current),
        )[shape]
    if op == ">=":
        return (
            lambda case, current=d: c if case[name] >= v else current,
            lambda case, current=d: c if case[name] >= v else f(case, current),
            lambda case, current=d: t(case, c) if case[name] >= v else current,
            lambda case, current=d: t(case, c) if case[name] >= v else f(case, current),
        )[shape]
    if op == "==":
        return (
            lambda case, current=d: c if case[name] == v else current,
            lambda case, current=d: c if case[name] == v else f(case, current),
            lambda case, current=d: t(case, c) if case[name] == v else current,
            lambda case, current=d: t(case, c) if case[name] == v else f(case, current),
        )[shape]
    return (
        lambda case, current=d: c if case[name] != v else current,
        lambda case, current=d: c if case[name] != v else f(case, current),
        lambda case, current=d: t(case, c) if case[name] != v else current,
        lambda case, current=d: t(case, c) if case[name] != v else f(case, current),
    )[shape]


def _test_node(test: Test, c: str, t: Run, f: Run, d: str | None) -> Run:
    shape = (t is not _keep) * 2 + (f is not _keep)
    return (
        lambda case, current=d: c if test(case) else current,
        lambda case, current=d: c if test(case) else f(case, current),
        lambda case, current=d: t(case, c) if test(case) else current,
        lambda case, current=d: t(case, c) if test(case) else f(case, current),
    )[shape]


_OPS = {
    "<": operator.lt,
    "<=": operator.le,
    ">": operator.gt,
    ">=": operator.ge,
    "==": operator.eq,
    "!=": operator.ne,
}


def _literal(c: Condition) -> tuple[str, Callable, float] | None:
    """(feature, operator, number) for a comparison or a Boolean feature test, else None."""
    c = _strip(c)
    if isinstance(c, Compare):
        name, op, v = c.normalised()
        return None if name is None else (name, _OPS[op], v)
    if isinstance(c, FeatureTest):
        return c.name, operator.ne, 0  # bool(x) is x != 0 for numbers, NaN included
    return None


def _two_literal_node(cond: And | Or, c: str, t: Run, f: Run, d: str | None) -> Run | None:
    """A rule ``a AND b`` / ``a OR b`` of two literals (MC-QUARTER's region, SC-AVOID's
    sides), its test inlined as well; None for any other condition."""
    if not isinstance(cond, (And, Or)) or len(cond.operands) != 2:
        return None
    x, y = (_strip(o) for o in cond.operands)
    shape = (t is not _keep) * 2 + (f is not _keep)
    if isinstance(x, FeatureTest) and isinstance(y, FeatureTest):
        n1, n2 = x.name, y.name
        if isinstance(cond, Or):
            return (
                lambda case, current=d: c if case[n1] or case[n2] else current,
                lambda case, current=d: c if case[n1] or case[n2] else f(case, current),
                lambda case, current=d: t(case, c) if case[n1] or case[n2] else current,
                lambda case, current=d: t(case, c) if case[n1] or case[n2] else f(case, current),
            )[shape]
        return (
            lambda case, current=d: c if case[n1] and case[n2] else current,
            lambda case, current=d: c if case[n1] and case[n2] else f(case, current),
            lambda case, current=d: t(case, c) if case[n1] and case[n2] else current,
            lambda case, current=d: t(case, c) if case[n1] and case[n2] else f(case, current),
        )[shape]
    a, b = _literal(x), _literal(y)
    if a is None or b is None:
        return None
    (n1, o1, v1), (n2, o2, v2) = a, b
    if isinstance(cond, And):
        return (
            lambda case, current=d: c if o1(case[n1], v1) and o2(case[n2], v2) else current,
            lambda case, current=d: c if o1(case[n1], v1) and o2(case[n2], v2) else f(case, current),
            lambda case, current=d: t(case, c) if o1(case[n1], v1) and o2(case[n2], v2) else current,
            lambda case, current=d: t(case, c) if o1(case[n1], v1) and o2(case[n2], v2) else f(case, current),
        )[shape]
    return (
        lambda case, current=d: c if o1(case[n1], v1) or o2(case[n2], v2) else current,
        lambda case, current=d: c if o1(case[n1], v1) or o2(case[n2], v2) else f(case, current),
        lambda case, current=d: t(case, c) if o1(case[n1], v1) or o2(case[n2], v2) else current,
        lambda case, current=d: t(case, c) if o1(case[n1], v1) or o2(case[n2], v2) else f(case, current),
    )[shape]


def _chain(condition: Condition, c: str, t: Run, f: Run, d: str | None = None) -> Run:
    """The closure of one rule: its test, then the TRUE or the FALSE child's closure."""
    cond = _strip(condition)
    lit = _literal(cond)
    if lit is not None and not isinstance(cond, FeatureTest):
        name, op, v = cond.normalised()
        return _compare_node(name, op, v, c, t, f, d)
    two = _two_literal_node(cond, c, t, f, d)
    if two is not None:
        return two
    test = compile_condition(cond)
    if test is _always:  # 1==1, the paper's roots: no test at all
        return (lambda case, current=d: c) if t is _keep else (lambda case, current=d: t(case, c))
    if test is _never:
        return f if d is None else (lambda case, current=d: f(case, current))
    return _test_node(test, c, t, f, d)


class CompiledKB:
    """``kb`` compiled for classifying one case at a time: ``conclusion(case)``, ``advice(case)``.

    Pass the case as a ``dict`` (a ``Case`` works but looks features up more slowly). For
    speed, a feature the case lacks raises the plain ``KeyError`` of the lookup.
    """

    def __init__(self, kb: KnowledgeBase) -> None:
        self.kb = kb
        self.no_advice = kb.no_advice
        nodes = list(kb.nodes())
        if kb.depth() <= _MAX_CHAIN:
            # ``conclusion`` is the root's closure itself ("no conclusion yet" is the default of
            # its ``current``); a root that always holds (1==1) is skipped, and its TRUE child
            # is made with the root's conclusion as that default instead.
            root = kb.root
            skip_root = root is not None and compile_condition(root.condition) is _always
            runs: dict[str, Run] = {}
            for path, node in reversed(nodes):  # children before parents
                default = root.conclusion if skip_root and path == "T" else None
                runs[path] = _chain(
                    node.condition,
                    node.conclusion,
                    runs.get(path + "T", _keep),
                    runs.get(path + "F", _keep),
                    default,
                )
            if skip_root:
                self.conclusion = runs.get("T") or (lambda case, c=root.conclusion: c)
            else:
                self.conclusion = runs.get("", _keep)
        else:
            table = {p: [compile_condition(n.condition), n.conclusion, None, None] for p, n in nodes}
            for path, entry in table.items():
                entry[2], entry[3] = table.get(path + "T"), table.get(path + "F")
            self._root = table.get("")
            self.conclusion = self._loop

    def conclusion(self, case: Case) -> str | None:  # replaced per instance in __init__
        """The conclusion ``rdrkit.engine.classify`` gives for ``case`` (None when no rule held)."""
        raise NotImplementedError

    def _loop(self, case: Case) -> str | None:
        node, current = self._root, None
        while node is not None:
            if node[0](case):
                current, node = node[1], node[2]
            else:
                node = node[3]
        return current

    def __call__(self, case: Case) -> str | None:
        return self.conclusion(case)

    def advice(self, case: Case) -> str | None:
        """The conclusion, or None when it is the no-advice conclusion (or no rule held)."""
        c = self.conclusion(case)
        return None if c == self.no_advice else c


def compile_kb(kb: KnowledgeBase) -> CompiledKB:
    """``kb`` compiled for fast single-case classification."""
    return CompiledKB(kb)


# ---- batches ----------------------------------------------------------------------------

VectorTest = Callable[[object, object], object]  # (columns, row indices) -> bool array


def _vector_condition(c: Condition, column: Mapping[str, int], np) -> VectorTest:
    c = _strip(c)
    if isinstance(c, Compare):
        name, op, v = c.normalised()
        if name is None:
            from rdrkit.conditions import evaluate

            const = evaluate(c, {})
            return lambda cols, rows: np.full(len(rows), const)
        j = _column(name, column)
        ufunc = {
            "<": np.less,
            "<=": np.less_equal,
            ">": np.greater,
            ">=": np.greater_equal,
            "==": np.equal,
            "!=": np.not_equal,
        }[op]
        return lambda cols, rows: ufunc(cols[j].take(rows), v)
    if isinstance(c, FeatureTest):
        j = _column(c.name, column)
        return lambda cols, rows: cols[j].take(rows) != 0  # bool(x) for a float, NaN included
    if isinstance(c, Truth):
        value = c.value
        return lambda cols, rows: np.full(len(rows), value)
    if isinstance(c, Not):
        inner = _vector_condition(c.operand, column, np)
        return lambda cols, rows: ~inner(cols, rows)
    if isinstance(c, (And, Or)):
        parts = tuple(_vector_condition(o, column, np) for o in c.operands)
        combine = np.logical_and if isinstance(c, And) else np.logical_or

        def both(cols, rows):
            held = parts[0](cols, rows)
            for p in parts[1:]:
                held = combine(held, p(cols, rows), out=held)
            return held

        return both
    raise TypeError(f"not a condition: {c!r}")


def _column(name: str, column: Mapping[str, int]) -> int:
    try:
        return column[name]
    except KeyError:
        raise MissingFeatureError(name, tuple(column)) from None


class BatchClassifier:
    """Classify many cases at once: ``X`` is a float array (n, len(features)), Booleans 0/1.

    ``conclusions`` are the tree's conclusions (file order) and ``paths`` its nodes' paths
    (file order). ``classify(X)`` gives, per row, the index of its conclusion in
    ``conclusions`` (-1 where no rule held); ``node_index(X)`` the index in ``paths`` of its
    classification node (-1: none). Rows are taken in blocks of ``block`` and split at each
    rule, so each row costs one test per rule on its path.
    """

    def __init__(self, kb: KnowledgeBase, features: Sequence[str], block: int = 1 << 17) -> None:
        import numpy as np

        self._np = np
        self.features = tuple(features)
        if len(set(self.features)) != len(self.features):
            raise RdrValueError(f"features must be distinct: {self.features}")
        column = {f: i for i, f in enumerate(self.features)}
        nodes: list[tuple[str, Node]] = list(kb.nodes())
        self.paths = tuple(p for p, _ in nodes)
        self.conclusions = kb.conclusions()
        where = {p: i for i, p in enumerate(self.paths)}
        # The last entry answers for -1 (no rule held).
        self._conclusion_of = np.array(
            [self.conclusions.index(n.conclusion) for _, n in nodes] + [-1], dtype=np.int32
        )
        self._program = [
            (_vector_condition(n.condition, column, np), where.get(p + "T", -1), where.get(p + "F", -1))
            for p, n in nodes
        ]
        self.block = block

    def node_index(self, X) -> object:
        """Per row, the index in ``paths`` of the classification node (-1: no rule held)."""
        np = self._np
        X = np.asarray(X, dtype=np.float64)
        if X.ndim != 2 or X.shape[1] != len(self.features):
            raise RdrValueError(
                f"expected an array of shape (n, {len(self.features)}) for features "
                f"{', '.join(self.features)}, got shape {X.shape}"
            )
        out = np.full(len(X), -1, dtype=np.int32)
        if not self._program:
            return out
        program = self._program
        for start in range(0, len(X), self.block):
            cols = np.ascontiguousarray(X[start : start + self.block].T)
            res = out[start : start + self.block]
            stack = [(0, np.arange(cols.shape[1]))]
            while stack:
                i, rows = stack.pop()
                test, true, false = program[i]
                held = test(cols, rows)
                hit = rows[held]
                res[hit] = i
                if true >= 0 and len(hit):
                    stack.append((true, hit))
                if false >= 0 and len(hit) < len(rows):
                    stack.append((false, rows[~held]))
        return out

    def classify(self, X) -> object:
        """Per row, the index in ``conclusions`` of its conclusion (-1 where no rule held)."""
        return self._conclusion_of[self.node_index(X)]
