"""The RDR agent's model of advice: how it starts, and how a rule from the user goes in.

The tree starts as the single root ``IF TRUE : EXPLORE`` (the no-advice conclusion, no
cornerstone), carrying the environment's schema as its header, so an untaught agent gets no
advice and behaves as plain Q-learning. A rule goes in by the paper's insertion
(``rdrkit.engine.add_rule``: under the insertion node, the current case as cornerstone).

A simulated user cannot be asked to refine its rule, so when the rule would also hold on
the cornerstone of the node it refines, the change is accepted (``on_conflict="accept"``)
and the node's provenance notes it; the rule is never silently dropped, because the user
gives each rule once. The TUI asks its person instead and passes ``on_conflict="raise"``.

A ``@kind multiple`` model takes the rule under its root (``rdrkit.multiple.add_rule``): the
user's conclusion becomes one more acceptable action for the cases the rule covers, the
conclusions it had stay, and the agent chooses among them by its Q-values.
"""

from __future__ import annotations

from rdrkit.conditions import Condition, Truth
from rdrkit.engine import add_rule
from rdrkit.envs.schemas import schema_for
from rdrkit.errors import CornerstoneConflictError, RdrValueError
from rdrkit.kb import Case, KnowledgeBase, Node, Provenance

__all__ = ["CONFLICT_NOTE", "initial_kb", "insert_rule"]

CONFLICT_NOTE = "accepted a change to the refined node's cornerstone"


def initial_kb(env_id: str) -> KnowledgeBase:
    """The untaught agent's tree: ``IF TRUE : EXPLORE`` with the environment's header."""
    schema = schema_for(env_id)
    return KnowledgeBase(root=Node(Truth(True), schema.no_advice), header=schema.header())


def insert_rule(
    kb: KnowledgeBase,
    case: Case,
    condition: Condition,
    conclusion: str,
    provenance: Provenance,
    *,
    on_conflict: str = "accept",
) -> tuple[KnowledgeBase, str]:
    """(new tree, the new node's path) after adding the user's rule for ``case``."""
    if on_conflict not in ("accept", "raise"):
        raise RdrValueError(f"on_conflict must be 'accept' or 'raise', not {on_conflict!r}")
    if kb.header.multiple:
        return _insert_multiple(kb, case, condition, conclusion, provenance, on_conflict)
    try:
        insertion = add_rule(kb, case, condition, conclusion, provenance=provenance)
    except CornerstoneConflictError:
        if on_conflict == "raise":
            raise
        noted = Provenance(provenance.by, provenance.at, provenance.episode, provenance.step, CONFLICT_NOTE)
        insertion = add_rule(
            kb, case, condition, conclusion, provenance=noted, accept_cornerstone_change=True
        )
    return insertion.kb, insertion.path


def _insert_multiple(
    kb: KnowledgeBase,
    case: Case,
    condition: Condition,
    conclusion: str,
    provenance: Provenance,
    on_conflict: str,
) -> tuple[KnowledgeBase, str]:
    from rdrkit.multiple import add_rule as add_multiple

    try:
        done = add_multiple(kb, case, condition, conclusion, provenance=provenance)
    except CornerstoneConflictError:
        if on_conflict == "raise":
            raise
        noted = Provenance(provenance.by, provenance.at, provenance.episode, provenance.step, CONFLICT_NOTE)
        done = add_multiple(kb, case, condition, conclusion, provenance=noted, accept_cornerstone_change=True)
    return done.kb, done.path
