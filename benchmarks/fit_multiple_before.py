"""``rdrkit.authoring.fit_multiple`` as it was at d6d271b (0.3.0), kept for the A/B runs of
``bench_fit_multiple.py``: every candidate rule added twice (once to review, once with its
provenance), each candidate scored by classifying every neighbour again, every cornerstone
classified before and after each addition (``_changes_before``, swapped into
``rdrkit.multiple`` while this form runs). It builds the same tree as today's; the benchmark
checks that before it times the two.
"""

# ruff: noqa
# fmt: off

from __future__ import annotations

from collections.abc import Sequence

from rdrkit.authoring.cases import LabelledCase
from rdrkit.authoring.fit import FitReport
from rdrkit.authoring.testing import expected_set
from rdrkit.conditions import And, Compare, Condition, Feature, Number, evaluate
from rdrkit.errors import CornerstoneConflictError, MissingFeatureError, RdrValueError, RuleDoesNotHoldError
from rdrkit.kb import Case, FeatureSpec, KnowledgeBase, Node, Provenance

__all__ = ["fit_multiple"]

_NARROWINGS = 8


def _got(kb: KnowledgeBase, case: Case) -> str:
    from rdrkit.multiple import classify_all

    return "|".join(classify_all(kb, case).conclusions) or kb.no_advice


def _right(kb: KnowledgeBase, lc: LabelledCase) -> bool:
    return expected_set(_got(kb, lc.case)) == expected_set(lc.expected)


def _holds(condition: Condition, case: Case) -> bool:
    try:
        return evaluate(condition, case)
    except (KeyError, MissingFeatureError, RdrValueError):
        return False


def _candidates(
    kb: KnowledgeBase,
    lc: LabelledCase,
    parent: str,
    conclusion: str,
    neighbours: list[LabelledCase],
    features: tuple[FeatureSpec, ...],
) -> list[Condition]:
    from rdrkit.authoring.expert import Query, best_cuts, exact_cuts
    from rdrkit.engine import classify
    from rdrkit.multiple import STOP
    from rdrkit.tui.rulecheck import suggest_conditions

    cornerstone = kb.node_at(parent).cornerstone if parent else None
    blank = KnowledgeBase(source=kb.source)  # the suggestions' ranking reads a binary tree: none here
    found = [s.condition for s in suggest_conditions(blank, lc.case, cornerstone, features, limit=64)]
    wrong = kb.node_at(parent).conclusion if parent else None
    # For best_cuts: a neighbour the rule would fix is "+", one it would break "-".
    signs = []
    for n in neighbours:
        want = expected_set(n.expected)
        fixes = (wrong is not None and wrong not in want) if conclusion == STOP else conclusion in want
        signs.append((n.case, "+" if fixes else "-"))
    query = Query(blank, lc.case, "+", "-", cornerstone, classify(blank, lc.case), features, tuple(signs))
    found += best_cuts(query) if signs else []
    found += exact_cuts(query)
    out, seen = [], set()
    specs = {f.name: f for f in features}
    for c in found:
        if _constant(c, specs):
            continue  # a cut beyond the values (`taxi-row < 4.5` of 0..4): lint's RDR204, no rule
        if (
            _holds(c, lc.case)
            and not (cornerstone is not None and _holds(c, cornerstone))
            and repr(c) not in seen
        ):
            seen.add(repr(c))
            out.append(c)
    return out


def _constant(condition: Condition, specs: dict[str, FeatureSpec]) -> bool:
    """Whether some comparison of a number feature with a number in ``condition`` (itself or one
    of its AND's parts) is the same over all the feature's values: lint's RDR204."""
    import operator

    ops = {
        "<": operator.lt,
        "<=": operator.le,
        ">": operator.gt,
        ">=": operator.ge,
        "==": operator.eq,
        "!=": operator.ne,
    }
    parts = condition.operands if isinstance(condition, And) else (condition,)
    for c in parts:
        if not (isinstance(c, Compare) and isinstance(c.left, Feature) and isinstance(c.right, Number)):
            continue
        spec = specs.get(c.left.name)
        if spec is None or spec.type != "number" or c.op not in ops:
            continue
        k, op = c.right.value, ops[c.op]
        if spec.values:
            if len({op(float(v), k) for v in spec.values}) == 1:
                return True
        elif spec.low is not None and spec.high is not None:
            inside = spec.low < k < spec.high if c.op not in ("==", "!=") else spec.low <= k <= spec.high
            if not inside and op(spec.low, k) == op(spec.high, k):
                return True
    return False


def _narrowed(
    kb: KnowledgeBase,
    lc: LabelledCase,
    condition: Condition,
    conclusion: str,
    parent: str,
    features: tuple[FeatureSpec, ...],
    provenance: Provenance,
) -> tuple[KnowledgeBase | None, str]:
    """The tree with the rule added, narrowed until no cornerstone changes; else (None, why)."""
    from rdrkit.multiple import add_rule
    from rdrkit.tui.rulecheck import suggest_conditions

    blank = KnowledgeBase(source=kb.source)
    for _ in range(_NARROWINGS + 1):
        try:
            done = add_rule(kb, lc.case, condition, conclusion, parent=parent, accept_cornerstone_change=True)
        except (RuleDoesNotHoldError, CornerstoneConflictError, RdrValueError) as err:
            return None, f"the rule was refused: {err}"
        # A cornerstone that is the case itself (a rule added for it in an earlier step) is meant
        # to change: the case is being corrected.
        changes = [c for c in done.changes if c.cornerstone != lc.case]
        if not changes:
            new = add_rule(
                kb,
                lc.case,
                condition,
                conclusion,
                parent=parent,
                provenance=provenance,
                accept_cornerstone_change=True,
            )
            return new.kb, ""
        other = changes[0].cornerstone
        more = [
            s.condition
            for s in suggest_conditions(blank, lc.case, other, features, limit=8)
            if not _holds(s.condition, other)
        ]
        if not more:
            line = kb.node_at(changes[0].path).line or "?"
            return None, f"no condition tells it from the cornerstone of line {line}, which it would change"
        parts = condition.operands if isinstance(condition, And) else (condition,)
        condition = And((*parts, more[0]))
    return None, f"the rule still changed cornerstones after {_NARROWINGS} narrowings"


def _score(kb: KnowledgeBase, neighbours: list[LabelledCase]) -> int:
    return sum(_right(kb, n) for n in neighbours)


def fit_multiple(
    kb: KnowledgeBase,
    cases: Sequence[LabelledCase],
    *,
    features: tuple[FeatureSpec, ...] = (),
    max_passes: int = 20,
) -> FitReport:
    """Add MCRDR rules to ``kb`` (``@kind multiple``) until ``cases`` get their conclusion sets."""
    from rdrkit.multiple import classify_all, corrections

    if not kb.header.multiple:
        raise RdrValueError(
            f"{kb.source} is not @kind multiple; rdrkit.authoring.fit.fit builds a single tree"
        )
    if not features:
        from rdrkit.authoring.schema import schema_of

        features = schema_of(kb, None).features
    added = 0
    if kb.root is None:
        one = Number(1.0, "1")
        root = Node(
            Compare(one, "==", one), kb.no_advice, provenance=Provenance(by="fit:auto", note="default rule")
        )
        kb = kb.replace_node("", root)
        added = 1
    declined: dict[int, str] = {}
    passes = 0
    while passes < max_passes:
        passes += 1
        progress = False
        for i, lc in enumerate(cases):
            if i in declined or _right(kb, lc):
                continue
            wanted = [w.strip() for w in lc.expected.split("|") if w.strip()]
            for _ in range(2 * len(wanted) + 2 * len(classify_all(kb, lc.case).paths) + 2):
                steps = corrections(kb, lc.case, wanted)
                if not steps or _right(kb, lc):
                    break
                step = steps[0]
                neighbours = [
                    n
                    for j, n in enumerate(cases)
                    if j != i and step.parent in classify_all(kb, n.case).satisfied
                ]
                best: tuple[int, int, KnowledgeBase] | None = None
                under = kb.node_at(step.parent)
                why = (
                    f"no condition holds on the case and not on the cornerstone of line {under.line or '?'}"
                    if step.parent and under.cornerstone is not None
                    else "no condition holds on the case"
                )
                provenance = Provenance(by="fit:auto", note=lc.where)
                for rank, cond in enumerate(
                    _candidates(kb, lc, step.parent, step.conclusion, neighbours, features)
                ):
                    new, reason = _narrowed(kb, lc, cond, step.conclusion, step.parent, features, provenance)
                    if new is None:
                        why = reason
                        continue
                    key = (_score(new, neighbours), -rank)
                    if best is None or key > best[:2]:
                        best = (key[0], key[1], new)
                if best is None:
                    declined[i] = why
                    break
                kb = best[2]
                added += 1
                progress = True
        if not progress:
            break
    wrong = tuple(
        (lc, declined.get(i, f"still {_got(kb, lc.case)} after {passes} passes"))
        for i, lc in enumerate(cases)
        if not _right(kb, lc)
    )
    return FitReport(kb, added, passes, len(cases) - len(wrong), len(cases), wrong)


def _changes_before(old, new):
    """``rdrkit.multiple._changes`` of d6d271b: every cornerstone classified in both trees."""
    from rdrkit.multiple import CornerstoneChange, classify_all

    out = []
    for path, node in old.nodes():
        if node.cornerstone is None:
            continue
        try:
            before = classify_all(old, node.cornerstone).conclusions
            after = classify_all(new, node.cornerstone).conclusions
        except KeyError:  # a cornerstone recorded before a feature existed: no answer to change
            continue
        if set(before) != set(after):
            out.append(CornerstoneChange(path, node.cornerstone, before, after))
    return tuple(out)


def fit_multiple_before(kb, cases, *, features=(), max_passes=20):
    """The fit of d6d271b, with the cornerstone review of d6d271b."""
    import rdrkit.multiple as multiple

    now = multiple._changes
    multiple._changes = lambda old, new, *_: _changes_before(old, new)
    try:
        return fit_multiple(kb, cases, features=features, max_passes=max_passes)
    finally:
        multiple._changes = now
