"""Where each node's cornerstone case goes when classified: the facts the cornerstone rules use.

A node's cornerstone is the case it was added for. It must reach the node (every rule on the
path holds or fails as the path says) and satisfy the node's rule; and no exception added
later may hold on it unless its author accepted that change (docs/language.md, "Adding a rule").
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from rdrkit.conditions import evaluate
from rdrkit.errors import MissingFeatureError
from rdrkit.kb import Node, Value
from rdrkit.lint.paths import NodeFacts, TreeAnalysis

__all__ = ["CornerstoneRoute", "route"]


@dataclass(frozen=True)
class CornerstoneRoute:
    """How a node's cornerstone is classified.

    ``status``: ``"ok"`` (reaches the node, its rule holds, no exception takes it),
    ``"diverges"`` (``at`` is the ancestor where it leaves the path; ``held`` what that rule
    did), ``"fails"`` (reaches the node but the rule does not hold), ``"taken"`` (``by`` is the
    exception that holds on it), ``"missing"`` (it lacks ``feature``, read on the way).
    """

    status: str
    at: NodeFacts | None = None
    held: bool | None = None
    by: Node | None = None
    feature: str | None = None


def route(analysis: TreeAnalysis, f: NodeFacts) -> CornerstoneRoute | None:
    """The route of ``f``'s cornerstone (None when the node records none)."""
    case = f.node.cornerstone
    if case is None:
        return None
    try:
        # The context check is cheap and settles the usual case (the cornerstone does reach);
        # only otherwise walk the path to find where it leaves it.
        if not f.fires.holds_on(case):
            left = _divergence(analysis, f, case)
            if left is not None:
                return left
        n = f.node.true
        while n is not None:
            if evaluate(n.condition, case):
                return CornerstoneRoute("taken", by=n)
            n = n.false
    except MissingFeatureError as exc:
        return CornerstoneRoute("missing", feature=exc.feature)
    return CornerstoneRoute("ok")


def _divergence(analysis: TreeAnalysis, f: NodeFacts, case: Mapping[str, Value]) -> CornerstoneRoute | None:
    """Where a cornerstone leaves the path to its node; None when it does reach and fire it.

    (None happens for a case outside the declared domain, which the context check refuses.)
    Walks down from the root and stops where the case leaves: a case that leaves early costs
    little even at the bottom of a deep tree.
    """
    node: Node | None = analysis.facts[0].node
    for i, step in enumerate(f.path):
        assert node is not None  # f.path leads to f.node
        if analysis.multiple and step == "F":  # to the next sibling, whatever this one did
            node = node.false
            continue
        held = evaluate(node.condition, case)
        if held != (step == "T"):
            return CornerstoneRoute("diverges", at=analysis.by_path[f.path[:i]], held=held)
        node = node.true if step == "T" else node.false
    if not evaluate(f.node.condition, case):
        return CornerstoneRoute("fails")
    return None
