"""Classifying one case at near the speed of a hand-written ``if``/``else``.

``compile_kb(kb)`` turns each rule into a closure specialised for its condition and the shape
of its children, chained so that classifying a case is one call per rule on its path. It reads
each condition as the one compiler lowers it (``rdrkit.classifier.conditions.lower``): the two
commonest shapes (a ``Lit``, a comparison of a feature with a number or a bare feature; two
``Lit`` joined by AND or OR) have their operator inlined in the closure, every other condition
is tested by the function ``compile_condition`` made for it. Trees deeper than ``_MAX_CHAIN``
use a loop over the same tests instead, so no depth is too deep.

It gives the conclusion ``rdrkit.engine.classify`` gives (which stays the reference, with the
trace); it does not import NumPy.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from rdrkit.classifier.conditions import (
    OPS,
    Const,
    Join,
    Lit,
    Lowered,
    Test,
    always,
    compile_condition,
    lower,
)
from rdrkit.conditions import Condition
from rdrkit.kb import KnowledgeBase

__all__ = ["CompiledKB", "compile_kb"]

Case = Mapping[str, float | bool]
Run = Callable[..., "str | None"]  # (case, current=default) -> conclusion

# Longest path classified by chained calls; deeper trees use the loop (Python's stack).
_MAX_CHAIN = 200


def _keep(case: Case, current: str | None = None) -> str | None:
    return current


# One closure per comparison operator and per shape of the children (none, TRUE only, FALSE
# only, both), so that a rule on the path costs one call with its test inlined: that is what
# keeps a compiled tree near a hand-written if/else. ``current`` is the conclusion so far.
def _compare_node(name: str, op: str, v: float | str, c: str, t: Run, f: Run, d: str | None) -> Run:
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


def _is_truth(lit: Lit) -> bool:
    """Whether ``lit`` is ``f != 0`` (a bare feature), which is tested as ``case[f]``'s truth:
    the same answer for every number, NaN and bool, and twice as fast on a bool."""
    return lit.op == "!=" and lit.number == 0.0


def _truth_node(name: str, c: str, t: Run, f: Run, d: str | None) -> Run:
    shape = (t is not _keep) * 2 + (f is not _keep)
    return (
        lambda case, current=d: c if case[name] else current,
        lambda case, current=d: c if case[name] else f(case, current),
        lambda case, current=d: t(case, c) if case[name] else current,
        lambda case, current=d: t(case, c) if case[name] else f(case, current),
    )[shape]


def _two_literal_node(cond: Lowered, c: str, t: Run, f: Run, d: str | None) -> Run | None:
    """A rule ``a AND b`` / ``a OR b`` of two literals (MC-QUARTER's region, SC-AVOID's
    sides), its test inlined as well; None for any other condition."""
    if not isinstance(cond, Join) or len(cond.parts) != 2:
        return None
    x, y = cond.parts
    if not (isinstance(x, Lit) and isinstance(y, Lit)):
        return None
    shape = (t is not _keep) * 2 + (f is not _keep)
    n1, v1, n2, v2 = x.feature, x.number, y.feature, y.number
    if _is_truth(x) and _is_truth(y):  # two bare features (the car's sensors)
        if not cond.conjunction:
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
    o1, o2 = OPS[x.op], OPS[y.op]
    if cond.conjunction:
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
    lowered = lower(condition)
    if isinstance(lowered, Lit) and _is_truth(lowered):
        return _truth_node(lowered.feature, c, t, f, d)
    if isinstance(lowered, Lit):  # a comparison with a number
        return _compare_node(lowered.feature, lowered.op, lowered.number, c, t, f, d)
    two = _two_literal_node(lowered, c, t, f, d)
    if two is not None:
        return two
    if isinstance(lowered, Const):
        if lowered.value:  # 1==1, the paper's roots: no test at all
            return (lambda case, current=d: c) if t is _keep else (lambda case, current=d: t(case, c))
        return f if d is None else (lambda case, current=d: f(case, current))
    return _test_node(compile_condition(condition), c, t, f, d)


class _Entry:
    """One rule of a tree too deep to chain: its test, conclusion and children, for the loop."""

    __slots__ = ("conclusion", "false", "test", "true")

    def __init__(self, test: Test, conclusion: str) -> None:
        self.test = test
        self.conclusion = conclusion
        self.true: _Entry | None = None
        self.false: _Entry | None = None


class CompiledKB:
    """``kb`` compiled for classifying one case at a time: ``conclusion(case)``, ``advice(case)``.

    Pass the case as a ``dict`` (a ``Case`` works but looks features up more slowly). For
    speed, a feature the case lacks raises the plain ``KeyError`` of the lookup.
    """

    #: ``conclusion(case)``: the conclusion ``rdrkit.engine.classify`` gives for ``case`` (None
    #: when no rule held). A plain attribute holding the function made in ``__init__`` (the
    #: root's closure, or the loop for deep trees), so that a call costs no extra frame.
    conclusion: Callable[[Case], str | None]

    def __init__(self, kb: KnowledgeBase) -> None:
        self.kb = kb
        self.no_advice = kb.no_advice
        nodes = list(kb.nodes())
        if kb.depth() <= _MAX_CHAIN:
            # ``conclusion`` is the root's closure itself ("no conclusion yet" is the default of
            # its ``current``); a root that always holds (1==1) is skipped, and its TRUE child
            # is made with the root's conclusion as that default instead.
            root = kb.root
            skipped = root if root is not None and compile_condition(root.condition) is always else None
            runs: dict[str, Run] = {}
            for path, node in reversed(nodes):  # children before parents
                default = skipped.conclusion if skipped is not None and path == "T" else None
                runs[path] = _chain(
                    node.condition,
                    node.conclusion,
                    runs.get(path + "T", _keep),
                    runs.get(path + "F", _keep),
                    default,
                )
            if skipped is not None:
                self.conclusion = runs.get("T") or (lambda case, c=skipped.conclusion: c)
            else:
                self.conclusion = runs.get("", _keep)
        else:
            table = {p: _Entry(compile_condition(n.condition), n.conclusion) for p, n in nodes}
            for path, entry in table.items():
                entry.true, entry.false = table.get(path + "T"), table.get(path + "F")
            self._root = table.get("")
            self.conclusion = self._loop

    def _loop(self, case: Case) -> str | None:
        node, current = self._root, None
        while node is not None:
            if node.test(case):
                current, node = node.conclusion, node.true
            else:
                node = node.false
        return current

    def __call__(self, case: Case) -> str | None:
        return self.conclusion(case)

    def advice(self, case: Case) -> str | None:
        """The conclusion, or None when it is the no-advice conclusion (or no rule held)."""
        c = self.conclusion(case)
        return None if c == self.no_advice else c


def compile_kb(kb: KnowledgeBase) -> CompiledKB:
    """``kb`` compiled for fast single-case classification (single classification only)."""
    from rdrkit.multiple import require_single

    require_single(kb, "the compiled classifier")
    return CompiledKB(kb)
