"""Multiple classification (MCRDR): classify a case into a set of conclusions, and add a rule.

A ``@kind multiple`` knowledge base is held in the same binary ``Node`` tree as a
single-classification one (docs/language.md, "Multiple classification"): a rule's first
child (exception) is in its TRUE slot and each next child in the FALSE slot of the child
before it. So a node's path still never changes, and everything that only walks the tree
(``KnowledgeBase.nodes``, ``node_at``, ``replace_node``, spans, comments) works unchanged;
what a FALSE step *means* is what differs: "the next sibling" instead of "tried when the rule
fails".

``classify_all`` gives the conclusions of either kind of tree (one or none for a single one),
so a command can speak both. ``add_rule`` is the one mutation of an MCRDR tree and enforces
the cornerstone requirement over every rule's cornerstone; ``cornerstone_changes`` lists the
cornerstones whose conclusions a new rule would change, for review.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, replace

from rdrkit.conditions import Condition, evaluate, resolve_categories
from rdrkit.errors import CornerstoneConflictError, RdrValueError, RuleDoesNotHoldError
from rdrkit.kb import Case, KnowledgeBase, Node, Provenance, Value

__all__ = [
    "STOP",
    "MultiClassification",
    "MultiInsertion",
    "CornerstoneChange",
    "Correction",
    "classify_all",
    "children",
    "child_paths",
    "parent_path",
    "context_paths",
    "add_rule",
    "cornerstone_changes",
    "corrections",
    "require_single",
]

STOP = "STOP"


@dataclass(frozen=True, slots=True)
class MultiClassification:
    """The result of classifying a case into a set of conclusions.

    ``conclusions`` are distinct, in the file order of the rules that gave them; ``paths``
    are those rules (the last satisfied rule on each path of the walk), one per rule, so a
    conclusion two rules give appears once in ``conclusions`` and twice in ``paths``.
    ``stopped`` are the satisfied stopping rules (STOP) that ended a path with no conclusion;
    ``satisfied`` every rule whose condition held, in file order. ``advice`` is the
    conclusions without the no-advice conclusion. For a single-classification tree these are
    its one classification node (or none).
    """

    conclusions: tuple[str, ...]
    advice: tuple[str, ...]
    paths: tuple[str, ...]
    stopped: tuple[str, ...]
    satisfied: tuple[str, ...]
    kb: KnowledgeBase

    def by_conclusion(self) -> dict[str, tuple[str, ...]]:
        """Each conclusion and the paths of the rules that give it."""
        out: dict[str, list[str]] = {c: [] for c in self.conclusions}
        for path in self.paths:
            out[self.kb.node_at(path).conclusion].append(path)
        return {c: tuple(p) for c, p in out.items()}


@dataclass(frozen=True, slots=True)
class CornerstoneChange:
    """A stored cornerstone whose conclusions a new rule would change."""

    path: str  # the rule that owns the cornerstone
    cornerstone: Case
    before: tuple[str, ...]
    after: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class MultiInsertion:
    """The outcome of ``add_rule``: the new tree, the new rule's path, and what it changed."""

    kb: KnowledgeBase
    path: str
    changes: tuple[CornerstoneChange, ...]

    @property
    def node(self) -> Node:
        return self.kb.node_at(self.path)


@dataclass(frozen=True, slots=True)
class Correction:
    """One way to correct a case's conclusions, by MCRDR practice (docs/language.md).

    ``action`` is ``"stop"`` (a STOP exception under the rule at ``parent`` that gave the
    wrong ``conclusion``), ``"replace"`` (an exception there concluding ``conclusion``
    instead) or ``"add"`` (a new rule concluding ``conclusion`` under ``parent``: the root,
    ``""``, or a satisfied rule whose context it refines).
    """

    action: str
    parent: str
    conclusion: str
    wrong: str | None = None  # the conclusion being stopped or replaced


# ---- the tree as MCRDR reads it -----------------------------------------------------------


def child_paths(path: str, node: Node) -> Iterator[tuple[str, Node]]:
    """The children (exceptions) of the rule ``node`` at ``path``, with their paths, in order."""
    child, child_path = node.true, path + "T"
    while child is not None:
        yield child_path, child
        child, child_path = child.false, child_path + "F"


def children(node: Node) -> Iterator[Node]:
    """The children (exceptions) of ``node`` under ``@kind multiple``, in file order."""
    return (c for _, c in child_paths("", node))


def parent_path(path: str) -> str | None:
    """The path of the rule whose child the rule at ``path`` is (None for the root).

    A rule's children are at its path and "T", then "TF", "TFF", ...: so the parent is the
    path without its trailing "F" steps and the "T" before them.
    """
    rest = path.rstrip("F")
    return rest[:-1] if rest else None


def context_paths(path: str) -> tuple[str, ...]:
    """The rules that must hold for the rule at ``path`` to be tried: its ancestors, root first."""
    out = []
    parent = parent_path(path)
    while parent is not None:
        out.append(parent)
        parent = parent_path(parent)
    return tuple(reversed(out))


# ---- classification --------------------------------------------------------------------------


def classify_all(kb: KnowledgeBase, case: Mapping[str, Value]) -> MultiClassification:
    """The conclusions of ``case``: MCRDR's under ``@kind multiple``, else the single one."""
    if not kb.header.multiple:
        from rdrkit.engine import classify

        result = classify(kb, case)
        one: tuple[str, ...] = () if result.classification_path is None else (result.classification_path,)
        given: tuple[str, ...] = () if result.conclusion is None else (result.conclusion,)
        advised: tuple[str, ...] = () if result.advice is None else (result.advice,)
        held = tuple(s.path for s in result.trace if s.held)
        return MultiClassification(given, advised, one, (), held, kb)
    giving: list[str] = []
    stopped: list[str] = []
    satisfied: list[str] = []
    root = kb.root
    if root is not None and evaluate(root.condition, case):
        stack: list[tuple[str, Node]] = [("", root)]
        while stack:
            path, node = stack.pop()
            satisfied.append(path)
            fired = [(p, c) for p, c in child_paths(path, node) if evaluate(c.condition, case)]
            if fired:
                stack.extend(reversed(fired))
            elif node.conclusion == STOP:
                stopped.append(path)
            else:
                giving.append(path)
    seen: dict[str, None] = {}
    for path in giving:
        seen.setdefault(kb.node_at(path).conclusion)
    no_advice = kb.header.no_advice_conclusion
    conclusions = tuple(seen)
    advice = tuple(c for c in conclusions if c != no_advice)
    return MultiClassification(conclusions, advice, tuple(giving), tuple(stopped), tuple(satisfied), kb)


def require_single(kb: KnowledgeBase, what: str) -> None:
    """Refuse an MCRDR tree where only single classification is implemented (a clear error)."""
    if kb.header.multiple:
        raise RdrValueError(
            f"{kb.source} is a multiple-classification knowledge base (@kind multiple): "
            f"{what} supports single classification only"
        )


# ---- adding a rule ----------------------------------------------------------------------------


def _with_child(kb: KnowledgeBase, parent: str, node: Node) -> tuple[KnowledgeBase, str]:
    """``kb`` with ``node`` as the last child of the rule at ``parent``, and its path."""
    owner = kb.node_at(parent)
    if owner.true is None:
        return kb.replace_node(parent, replace(owner, true=node)), parent + "T"
    last, tail = parent + "T", owner.true
    while tail.false is not None:
        last, tail = last + "F", tail.false
    return kb.replace_node(last, replace(tail, false=node)), last + "F"


def _changes(
    old: KnowledgeBase, new: KnowledgeBase, added: Node, parent: str | None
) -> tuple[CornerstoneChange, ...]:
    """The cornerstones whose conclusions differ between ``old`` and ``new`` (``old`` and ``added``).

    ``added`` is a leaf under the rule at ``parent`` (None: it is the root of ``new``), so a
    cornerstone on which its condition does not hold, or that does not reach ``parent``, is
    classified alike by both trees and is not classified again (``rdrkit fit`` adds
    thousands of candidate rules to trees of hundreds of cornerstones). A condition that
    cannot be evaluated on a cornerstone sends it through both trees, as every one went before.
    """
    out = []
    # The rules a case must satisfy to reach the new leaf: its parent and the parent's context.
    chain = (
        () if parent is None else tuple(old.node_at(p).condition for p in (*context_paths(parent), parent))
    )
    for path, node in old.nodes():
        if node.cornerstone is None:
            continue
        try:
            if not evaluate(added.condition, node.cornerstone):
                continue
            if not all(evaluate(c, node.cornerstone) for c in chain):
                continue
        except Exception:  # the classifications below raise or not, as they did
            pass
        try:
            was = classify_all(old, node.cornerstone)
            if parent is not None and parent not in was.satisfied:
                continue
            before, after = was.conclusions, classify_all(new, node.cornerstone).conclusions
        except KeyError:  # a cornerstone recorded before a feature existed: no answer to change
            continue
        if set(before) != set(after):
            out.append(CornerstoneChange(path, node.cornerstone, before, after))
    return tuple(out)


def _check_parent(kb: KnowledgeBase, case: Mapping[str, Value], parent: str) -> None:
    try:
        kb.node_at(parent)
    except KeyError:
        raise RdrValueError(f"there is no rule at path {parent!r} to add a child under") from None
    held = set(classify_all(kb, case).satisfied)
    if parent not in held:
        node = kb.node_at(parent)
        line = f" (line {node.line})" if node.line else ""
        raise RuleDoesNotHoldError(
            f"the rule at path {parent!r}{line} does not hold on the case, so a child under it "
            "would never be tried for it; add under the root or under a rule that holds"
        )


def cornerstone_changes(
    kb: KnowledgeBase, case: Mapping[str, Value], condition: Condition, conclusion: str, parent: str = ""
) -> tuple[CornerstoneChange, ...]:
    """The stored cornerstones whose conclusions would change if the rule were added.

    Computed exactly, by classifying every rule's cornerstone in the tree before and after.
    """
    new = add_rule(kb, case, condition, conclusion, parent=parent, accept_cornerstone_change=True)
    return new.changes


def add_rule(
    kb: KnowledgeBase,
    case: Mapping[str, Value],
    condition: Condition,
    conclusion: str,
    *,
    parent: str = "",
    provenance: Provenance | None = None,
    accept_cornerstone_change: bool = False,
) -> MultiInsertion:
    """Add ``IF condition : conclusion`` for ``case`` as the last child of the rule at ``parent``.

    ``parent`` is the rule that gave a wrong conclusion (to stop it, with ``STOP``, or
    replace it), or the root (``""``) or a satisfied rule whose context the new rule refines
    (to add a missing conclusion). The root of an empty tree is the first rule. Refuses a rule
    that does not hold on the case, a parent that does not hold on it, and, unless
    ``accept_cornerstone_change``, a rule that changes any rule's cornerstone's conclusions
    (``CornerstoneConflictError`` lists them).
    """
    if not kb.header.multiple:
        raise RdrValueError(f"{kb.source} is not @kind multiple; rdrkit.engine.add_rule adds to it")
    if not conclusion or not isinstance(conclusion, str):
        raise RdrValueError(f"a rule needs a conclusion such as 'GO LEFT' or STOP, got {conclusion!r}")
    # as the file reads it: a header category's value is a value (`parse_condition` cannot know)
    condition = resolve_categories(
        condition, [f.name for f in kb.header.features if f.categories is not None]
    )
    if not evaluate(condition, case):
        raise RuleDoesNotHoldError(
            "the new rule does not hold on the case it is for; a rule added for a case must be true on that case"
        )
    node = Node(
        condition,
        conclusion,
        cornerstone=case if isinstance(case, Case) else Case.of(case),
        provenance=provenance,
    )
    if kb.root is None:
        new, path = replace(kb, root=node), ""
    else:
        _check_parent(kb, case, parent)
        new, path = _with_child(kb, parent, node)
    changes = _changes(kb, new, node, None if kb.root is None else parent)
    if changes and not accept_cornerstone_change:
        listed = "; ".join(f"path {c.path!r}: {_set(c.before)} -> {_set(c.after)}" for c in changes)
        raise CornerstoneConflictError(
            f"the new rule would change the conclusions of {len(changes)} cornerstone case(s) ({listed}); "
            "review them, or test a feature where the case differs from them",
            (),
        )
    return MultiInsertion(new, path, changes)


def corrections(
    kb: KnowledgeBase, case: Mapping[str, Value], wanted: tuple[str, ...] | list[str] | set[str]
) -> tuple[Correction, ...]:
    """What to add so that ``case`` gets exactly ``wanted``, by MCRDR practice.

    Each wrong conclusion gets a ``stop`` (or, when a missing conclusion can take its place,
    a ``replace``) under each rule that gave it; each missing conclusion left over gets an
    ``add`` at the root. The author writes each rule's condition.
    """
    result = classify_all(kb, case)
    want = list(dict.fromkeys(wanted))
    missing = [c for c in want if c not in result.conclusions]
    out: list[Correction] = []
    for path in result.paths:
        given = kb.node_at(path).conclusion
        if given in want:
            continue
        if missing:
            out.append(Correction("replace", path, missing[0], given))
            missing = missing[1:]
        else:
            out.append(Correction("stop", path, STOP, given))
    out.extend(Correction("add", "", c) for c in missing)
    return tuple(out)


def _set(conclusions: tuple[str, ...]) -> str:
    return "{" + ", ".join(conclusions) + "}"
