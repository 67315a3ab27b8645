"""The expert of RDR knowledge acquisition, as a small public protocol (``rdrkit.Expert``).

``rdrkit fit`` shows an expert each case the knowledge base gets wrong, with the cornerstone
of the rule that gave the wrong conclusion, and asks for a rule that holds on the case and
not on the cornerstone. Whoever answers implements ``Expert``: the built-in automatic expert
here, the paper's simulated users (through the adapters in ``rdrkit.authoring.simulated``),
and a person (the teaching session's step-in dialog asks exactly this question).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from rdrkit.conditions import Condition, evaluate
from rdrkit.engine import Classification
from rdrkit.kb import Case, FeatureSpec, KnowledgeBase

__all__ = ["Query", "Answer", "Expert", "AutoExpert"]


@dataclass(frozen=True)
class Query:
    """A case the knowledge base gets wrong, and what an expert needs to write its rule.

    ``cornerstone`` is the case the wrong rule was added for (None: none is stored); the new
    rule must not hold on it. ``neighbours`` are the other labelled cases that reach the
    same place in the tree (a rule added here would change theirs too), as (case, expected).
    """

    kb: KnowledgeBase
    case: Case
    expected: str
    got: str
    cornerstone: Case | None
    classification: Classification
    features: tuple[FeatureSpec, ...] = ()
    neighbours: tuple[tuple[Case, str], ...] = ()


@dataclass(frozen=True)
class Answer:
    """An expert's rule: ``IF condition : conclusion``, with an optional note for provenance."""

    condition: Condition
    conclusion: str
    note: str | None = None


@runtime_checkable
class Expert(Protocol):
    """Anyone who can write a rule for a wrongly classified case.

    ``name`` goes into each rule's ``@added by=...`` (``auto``, ``sim:MC-FULL``,
    ``user:alice``). ``rule_for`` returns None to decline (the case stays wrong).
    """

    name: str

    def rule_for(self, query: Query) -> Answer | None: ...


def _holds(condition: Condition, case: Case) -> bool:
    try:
        return evaluate(condition, case)
    except KeyError:
        return False


class AutoExpert:
    """The built-in expert: a separating condition from the case/cornerstone difference.

    The candidates and their order are the teaching session's suggestions
    (``rdrkit.tui.rulecheck.suggest_conditions``: cut each differing feature at the roundest
    value between the two cases, ranked by stored cornerstones excluded, then by length). When
    the query carries neighbours, candidates are first ranked by what they would do to them:
    the neighbours it would fix (same expected conclusion) minus those it would break
    (correct now), the suggestion order breaking ties. A person has the same knowledge when
    they look at the other cases in the step-in dialog; without it, the order is the TUI's.
    """

    name = "auto"

    def __init__(self, limit: int = 64) -> None:
        self.limit = limit

    def rule_for(self, query: Query) -> Answer | None:
        from rdrkit.tui.rulecheck import suggest_conditions

        found = suggest_conditions(query.kb, query.case, query.cornerstone, query.features, limit=self.limit)
        if not found:
            return None
        best = found[0]
        if query.neighbours:
            scores = [self._score(s.condition, query) for s in found]
            best = found[max(range(len(found)), key=lambda i: (scores[i], -i))]
        return Answer(best.condition, query.expected)

    @staticmethod
    def _score(condition: Condition, query: Query) -> int:
        score = 0
        for case, expected in query.neighbours:
            if _holds(condition, case):
                if expected == query.expected:
                    score += 1
                elif expected == query.got:
                    score -= 1
        return score
