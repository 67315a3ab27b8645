"""Suggested conditions for a rule in a ``@kind multiple`` tree, ranked by what they change.

In MCRDR every stored cornerstone (of every rule) whose conclusions a new rule would change
is to be reviewed, so the best condition is the one that holds on the case and changes none.
The candidates are what ticking each row of the difference list adds (the case against the
cornerstone of the rule the new one goes under); one that would change a cornerstone is
also offered narrowed by a difference from the first it would change.
Pure, like ``rulecheck``: no Textual here.
"""

from __future__ import annotations

from dataclasses import dataclass

from rdrkit.conditions import And, Condition, evaluate
from rdrkit.errors import RdrkitError
from rdrkit.kb import Case, FeatureSpec, KnowledgeBase
from rdrkit.multiple import cornerstone_changes

__all__ = ["MultiSuggestion", "suggest_multiple"]

_TRIED = 10  # candidates whose changes are computed (each classifies every cornerstone twice)


@dataclass(frozen=True)
class MultiSuggestion:
    """A condition that holds on the case, and how many stored cornerstones it would change."""

    text: str
    condition: Condition
    changes: int


def _differences(case: Case, other: Case | None, features: tuple[FeatureSpec, ...]) -> list[Condition]:
    """What ticking each row of the difference list against ``other`` adds, as conditions
    (the differences first; without ``other``, every feature's test towards its range)."""
    from rdrkit.conditions import resolve_categories
    from rdrkit.syntax import parse_condition
    from rdrkit.tui.differences import rows_for

    categories = [name for name, value in case.items() if isinstance(value, str)]
    out: list[Condition] = []
    for row in rows_for(case, other, features):
        if not row.offers or not row.test:
            continue
        try:
            cond = resolve_categories(parse_condition(row.test), categories)
        except RdrkitError:
            continue
        if _holds(cond, case) and (other is None or not _holds(cond, other)):
            out.append(cond)
    return out


def _holds(condition: Condition, case: Case) -> bool:
    try:
        return evaluate(condition, case)
    except (RdrkitError, KeyError, TypeError, ValueError):
        return False


def suggest_multiple(
    kb: KnowledgeBase,
    case: Case,
    cornerstone: Case | None,
    conclusion: str,
    parent: str = "",
    features: tuple[FeatureSpec, ...] = (),
    *,
    limit: int = 6,
) -> tuple[MultiSuggestion, ...]:
    """Conditions for ``IF ... : conclusion`` under the rule at ``parent``, fewest changed
    cornerstones first, then shortest."""
    from rdrkit.syntax import format_condition

    def changed(cond: Condition) -> int | None:
        try:
            return len(cornerstone_changes(kb, case, cond, conclusion, parent))
        except RdrkitError:
            return None  # (a parent that does not hold: nothing to suggest under it)

    found: dict[str, MultiSuggestion] = {}
    for cond in _differences(case, cornerstone, features)[:_TRIED]:
        n = changed(cond)
        if n is None:
            continue
        found.setdefault(format_condition(cond), MultiSuggestion(format_condition(cond), cond, n))
        if n:
            first = cornerstone_changes(kb, case, cond, conclusion, parent)[0].cornerstone
            for extra in _differences(case, first, features)[:3]:
                narrower = And((cond, extra))
                m = changed(narrower)
                if m is not None and m < n:
                    text = format_condition(narrower)
                    found.setdefault(text, MultiSuggestion(text, narrower, m))
                    break
    ranked = sorted(found.values(), key=lambda s: (s.changes, len(s.text)))
    return tuple(ranked[:limit])
