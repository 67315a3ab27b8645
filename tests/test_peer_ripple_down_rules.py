"""rdrkit's classification against an independent implementation: the ripple-down-rules package.

Random trees over numeric conditions are converted to the package's classifiers and must give
the same conclusions on every random case. Its API was read from its installed source.

How its MCRDR differs, and how the conversion adapts (our semantics stay as docs/language.md
specifies them): the package's ``MultiClassRDR`` is two-level. A chain of top rules is tried
in turn; a top rule that fires gives its conclusion unless one of its refinement rules (a
``MultiClassStopRule``, tried in order) fires, which withdraws it. An rdrkit MCRDR tree nests
exceptions to any depth, and a non-STOP exception replaces its parent's conclusion. Both say
the same thing rule by rule: a rule gives its conclusion exactly when every rule above it
holds, it holds, and none of its children holds. So each non-STOP rule becomes one top rule
whose condition is its context and its own condition, with one stop rule per child; a STOP
rule gives nothing itself (its own children are top rules of their own). The package's
``SingleClassRDR`` is the binary tree itself: a TRUE child is a refinement, a FALSE child an
alternative.

Without the package (``pip install "rdrkit[peer]"``) these tests are skipped. The default run
checks a few hundred cases; the slow one thousands.
"""

from __future__ import annotations

import itertools

import pytest

from rdrkit.conditions import Condition, evaluate
from rdrkit.kb import KnowledgeBase, Node
from rdrkit.multiple import STOP, child_paths, classify_all
from tests.random_trees import cases, mcrdr_kb, scrdr_kb

rdr = pytest.importorskip(
    "ripple_down_rules.rdr", reason="the peer package ripple-down-rules is not installed"
)
rules = pytest.importorskip("ripple_down_rules.rules")


class _Test:
    """A condition as the package calls it: ``conditions(case) -> bool`` (no code is generated)."""

    def __init__(self, parts: tuple[Condition, ...]) -> None:
        self.parts = parts

    def __call__(self, case: object) -> bool:
        return all(evaluate(p, case) for p in self.parts)  # type: ignore[arg-type]  # our Case


class _Gives:
    def __init__(self, conclusion: str) -> None:
        self.conclusion = conclusion

    def __call__(self, case: object) -> str:
        return self.conclusion


def to_peer_mcrdr(kb: KnowledgeBase):
    """The package's ``MultiClassRDR`` equal to ``kb`` (see the module docstring)."""
    assert kb.root is not None
    tops = []
    stack: list[tuple[str, Node, tuple[Condition, ...]]] = [("", kb.root, ())]
    while stack:
        path, node, context = stack.pop()
        own = (*context, node.condition)
        kids = list(child_paths(path, node))
        if node.conclusion != STOP:
            top = rules.MultiClassTopRule(conditions=_Test(own), conclusion=_Gives(node.conclusion))
            for _, kid in kids:
                stop = rules.MultiClassStopRule(conditions=_Test((kid.condition,)))
                stop.top_rule = top
                top.refinement = stop  # the setter appends it to the refinement chain
            tops.append(top)
        stack.extend((p, k, own) for p, k in reversed(kids))
    for before, after in itertools.pairwise(tops):
        before.alternative = after
    return rdr.MultiClassRDR(start_rule=tops[0] if tops else None)


def to_peer_scrdr(kb: KnowledgeBase):
    """The package's ``SingleClassRDR`` equal to the binary tree ``kb``."""
    assert kb.root is not None
    made: dict[int, object] = {}
    order = [node for _, node in kb.nodes()]
    for node in reversed(order):  # children before parents
        rule = rules.SingleClassRule(conditions=_Test((node.condition,)), conclusion=_Gives(node.conclusion))
        if node.true is not None:
            rule.refinement = made[id(node.true)]
        if node.false is not None:
            rule.alternative = made[id(node.false)]
        made[id(node)] = rule
    return rdr.SingleClassRDR(start_rule=made[id(kb.root)])


def _check_mcrdr(trees: int, per_tree: int) -> int:
    checked = 0
    for seed in range(trees):
        kb = mcrdr_kb(seed)
        peer = to_peer_mcrdr(kb)
        for case in cases(1000 + seed, per_tree):
            ours = set(classify_all(kb, case).conclusions)
            theirs = set(peer.classify(case))
            assert ours == theirs, f"tree {seed}, case {case}: rdrkit {ours}, ripple-down-rules {theirs}"
            checked += 1
    return checked


def _check_scrdr(trees: int, per_tree: int) -> int:
    checked = 0
    for seed in range(trees):
        kb = scrdr_kb(seed)
        peer = to_peer_scrdr(kb)
        for case in cases(2000 + seed, per_tree):
            ours = classify_all(kb, case).conclusions
            theirs = peer.classify(case)
            assert ours == (() if theirs is None else (theirs,)), f"tree {seed}, case {case}"
            checked += 1
    return checked


def test_mcrdr_conclusion_sets_equal_the_peers():
    assert _check_mcrdr(12, 25) == 300


def test_scrdr_conclusions_equal_the_peers():
    assert _check_scrdr(12, 25) == 300


def test_the_random_trees_exercise_stops_exceptions_and_empty_sets():
    # A differential test over trees that never stop, nest or give nothing would prove little.
    stopped = nested = empty = several = 0
    for seed in range(12):
        kb = mcrdr_kb(seed)
        for case in cases(1000 + seed, 25):
            result = classify_all(kb, case)
            stopped += bool(result.stopped)
            nested += any(len(p) > 1 for p in result.paths)
            empty += not result.conclusions
            several += len(result.conclusions) > 1
    assert min(stopped, nested, empty, several) > 10, (stopped, nested, empty, several)


@pytest.mark.slow
def test_thousands_of_cases_agree_with_the_peer():
    assert _check_mcrdr(100, 50) == 5000
    assert _check_scrdr(100, 50) == 5000
