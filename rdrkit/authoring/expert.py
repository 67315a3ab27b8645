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


def _excluded(condition: Condition, cornerstone: Case | None) -> bool:
    """Whether the condition holds on the cornerstone (so it may not be used)."""
    return cornerstone is not None and _holds(condition, cornerstone)


def best_cuts(query: Query) -> list[Condition]:
    """Per differing number feature, the threshold between case and cornerstone that does best.

    Sweeps the neighbours sorted by the feature: each gap between two neighbour values that
    lies between the case's value and the cornerstone's (or the range's end) is a cut; its
    score is the neighbours it would fix minus those it would break; the widest gap wins ties
    (the cut farthest from the cases on both sides). The threshold is the roundest number in
    the gap, as the suggestions round theirs.
    """
    from rdrkit.tui.rulecheck import _cmp, _roundest_between

    out: list[Condition] = []
    weights = [(1 if e == query.expected else -1 if e == query.got else 0) for _, e in query.neighbours]
    for name, value in query.case.items():
        if isinstance(value, (bool, str)):
            continue  # Booleans and categories: tested, not cut
        v = float(value)
        other = None if query.cornerstone is None else query.cornerstone.get(name)
        if isinstance(other, (bool, str)) or other == v:
            continue
        points = sorted(
            (float(c[name]), w)
            for (c, _), w in zip(query.neighbours, weights, strict=True)
            if name in c and not isinstance(c[name], bool)
        )
        for op in (">", "<"):
            if other is not None and (op == ">") != (v > float(other)):
                continue
            # Walk from the case's side outwards: the condition holds on the values passed.
            seq = [p for p in points if (p[0] <= v if op == ">" else p[0] >= v)]
            seq.sort(key=lambda p: -p[0] if op == ">" else p[0])
            limit = float(other) if other is not None else None
            best, best_key, total, i = None, None, 0, 0
            while i < len(seq):
                x = seq[i][0]
                while i < len(seq) and seq[i][0] == x:
                    total += seq[i][1]
                    i += 1
                nxt = (
                    seq[i][0]
                    if i < len(seq)
                    else (limit if limit is not None else x - 1 if op == ">" else x + 1)
                )
                lo, hi = (nxt, x) if op == ">" else (x, nxt)
                if limit is not None:
                    lo, hi = (max(lo, limit), hi) if op == ">" else (lo, min(hi, limit))
                if lo >= hi:
                    break
                key = (total, hi - lo)
                if best_key is None or key > best_key:
                    best_key, best = key, _roundest_between(lo, hi)
            if best is not None:
                out.append(_cmp(name, op, best))
    return out


def exact_cuts(query: Query) -> list[Condition]:
    """Per differing number feature, a cut at the exact value (its shortest exact spelling)."""
    from rdrkit.authoring.regiontext import number_text
    from rdrkit.conditions import Compare, Feature, Number

    out: list[Condition] = []
    for name, value in query.case.items():
        if isinstance(value, (bool, str)):
            continue  # Booleans and categories: tested, not cut
        v = float(value)
        other = None if query.cornerstone is None else query.cornerstone.get(name)
        if other is None:
            out += [Compare(Feature(name), op, Number(v, number_text(v))) for op in (">=", "<=")]
        elif not isinstance(other, (bool, str)) and float(other) != v:
            o = float(other)
            out.append(Compare(Feature(name), ">" if v > o else "<", Number(o, number_text(o))))
    return out


def _holds(condition: Condition, case: Case) -> bool:
    try:
        return evaluate(condition, case)
    except KeyError:
        return False


class AutoExpert:
    """The built-in expert: a separating condition from the case/cornerstone difference.

    The candidates and their order are the teaching session's suggestions
    (``rdrkit.tui.rulecheck.suggest_conditions``: cut each differing feature at the roundest
    value between the two cases, ranked by the reaching stored cornerstones it excludes, then
    by length). When
    the query carries neighbours, candidates are first ranked by what they would do to them:
    the neighbours it would fix (same expected conclusion) minus those it would break
    (correct now), the suggestion order breaking ties. A person has the same knowledge when
    they look at the other cases in the step-in dialog; without it, the order is the TUI's.
    """

    name = "auto"
    # The data-driven cut per feature (``best_cuts``) is offered after the suggestions, so
    # it wins only when it does strictly better on the neighbours.

    def __init__(self, limit: int = 64) -> None:
        self.limit = limit

    def rule_for(self, query: Query) -> Answer | None:
        from rdrkit.tui.rulecheck import suggest_conditions

        found = [
            s.condition
            for s in suggest_conditions(
                query.kb, query.case, query.cornerstone, query.features, limit=self.limit
            )
        ]
        if query.neighbours:
            found += [
                c for c in best_cuts(query) if _holds(c, query.case) and not _excluded(c, query.cornerstone)
            ]
        if not found:
            # Two values too close for a rounded threshold (-2 and -1.9999999999999998):
            # cut exactly at the cornerstone's value, or at the case's own.
            found = [
                c for c in exact_cuts(query) if _holds(c, query.case) and not _excluded(c, query.cornerstone)
            ]
        if not found:
            return None
        best = found[0]
        if query.neighbours:
            scores = [self._score(c, query) for c in found]
            best = found[max(range(len(found)), key=lambda i: (scores[i], -i))]
        return Answer(best, query.expected)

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
