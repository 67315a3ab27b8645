"""The paper's rule-based users' trees, built by hand (independent of the parser)."""

from __future__ import annotations

from rdrkit.conditions import And, Compare, Feature, FeatureTest, Number, Or
from rdrkit.kb import KnowledgeBase, Node


def _cmp(f: str, op: str, v: float) -> Compare:
    return Compare(Feature(f), op, Number(v))


ONE = Compare(Number(1), "==", Number(1))


def mc_full() -> KnowledgeBase:
    left = Node(_cmp("velocity", "<=", 0), "GO LEFT")
    return KnowledgeBase(Node(ONE, "EXPLORE", true=Node(_cmp("velocity", ">", 0), "GO RIGHT", false=left)))


def mc_half() -> KnowledgeBase:
    rule = Node(
        _cmp("position", "<", -0.53),
        "GO RIGHT",
        true=Node(_cmp("velocity", ">=", 0), "GO RIGHT"),
        false=Node(_cmp("velocity", "<", 0), "GO LEFT"),
    )
    return KnowledgeBase(Node(ONE, "EXPLORE", true=rule))


def mc_middle() -> KnowledgeBase:
    rule = Node(
        And((_cmp("position", "<", -0.43), _cmp("position", ">", -0.63))),
        "GO RIGHT",
        true=Node(_cmp("velocity", ">=", 0), "GO RIGHT"),
        false=Node(_cmp("velocity", "<", 0), "GO LEFT"),
    )
    return KnowledgeBase(Node(ONE, "EXPLORE", true=rule))


def sc_avoid() -> KnowledgeBase:
    right = Or((FeatureTest("left"), FeatureTest("left-front-close")))
    rule = Node(Or((FeatureTest("right"), FeatureTest("right-front-close"))), "TURN LEFT", false=Node(right, "TURN RIGHT"))
    return KnowledgeBase(Node(ONE, "EXPLORE", true=rule))


BY_NAME = {"mc_full": mc_full, "mc_half": mc_half, "mc_middle": mc_middle, "sc_avoid": sc_avoid}
