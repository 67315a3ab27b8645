"""How a rule-based simulated user hands one of its rules to the agent's tree.

The user's tree scopes each rule by the path to it: ``IF velocity < 0: GO LEFT`` under
``IF position < -0.53`` means "moving left *on the left slope*". Handing over the firing
rule's condition alone lets that advice leak to every state where the car moves left, so
three readings are kept (``HANDOFFS``), chosen by a user-name option (``rules:mc_half+leaf``):

* ``path`` (the default): the user hands over the rules on its classification path, top
  down, one per interaction and each once, the scoping region rule included. This is how
  the paper's interaction counts come out (MC 2/3/3/3, the car 2: the number of non-root
  rules of each tree), and it follows Algorithm 1: the user's rule model classifies the
  case, and a rule is "created using" its cornerstone and passed on. The recommendation of
  the step is still the user's own conclusion for the case.
* ``scoped``: the firing rule only, once, scoped as below (no separate region rule).
* ``leaf``: the firing rule's own condition, unscoped: the reading that leaks.

In ``path`` and ``scoped`` a handed rule's condition is the conjunction of the conditions
that route a case to it in the user's tree (each ancestor that held, the negation of each
one that failed unless the rule's own condition already excludes it) and its own, so it
holds exactly where the user's tree reaches that rule: nothing leaks, wherever the agent's
tree puts it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from rdrkit.conditions import And, Compare, Condition, Group, Not, Truth, evaluate, features_read
from rdrkit.errors import RdrValueError, did_you_mean
from rdrkit.kb import KnowledgeBase

__all__ = ["HANDOFFS", "Handed", "handed_rules", "held_chain"]

HANDOFFS: tuple[str, ...] = ("path", "scoped", "leaf")


@dataclass(frozen=True)
class Handed:
    """What the user hands over for one node of its tree: the condition and the conclusion."""

    path: str
    condition: Condition
    conclusion: str


def held_chain(path: str) -> list[str]:
    """The node paths on the way to ``path`` whose rule held (TRUE edges), then ``path``.

    The root (``""``) is left out: it holds everywhere and is no rule of the user's.
    """
    chain = [path[:i] for i in range(1, len(path)) if path[i] == "T"]
    return chain + ([path] if path else [])


def _unwrap(condition: Condition) -> Condition:
    while isinstance(condition, Group):
        condition = condition.inner
    return condition


def _excludes(own: Condition, other: Condition) -> bool:
    """Whether no case satisfies both single-feature comparisons ``own`` and ``other``."""
    a, b = _unwrap(own), _unwrap(other)
    if not (isinstance(a, Compare) and isinstance(b, Compare) and a.numeric and b.numeric):
        return False
    fa, _, xa = a.normalised()
    fb, _, xb = b.normalised()
    if fa is None or fa != fb:
        return False
    # two half-lines (or points) on one axis meet iff they meet at one of these values
    points = {xa, xb, (xa + xb) / 2, min(xa, xb) - 1.0, max(xa, xb) + 1.0}
    points |= {math.nextafter(x, d) for x in (xa, xb) for d in (-math.inf, math.inf)}
    return not any(evaluate(a, {fa: p}) and evaluate(b, {fa: p}) for p in points)


def _scope(kb: KnowledgeBase, path: str) -> Condition:
    """The condition under which ``kb`` reaches the node at ``path`` and its rule holds."""
    own = kb.node_at(path).condition
    terms: list[Condition] = []
    for i in range(len(path)):
        ancestor = kb.node_at(path[:i]).condition
        if path[i] == "T":
            terms.append(ancestor)
        elif not _excludes(own, ancestor):
            terms.append(Not(ancestor))
    terms.append(own)
    flat: list[Condition] = []
    for term in terms:
        term = _unwrap(term)
        if not features_read(term) and evaluate(term, {}):
            continue  # holds everywhere (the root's 1==1)
        flat.extend(term.operands if isinstance(term, And) else (term,))
    if not flat:
        return Truth(True)
    return flat[0] if len(flat) == 1 else And(tuple(flat))


def handed_rules(kb: KnowledgeBase, handoff: str) -> dict[str, Handed]:
    """For every non-root node of ``kb``, what the user hands over for it under ``handoff``."""
    if handoff not in HANDOFFS:
        hint = did_you_mean(handoff, HANDOFFS)
        raise RdrValueError(
            f"unknown rule handoff {handoff!r}"
            + (f"; did you mean {hint!r}?" if hint else f" (known: {', '.join(HANDOFFS)})")
        )
    out = {}
    for path, node in kb.nodes():
        if not path:
            continue
        condition = node.condition if handoff == "leaf" else _scope(kb, path)
        out[path] = Handed(path, condition, node.conclusion)
    return out
