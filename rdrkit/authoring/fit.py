"""Building a knowledge base from labelled cases the RDR way (``rdrkit fit``).

Each case the tree gets wrong is shown to an ``Expert`` with the cornerstone of the rule that
concluded; its rule goes where the paper's algorithm puts it (``rdrkit.engine.add_rule``,
which refuses a rule that holds on that cornerstone), with ``@added`` provenance naming the
expert and the case. Passes repeat until every case is right, the expert declines every
remaining one, or ``max_passes`` is reached. An empty tree first gets the default rule
``IF 1 == 1 : <no-advice>``.

Cases are bucketed by the tree slot they reach, so after a rule is added only the cases of
that slot are classified again, and an expert's neighbours are that bucket.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from rdrkit.authoring.cases import LabelledCase
from rdrkit.authoring.expert import Expert, Query
from rdrkit.authoring.testing import conclusion_of
from rdrkit.conditions import Compare, Number
from rdrkit.engine import add_rule, classify
from rdrkit.errors import CornerstoneConflictError, RuleDoesNotHoldError
from rdrkit.kb import FeatureSpec, KnowledgeBase, Node, Provenance

__all__ = ["FitReport", "fit", "twin_reason"]


@dataclass(frozen=True)
class FitReport:
    """What ``fit`` did: the new tree, rules added, passes, accuracy, and the cases left wrong."""

    kb: KnowledgeBase
    added: int
    passes: int
    correct: int
    total: int
    wrong: tuple[tuple[LabelledCase, str], ...]  # (case, why it is still wrong)

    @property
    def accuracy(self) -> float:
        return self.correct / self.total if self.total else 1.0


def _slot(result) -> str:
    return result.new_node_path


def fit(
    kb: KnowledgeBase,
    cases: Sequence[LabelledCase],
    expert: Expert,
    *,
    features: tuple[FeatureSpec, ...] = (),
    max_passes: int = 20,
) -> FitReport:
    """Add the expert's rules for ``cases`` to ``kb`` (see the module docstring).

    ``features`` default to ``kb``'s schema (its header, or its ``@env``), as ``rdrkit fit``
    gives them, so the API and the command build the same tree from the same cases.
    """
    from rdrkit.multiple import require_single

    require_single(kb, "fit")
    if not features:
        from rdrkit.authoring.schema import schema_of

        features = schema_of(kb, None).features
    added = 0
    if kb.root is None:
        one = Number(1.0, "1")
        root = Node(
            Compare(one, "==", one),
            kb.no_advice,
            provenance=Provenance(by=f"fit:{expert.name}", note="default rule"),
        )
        kb = kb.replace_node("", root)
        added = 1
    results = [classify(kb, lc.case) for lc in cases]
    buckets: dict[str, list[int]] = {}
    for i, r in enumerate(results):
        buckets.setdefault(_slot(r), []).append(i)
    declined: dict[int, str] = {}
    passes = 0
    while passes < max_passes:
        passes += 1
        progress = False
        for i, lc in enumerate(cases):
            result = results[i]
            got = conclusion_of(kb, result)
            if got == lc.expected or i in declined:
                continue
            slot = _slot(result)
            neighbours = tuple((cases[j].case, cases[j].expected) for j in buckets[slot] if j != i)
            query = Query(kb, lc.case, lc.expected, got, result.cornerstone, result, features, neighbours)
            answer = expert.rule_for(query)
            if answer is None:
                declined[i] = twin_reason(cases, i, str.__eq__) or f"{expert.name} gave no rule"
                continue
            if answer.conclusion != lc.expected:
                declined[i] = f"{expert.name} concludes {answer.conclusion}, the case expects {lc.expected}"
                continue
            note = f"{lc.where}" + (f": {answer.note}" if answer.note else "")
            try:
                insertion = add_rule(
                    kb,
                    lc.case,
                    answer.condition,
                    answer.conclusion,
                    provenance=Provenance(by=f"fit:{expert.name}", note=note),
                )
            except (CornerstoneConflictError, RuleDoesNotHoldError) as err:
                declined[i] = twin_reason(cases, i, str.__eq__) or f"{expert.name}'s rule was refused: {err}"
                continue
            kb = insertion.kb
            added += 1
            progress = True
            moved = buckets.pop(slot)
            for j in moved:
                results[j] = classify(kb, cases[j].case)
                buckets.setdefault(_slot(results[j]), []).append(j)
        if not progress:
            break
    # The results were kept per slot; classify once more so the report is the tree's own word.
    final = [conclusion_of(kb, classify(kb, lc.case)) for lc in cases]
    correct = sum(g == lc.expected for g, lc in zip(final, cases, strict=True))
    wrong = tuple(
        (lc, declined.get(i, f"still {g} after {passes} passes"))
        for i, (g, lc) in enumerate(zip(final, cases, strict=True))
        if g != lc.expected
    )
    return FitReport(kb, added, passes, correct, len(cases), wrong)


def twin_reason(cases: Sequence[LabelledCase], i: int, same: Callable[[str, str], bool]) -> str | None:
    """Why case ``i`` gets no rule when another row holds the same case with another answer.

    Two rows with one case and two answers (``same`` compares answers) cannot both be right,
    and "gave no rule" does not say why; None when there is no such row.
    """
    mine = cases[i].case.as_dict()
    for j, other in enumerate(cases):
        if j != i and not same(other.expected, cases[i].expected) and other.case.as_dict() == mine:
            return f"the same case as {other.where}, which expects {other.expected}: no rule can tell the two apart"
    return None
