"""``rdrkit fit`` on a ``@kind multiple`` knowledge base: MCRDR rules from labelled cases.

Each case whose set of conclusions is not its ``expected`` cell's (``A|B``; the no-advice
conclusion for none) is corrected by MCRDR practice (``rdrkit.multiple.corrections``): a wrong
conclusion is stopped or replaced by an exception under the rule that gave it, a missing one
is added under the root. The built-in expert writes each rule's condition:

1. the candidates are the teaching session's suggestions for how the case differs from the
   cornerstone of the rule the new one goes under (from the ends of each range at the root),
   then the data-driven cut per number feature (``rdrkit.authoring.expert.best_cuts``), then an
   exact cut; a cut that is the same over a feature's values or range (``taxi-row < 4.5`` of
   0..4, lint's RDR204) is not one;
2. each is tried on the cases that reach its place (those whose path holds the parent): the
   one that leaves the most of them right wins, the suggestion order breaking ties;
3. while the rule would change some rule's cornerstone's conclusions (MCRDR's review), it is
   narrowed by a condition that holds on the case and not on that cornerstone (up to eight
   times); a case no condition can tell from a cornerstone is left wrong, with the reason.

Passes repeat until every case is right, no rule could be added, or ``max_passes``. An empty
tree first gets the root ``IF 1 == 1 : <no-advice>``. Same cases, same tree: nothing is random.
"""

from __future__ import annotations

from collections.abc import Sequence

from rdrkit.authoring.cases import LabelledCase
from rdrkit.authoring.fit import FitReport, twin_reason
from rdrkit.authoring.testing import expected_set
from rdrkit.conditions import And, Compare, Condition, Feature, Number, evaluate
from rdrkit.errors import CornerstoneConflictError, MissingFeatureError, RdrValueError, RuleDoesNotHoldError
from rdrkit.kb import Case, FeatureSpec, KnowledgeBase, Node, Provenance
from rdrkit.multiple import MultiInsertion, classify_all

__all__ = ["fit_multiple"]

_NARROWINGS = 8


def _got(kb: KnowledgeBase, case: Case) -> str:
    return "|".join(classify_all(kb, case).conclusions) or kb.no_advice


def _right(kb: KnowledgeBase, lc: LabelledCase) -> bool:
    return expected_set(_got(kb, lc.case)) == expected_set(lc.expected)


def _same_set(a: str, b: str) -> bool:
    return expected_set(a) == expected_set(b)


def _named(node: Node) -> str:
    """A rule as a message names it: by its line, or (added by this fit) by its case's row."""
    if node.line:
        return f"line {node.line}"
    note = node.provenance.note if node.provenance is not None else None
    return f"the rule added for {note}" if note else "a rule added by this fit"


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
) -> tuple[MultiInsertion | None, str]:
    """The rule added, narrowed until no cornerstone changes; else (None, why)."""
    from rdrkit.multiple import add_rule
    from rdrkit.tui.rulecheck import suggest_conditions

    blank = KnowledgeBase(source=kb.source)
    for _ in range(_NARROWINGS + 1):
        try:
            done = add_rule(
                kb,
                lc.case,
                condition,
                conclusion,
                parent=parent,
                provenance=provenance,
                accept_cornerstone_change=True,
            )
        except (RuleDoesNotHoldError, CornerstoneConflictError, RdrValueError) as err:
            return None, f"the rule was refused: {err}"
        # A cornerstone that is the case itself (a rule added for it in an earlier step) is meant
        # to change: the case is being corrected.
        changes = [c for c in done.changes if c.cornerstone != lc.case]
        if not changes:
            return done, ""
        other = changes[0].cornerstone
        more = [
            s.condition
            for s in suggest_conditions(blank, lc.case, other, features, limit=8)
            if not _holds(s.condition, other)
        ]
        if not more:
            named = _named(kb.node_at(changes[0].path))
            return None, f"no condition tells it from the cornerstone of {named}, which it would change"
        parts = condition.operands if isinstance(condition, And) else (condition,)
        condition = And((*parts, more[0]))
    return None, f"the rule still changed cornerstones after {_NARROWINGS} narrowings"


class _Answers:
    """Each case's classification by the tree being fitted, kept as rules are added.

    A rule is added as a leaf, so only the cases its condition holds on can change (those on
    which it cannot be evaluated are classified again too): the rest keep their answers.
    """

    def __init__(self, kb: KnowledgeBase, cases: Sequence[LabelledCase]) -> None:
        self.kb = kb
        self.cases = cases
        self.of = [classify_all(kb, lc.case) for lc in cases]
        self.right = [self._is_right(i) for i in range(len(cases))]

    def _is_right(self, i: int) -> bool:
        return expected_set("|".join(self.of[i].conclusions) or self.kb.no_advice) == expected_set(
            self.cases[i].expected
        )

    def add(self, done: MultiInsertion) -> None:
        """The tree is now ``done.kb``, one rule more."""
        self.kb = done.kb
        for i in _touched(done.node.condition, [lc.case for lc in self.cases]):
            self.of[i] = classify_all(done.kb, self.cases[i].case)
            self.right[i] = self._is_right(i)

    def score(self, done: MultiInsertion, among: list[int]) -> int:
        """How many of the cases ``among`` the tree with the rule added gets right."""
        touched = set(_touched(done.node.condition, [self.cases[i].case for i in among]))
        return sum(
            _right(done.kb, self.cases[i]) if k in touched else self.right[i] for k, i in enumerate(among)
        )


def _touched(condition: Condition, cases: list[Case]) -> list[int]:
    """The indices of the cases a new leaf with ``condition`` may classify differently."""
    out = []
    for k, case in enumerate(cases):
        try:
            if not evaluate(condition, case):
                continue
        except Exception:  # classified again: it raises or not as a full classification does
            pass
        out.append(k)
    return out


def fit_multiple(
    kb: KnowledgeBase,
    cases: Sequence[LabelledCase],
    *,
    features: tuple[FeatureSpec, ...] = (),
    max_passes: int = 20,
) -> FitReport:
    """Add MCRDR rules to ``kb`` (``@kind multiple``) until ``cases`` get their conclusion sets."""
    from rdrkit.multiple import corrections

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
    answers = _Answers(kb, cases)
    while passes < max_passes:
        passes += 1
        progress = False
        for i, lc in enumerate(cases):
            if i in declined or answers.right[i]:
                continue
            wanted = [w.strip() for w in lc.expected.split("|") if w.strip()]
            for _ in range(2 * len(wanted) + 2 * len(answers.of[i].paths) + 2):
                steps = corrections(kb, lc.case, wanted)
                if not steps or answers.right[i]:
                    break
                step = steps[0]
                among = [j for j in range(len(cases)) if j != i and step.parent in answers.of[j].satisfied]
                neighbours = [cases[j] for j in among]
                best: tuple[int, int, MultiInsertion] | None = None
                under = kb.node_at(step.parent)
                why = (
                    f"no condition holds on the case and not on the cornerstone of {_named(under)}"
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
                    key = (answers.score(new, among), -rank)
                    if best is None or key > best[:2]:
                        best = (key[0], key[1], new)
                if best is None:
                    declined[i] = twin_reason(cases, i, _same_set) or why
                    break
                kb = best[2].kb
                answers.add(best[2])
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
