"""What is known at each node of a tree: the exact constraints of reaching it and firing it.

Reaching a node means every rule on the way held (TRUE steps) or failed (FALSE steps); its
rule *fires* when it is reached and its condition holds. Under ``@kind multiple`` a FALSE step
is to the next sibling, which is tried whatever the one before did: reaching a node there means
every rule above it (its parent, the parent's parent, ...) held. The walk is iterative (trees can be
thousands deep) and shares each parent's reasoning context with both children.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from rdrkit.conditions import Condition
from rdrkit.kb import KnowledgeBase, Node
from rdrkit.lint.reasoning import Context, Domain

__all__ = ["NodeFacts", "TreeAnalysis", "exception_chain"]


@dataclass(eq=False)
class NodeFacts:
    """One node with its path constraints.

    ``entry`` holds when the node is evaluated; ``fires`` when its rule holds there;
    ``falls`` when it is evaluated and its rule fails (what its FALSE child sees, under
    ``@kind single``). ``refines`` is the node whose conclusion stands when this one is
    evaluated (the last ancestor whose rule held: under ``@kind multiple``, its parent); None
    when no rule has held yet. ``parent`` is the node before it on its path (under ``@kind
    multiple`` a FALSE step's is the previous sibling).
    """

    path: str
    node: Node
    parent: NodeFacts | None
    entry: Context
    refines: NodeFacts | None

    @cached_property
    def fires(self) -> Context:
        return self.entry.assume(self.node.condition, True)

    @cached_property
    def falls(self) -> Context:
        return self.entry.assume(self.node.condition, False)

    @property
    def line(self) -> int | None:
        return self.node.line

    def ancestors(self) -> list[NodeFacts]:
        """From the root down to the parent."""
        out: list[NodeFacts] = []
        p = self.parent
        while p is not None:
            out.append(p)
            p = p.parent
        return out[::-1]


def exception_chain(node: Node) -> list[Node]:
    """The exceptions tried when ``node`` fires: its TRUE child, then that child's FALSE chain."""
    out: list[Node] = []
    n = node.true
    while n is not None:
        out.append(n)
        n = n.false
    return out


class TreeAnalysis:
    """Path constraints of every node of a tree, in file order."""

    def __init__(self, kb: KnowledgeBase | None, domain: Domain) -> None:
        self.domain = domain
        self.multiple = kb is not None and kb.header.multiple
        self.facts: list[NodeFacts] = []
        self.by_path: dict[str, NodeFacts] = {}
        if kb is None or kb.root is None:
            return
        stack: list[tuple[str, Node, NodeFacts | None, Context, NodeFacts | None]] = [
            ("", kb.root, None, domain.top(), None)
        ]
        while stack:
            path, node, parent, entry, refines = stack.pop()
            f = NodeFacts(path, node, parent, entry, refines)
            if node.cornerstone is not None and f.fires.seed(node.cornerstone):
                f.entry.seed(node.cornerstone)  # the case a rule was added for proves it fires
            self.facts.append(f)
            self.by_path[path] = f
            if node.false is not None:
                # the next sibling under @kind multiple: tried where this one was, held or not
                stack.append((path + "F", node.false, f, f.entry if self.multiple else f.falls, refines))
            if node.true is not None:
                stack.append((path + "T", node.true, f, f.fires, f))

    def blocker(self, facts: NodeFacts, condition: Condition) -> tuple[NodeFacts, bool] | None:
        """The first step on the way to ``facts`` after which ``condition`` cannot hold.

        Returns (ancestor, held): the ancestor whose rule holding (``held``) or failing
        rules the condition out; None when the condition is unsatisfiable on its own.
        """
        ctx = self.domain.top().assume(condition)
        if not ctx.satisfiable:
            return None
        for anc in facts.ancestors():
            held = facts.path[len(anc.path)] == "T"
            if self.multiple and not held:
                continue  # a sibling: its rule holding or not says nothing about the next one
            ctx = ctx.assume(anc.node.condition, held)
            if not ctx.satisfiable:
                return anc, held
        return None
