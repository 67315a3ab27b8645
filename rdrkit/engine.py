"""The paper's RDR algorithm: classify a case, and add a rule for a case.

``classify`` is a pure function of tree and case. ``add_rule`` is the one mutation of a
knowledge base (it returns the new one) and enforces the cornerstone requirement
(docs/language.md, "Adding a rule").
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields, replace

from rdrkit.conditions import Condition, evaluate, features_read, resolve_categories
from rdrkit.errors import CornerstoneConflictError, RdrValueError, RuleDoesNotHoldError
from rdrkit.kb import Case, KnowledgeBase, Node, Provenance, Value

__all__ = [
    "TraceStep",
    "Classification",
    "Difference",
    "Insertion",
    "classify",
    "difference",
    "add_rule",
    "remove_leaf",
    "affected_cornerstones",
]


@dataclass(frozen=True, slots=True)
class TraceStep:
    """One node evaluated on the way down: where, whether its rule held, what it read."""

    path: str
    node: Node
    held: bool
    values: tuple[tuple[str, Value], ...]


@dataclass(frozen=True, slots=True, init=False, eq=False, repr=False, match_args=False)
class Classification:
    """The result of classifying a case.

    ``conclusion`` is the classification node's conclusion, or None when no rule held.
    ``advice`` is the conclusion unless it is the no-advice conclusion (then None).
    ``slot`` is where a new rule for this case would go under the insertion node.
    ``trace`` is every node evaluated on the way down (``TraceStep``). It is built the
    first time it is read, from the tree, the path the walk took and the case as it was
    when classified: most callers want only the conclusion, and building the trace was
    most of ``classify``'s time.
    """

    conclusion: str | None
    advice: str | None
    classification_path: str | None
    insertion_path: str | None
    slot: str | None  # "true" | "false"; None for an empty tree
    kb: KnowledgeBase
    # The trace once read; until then the case it will read (a copy of a dict case).
    _trace: tuple[TraceStep, ...] | Mapping[str, Value]

    __match_args__ = ("conclusion", "advice", "classification_path", "insertion_path", "slot", "trace", "kb")

    def __init__(
        self,
        conclusion: str | None,
        advice: str | None,
        classification_path: str | None,
        insertion_path: str | None,
        slot: str | None,
        trace: tuple[TraceStep, ...] | None,
        kb: KnowledgeBase,
        case: Mapping[str, Value] | None = None,
    ) -> None:
        """The fields in their documented order; ``trace`` None builds it from ``case`` when read."""
        # The slots' own setters (what a frozen dataclass's object.__setattr__ ends in): a
        # classification is made per case, and this is a third of classify's time.
        s_conclusion, s_advice, s_classification, s_insertion, s_slot, s_kb, s_trace = _SETTERS
        s_conclusion(self, conclusion)
        s_advice(self, advice)
        s_classification(self, classification_path)
        s_insertion(self, insertion_path)
        s_slot(self, slot)
        s_kb(self, kb)
        s_trace(self, trace if trace is not None else case if case is not None else {})

    @property
    def trace(self) -> tuple[TraceStep, ...]:
        trace = self._trace
        if trace.__class__ is not tuple:  # not read yet: the case it reads
            trace = _trace_of(self.kb, self.insertion_path, self.slot, trace)  # type: ignore[arg-type]  # a case
            object.__setattr__(self, "_trace", trace)
        return trace

    def _fields(self) -> tuple[object, ...]:
        return (
            self.conclusion,
            self.advice,
            self.classification_path,
            self.insertion_path,
            self.slot,
            self.kb,
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Classification):
            return NotImplemented
        return self._fields() == other._fields() and self.trace == other.trace

    def __hash__(self) -> int:
        return hash(self._fields())  # equal values have equal fields, whatever their traces

    def __repr__(self) -> str:
        return (
            f"Classification(conclusion={self.conclusion!r}, advice={self.advice!r}, "
            f"classification_path={self.classification_path!r}, insertion_path={self.insertion_path!r}, "
            f"slot={self.slot!r}, trace={self.trace!r}, kb={self.kb!r})"
        )

    def _repr_html_(self) -> str:  # Jupyter's display (rdrkit/display.py)
        from rdrkit.display import classification_html

        return classification_html(self)

    @property
    def classification_node(self) -> Node | None:
        return None if self.classification_path is None else self.kb.node_at(self.classification_path)

    @property
    def insertion_node(self) -> Node | None:
        return None if self.insertion_path is None else self.kb.node_at(self.insertion_path)

    @property
    def new_node_path(self) -> str:
        """The path a rule added for this case will have."""
        if self.insertion_path is None:
            return ""
        return self.insertion_path + ("T" if self.slot == "true" else "F")

    @property
    def cornerstone(self) -> Case | None:
        node = self.classification_node
        return None if node is None else node.cornerstone


_SETTERS = tuple(getattr(Classification, f.name).__set__ for f in fields(Classification))


def _trace_of(
    kb: KnowledgeBase, insertion_path: str | None, slot: str | None, case: Mapping[str, Value]
) -> tuple[TraceStep, ...]:
    """The steps of the walk that ended at ``insertion_path`` (whose last rule held when
    ``slot`` is "true"): the node at each prefix of the path, and what its condition read."""
    if insertion_path is None or kb.root is None:
        return ()
    steps = []
    node: Node | None = kb.root
    last = len(insertion_path)
    for depth in range(last + 1):
        assert node is not None  # the path is one the walk took
        held = insertion_path[depth] == "T" if depth < last else slot == "true"
        values = tuple([(f, case[f]) for f in features_read(node.condition) if f in case])
        steps.append(TraceStep(insertion_path[:depth], node, held, values))
        node = node.true if held else node.false
    return tuple(steps)


@dataclass(frozen=True, slots=True)
class Difference:
    """A feature on which two cases differ (``None`` where one of them lacks the feature)."""

    feature: str
    case_value: Value | None
    cornerstone_value: Value | None


@dataclass(frozen=True, slots=True)
class Insertion:
    """The outcome of ``add_rule``: the new tree and the new node's path."""

    kb: KnowledgeBase
    path: str
    classification: Classification

    @property
    def node(self) -> Node:
        return self.kb.node_at(self.path)


def classify(kb: KnowledgeBase, case: Mapping[str, Value]) -> Classification:
    """Classify ``case`` by the paper's RDR algorithm (docs/language.md, "How a case is classified").

    A ``@kind multiple`` tree gives a set of conclusions: ``rdrkit.multiple.classify_all``.
    """
    node = kb.root
    if kb.header.kind == "multiple":
        raise _multiple(kb, "rdrkit.engine.classify", "rdrkit.multiple.classify_all")
    if node is None:
        return Classification(None, None, None, None, None, (), kb)
    path = ""
    conclusion: str | None = None
    classification_path: str | None = None
    while True:
        held = evaluate(node.condition, case)
        if held:
            conclusion, classification_path = node.conclusion, path
            child = node.true
        else:
            child = node.false
        if child is None:
            break
        path += "T" if held else "F"
        node = child
    advice = None if conclusion is None or conclusion == kb.header.no_advice_conclusion else conclusion
    slot = "true" if held else "false"
    # The trace is built when read, from a copy of the case as it is now (a Case cannot
    # change; any other mapping, which might, gets its trace now).
    kind = case.__class__
    if kind is dict:
        return Classification(conclusion, advice, classification_path, path, slot, None, kb, case.copy())  # type: ignore[attr-defined]  # a dict
    if kind is Case:
        return Classification(conclusion, advice, classification_path, path, slot, None, kb, case)
    trace = _trace_of(kb, path, slot, case)
    return Classification(conclusion, advice, classification_path, path, slot, trace, kb)


def difference(case: Mapping[str, Value], cornerstone: Mapping[str, Value] | None) -> tuple[Difference, ...]:
    """The features on which ``case`` and ``cornerstone`` differ, in the case's order."""
    if cornerstone is None:
        return ()
    out = [
        Difference(name, value, cornerstone.get(name))
        for name, value in case.items()
        if name not in cornerstone or cornerstone[name] != value
    ]
    out.extend(Difference(n, None, v) for n, v in cornerstone.items() if n not in case)
    return tuple(out)


def add_rule(
    kb: KnowledgeBase,
    case: Mapping[str, Value],
    condition: Condition,
    conclusion: str,
    *,
    provenance: Provenance | None = None,
    accept_cornerstone_change: bool = False,
) -> Insertion:
    """Add the rule ``IF condition : conclusion`` for ``case``, as the paper inserts it.

    The new node goes into the insertion node's TRUE slot if that node's rule held for the
    case, else its FALSE slot; the case becomes its cornerstone. Refuses a rule that does not
    hold on the case, and one that also holds on the classification node's cornerstone
    (unless ``accept_cornerstone_change``), listing the features where they differ.
    """
    if kb.header.kind == "multiple":
        raise _multiple(kb, "rdrkit.engine.add_rule", "rdrkit.multiple.add_rule")
    if not conclusion or not isinstance(conclusion, str):
        raise RdrValueError(f"a rule needs a conclusion such as 'GO LEFT', got {conclusion!r}")
    # as the file reads it: a header category's value is a value (`parse_condition` cannot know)
    condition = resolve_categories(
        condition, [f.name for f in kb.header.features if f.categories is not None]
    )
    if not evaluate(condition, case):
        raise RuleDoesNotHoldError(
            f"the new rule does not hold on the case it is for ({_show_case(case)}); "
            "a rule added for a case must be true on that case"
        )
    result = classify(kb, case)
    cornerstone = result.cornerstone
    if cornerstone is not None and not accept_cornerstone_change and _holds_on(condition, cornerstone):
        diffs = difference(case, cornerstone)
        where = result.classification_node
        line = f" (line {where.line})" if where is not None and where.line else ""
        listed = (
            ", ".join(
                f"{d.feature}: case {_fmt(d.case_value)} vs cornerstone {_fmt(d.cornerstone_value)}"
                for d in diffs
            )
            or "none: the two cases are equal, so no rule can tell them apart"
        )
        raise CornerstoneConflictError(
            f"the new rule also holds on the cornerstone case of the node it refines{line}, "
            f"so it would change that case's conclusion; test a feature where they differ: {listed}",
            diffs,
        )
    node = Node(
        condition=condition,
        conclusion=conclusion,
        cornerstone=case if isinstance(case, Case) else Case.of(case),
        provenance=provenance,
    )
    path = result.new_node_path
    return Insertion(kb.replace_node(path, node), path, result)


def remove_leaf(kb: KnowledgeBase, path: str) -> KnowledgeBase:
    """Undo an insertion: remove the leaf at ``path`` (a node with no children)."""
    node = kb.node_at(path)
    if node.true is not None or node.false is not None:
        raise RdrValueError(f"the node at path {path!r} has children; only a leaf can be removed")
    if path == "":
        return replace(kb, root=None)
    parent = kb.node_at(path[:-1])
    new_parent = replace(parent, true=None) if path[-1] == "T" else replace(parent, false=None)
    return kb.replace_node(path[:-1], new_parent)


def affected_cornerstones(
    kb: KnowledgeBase, case: Mapping[str, Value], condition: Condition, conclusion: str
) -> tuple[tuple[str, Case, str | None], ...]:
    """The stored cornerstones whose conclusion would change if the rule were added for ``case``.

    Each entry is (path of the node owning the cornerstone, the cornerstone, its conclusion
    after the change). Computed exactly, by classifying every cornerstone in the new tree.
    """
    try:
        new = add_rule(kb, case, condition, conclusion, accept_cornerstone_change=True).kb
    except RuleDoesNotHoldError:
        return ()
    out = []
    for path, node in kb.nodes():
        if node.cornerstone is None:
            continue
        before = classify(kb, node.cornerstone).conclusion
        after = classify(new, node.cornerstone).conclusion
        if before != after:
            out.append((path, node.cornerstone, after))
    return tuple(out)


def _multiple(kb: KnowledgeBase, what: str, instead: str) -> RdrValueError:
    return RdrValueError(
        f"{kb.source} is a multiple-classification knowledge base (@kind multiple), which {what} "
        f"does not read (it is single classification); use {instead}"
    )


def _holds_on(condition: Condition, case: Mapping[str, Value]) -> bool:
    try:
        return evaluate(condition, case)
    except KeyError:
        # A cornerstone recorded before a feature existed cannot satisfy a test of it.
        return False


def _fmt(value: Value | None) -> str:
    if value is None:
        return "(absent)"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return value  # a category value, by name
    return f"{value:g}"


def _show_case(case: Mapping[str, Value]) -> str:
    return ", ".join(f"{k}={_fmt(v)}" for k, v in case.items())
