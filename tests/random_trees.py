"""Random knowledge bases over numeric conditions, single or multiple classification, from a seed.

Used by the peer test (tests/test_peer_ripple_down_rules.py) and the MCRDR tests: a tree is
built bottom up as frozen ``Node`` values (children of an MCRDR rule chained through the
FALSE slot, as the parser holds them), so trees are exactly what a file would give.
"""

from __future__ import annotations

import random

from rdrkit.conditions import And, Compare, Condition, Feature, Number, Or, Truth
from rdrkit.kb import Case, FeatureSpec, Header, KnowledgeBase, Node

FEATURES = ("x", "y", "z")
CONCLUSIONS = ("GO LEFT", "GO RIGHT", "DO NOTHING", "EXPLORE")
_OPS = ("<", "<=", ">", ">=")


def condition(rng: random.Random) -> Condition:
    """A comparison of a feature with a number on a coarse grid (so ties occur), or two joined."""

    def atom() -> Compare:
        return Compare(Feature(rng.choice(FEATURES)), rng.choice(_OPS), Number(rng.randint(0, 10) / 10))

    roll = rng.random()
    if roll < 0.7:
        return atom()
    if roll < 0.85:
        return And((atom(), atom()))
    return Or((atom(), atom()))


def _mcrdr_rule(rng: random.Random, depth: int, stop: bool) -> Node:
    kids = [_mcrdr_rule(rng, depth + 1, True) for _ in range(rng.choice((0, 0, 1, 2, 3)) if depth < 3 else 0)]
    chain: Node | None = None
    for kid in reversed(kids):
        chain = Node(kid.condition, kid.conclusion, kid.true, chain)
    conclusion = "STOP" if stop and rng.random() < 0.3 else rng.choice(CONCLUSIONS)
    return Node(condition(rng), conclusion, chain)


def header(kind: str | None) -> Header:
    features = tuple(FeatureSpec(f, "number", 0.0, 1.0) for f in FEATURES)
    return Header(features=features, kind=kind)


def mcrdr_kb(seed: int) -> KnowledgeBase:
    """A random ``@kind multiple`` tree: a root (TRUE or a condition), up to 3 levels of exceptions."""
    rng = random.Random(seed)
    top = [_mcrdr_rule(rng, 1, False) for _ in range(rng.randint(1, 5))]
    chain: Node | None = None
    for rule in reversed(top):
        chain = Node(rule.condition, rule.conclusion, rule.true, chain)
    root_condition = Truth(True) if rng.random() < 0.6 else condition(rng)
    return KnowledgeBase(Node(root_condition, rng.choice(CONCLUSIONS), chain), header("multiple"))


def scrdr_kb(seed: int, size: int = 12) -> KnowledgeBase:
    """A random binary tree of about ``size`` rules (TRUE/FALSE children)."""
    rng = random.Random(seed)

    def build(budget: int) -> Node | None:
        if budget <= 0:
            return None
        left = rng.randint(0, budget - 1)
        return Node(condition(rng), rng.choice(CONCLUSIONS), build(left), build(budget - 1 - left))

    return KnowledgeBase(build(rng.randint(1, size)), header(None))


def cases(seed: int, count: int) -> list[Case]:
    """``count`` cases on the conditions' grid and between its points."""
    rng = random.Random(seed)
    out = []
    for _ in range(count):
        values = {f: (rng.randint(0, 10) / 10 if rng.random() < 0.5 else rng.random()) for f in FEATURES}
        out.append(Case.of(values))
    return out
