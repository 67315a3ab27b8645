"""Checking a condition as it is typed, and suggesting conditions from the differences.

Both are pure functions of the tree, the current case and its cornerstone, so the editor
can call them on every keystroke and the tests can call them without a UI.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from rdrkit.conditions import (
    And,
    Compare,
    Condition,
    Feature,
    FeatureTest,
    Not,
    Number,
    Symbol,
    Truth,
    evaluate,
    features_read,
    resolve_categories,
)
from rdrkit.engine import classify, difference
from rdrkit.errors import MissingFeatureError, RdrkitError, RdrSyntaxError, did_you_mean
from rdrkit.kb import Case, FeatureSpec, KnowledgeBase, Value

__all__ = [
    "Check",
    "Suggestion",
    "check_condition",
    "parse_checked",
    "reaching_cornerstones",
    "stored_cornerstones",
    "suggest_conditions",
]


@dataclass(frozen=True)
class Check:
    """The verdict on a typed condition: parsed (or the error), holds on case / cornerstone."""

    condition: Condition | None
    error: str | None = None
    column: int | None = None
    holds_on_case: bool | None = None
    holds_on_cornerstone: bool | None = None

    @property
    def ok(self) -> bool:
        """Whether the rule may be committed as it stands (cornerstone review aside)."""
        return (
            self.condition is not None
            and self.holds_on_case is True
            and self.holds_on_cornerstone is not True
        )


@dataclass(frozen=True)
class Suggestion:
    """A condition that holds on the case and not on the cornerstone, and its ranking figure."""

    text: str
    condition: Condition
    excludes: int  # how many of the stored cornerstones that reach its place it does not hold on


def parse_checked(text: str, feature_names: tuple[str, ...] = ()) -> Condition | str:
    """``text`` parsed as a condition over ``feature_names``, or the message saying what is wrong."""
    from rdrkit.syntax import parse_condition

    try:
        condition = parse_condition(text)
    except RdrSyntaxError as err:
        where = f" (column {err.location.column})" if err.location.column else ""
        return err.message + (f" (hint: {err.hint})" if err.hint else "") + where
    if feature_names:
        for name in features_read(condition):
            if name not in feature_names:
                hint = did_you_mean(name, feature_names)
                msg = f"unknown feature {name!r}"
                return msg + (
                    f"; did you mean {hint!r}?" if hint else f" (features: {', '.join(feature_names)})"
                )
    return condition


def example_condition(case: Case | None, feature_names: tuple[str, ...] = ()) -> str:
    """A condition on this environment's own features, for a hint (``cart-velocity > 0`` for
    CartPole): a hint naming Mountain Car's ``velocity`` elsewhere is a feature that does not exist."""
    for name, value in (case or {}).items():
        if not isinstance(value, bool):
            return f"{name} > 0"
    if case:
        return next(iter(case))  # only Booleans: the feature itself is a condition
    return f"{feature_names[0]} > 0" if feature_names else "x > 0"


def check_condition(
    text: str, case: Case, cornerstone: Case | None, feature_names: tuple[str, ...] = ()
) -> Check:
    """Parse ``text`` and test it on the case and the cornerstone; never raises on bad input."""
    from rdrkit.syntax import parse_condition

    if not text.strip():
        return Check(None, f"type a condition, e.g. {example_condition(case, feature_names)}")
    try:
        condition = parse_condition(text)
    except RdrSyntaxError as err:
        msg = err.message + (f" (hint: {err.hint})" if err.hint else "")
        return Check(None, msg, err.location.column)
    # weather == rain: rain is a value where the case names weather's value.
    condition = resolve_categories(condition, [n for n, v in case.items() if isinstance(v, str)])
    known = tuple(feature_names) or tuple(case)
    for name in features_read(condition):
        if name not in case:
            hint = did_you_mean(name, known)
            msg = f"unknown feature {name!r}"
            msg += f"; did you mean {hint!r}?" if hint else f" (features: {', '.join(known)})"
            return Check(None, msg, text.find(name) + 1 if name in text else None)
    try:
        on_case = evaluate(condition, case)
        on_corner = None if cornerstone is None else _holds(condition, cornerstone)
    except (MissingFeatureError, TypeError, ValueError) as err:
        return Check(None, str(err))
    return Check(condition, None, None, on_case, on_corner)


def _holds(condition: Condition, case: Mapping[str, Value]) -> bool:
    try:
        return evaluate(condition, case)
    except KeyError:
        return False


def stored_cornerstones(kb: KnowledgeBase) -> tuple[Case, ...]:
    return tuple(n.cornerstone for _, n in kb.nodes() if n.cornerstone is not None)


def reaching_cornerstones(kb: KnowledgeBase, case: Case) -> tuple[Case, ...]:
    """The stored cornerstones that a new rule for ``case`` would be tried on.

    Only these can have their conclusion changed by it: the others leave the path to its
    place before they get there.
    """
    from rdrkit.engine import add_rule

    try:
        probe = add_rule(kb, case, Truth(True), kb.no_advice, accept_cornerstone_change=True)
    except RdrkitError:
        return ()
    where = probe.path
    return tuple(
        c for c in stored_cornerstones(kb) if any(t.path == where for t in classify(probe.kb, c).trace)
    )


def suggest_conditions(
    kb: KnowledgeBase,
    case: Case,
    cornerstone: Case | None,
    features: tuple[FeatureSpec, ...] = (),
    *,
    limit: int = 8,
) -> tuple[Suggestion, ...]:
    """Conditions built from how ``case`` differs from ``cornerstone``, best first.

    Each holds on the case and not on the cornerstone; they are ranked by how many of the
    stored cornerstones that reach the new rule's place they exclude (more is a narrower,
    safer rule), then by length. Without a
    cornerstone, every feature of the case is a difference, and a number is cut at the
    roundest value between it and the ends of the feature's range (``velocity < 0``).
    """
    from rdrkit.syntax import format_condition

    diffs: list[tuple[str, Value, Value | None]]  # (feature, the case's value, the cornerstone's)
    if cornerstone is None:
        diffs = [(name, value, None) for name, value in case.items()]
    else:
        diffs = [
            (d.feature, d.case_value, d.cornerstone_value)
            for d in difference(case, cornerstone)
            if d.case_value is not None
        ]
    per_feature: list[list[Condition]] = []
    for name, value, other in diffs:
        spec = next((f for f in features if f.name == name), None)
        found = _candidates(name, value, other, spec)
        if found:
            per_feature.append(found)
    candidates = [c for found in per_feature for c in found]
    if len(per_feature) >= 2:
        # Two differences at once: narrower than either, for when one alone is not enough.
        candidates.append(And((per_feature[0][0], per_feature[1][0])))
    stored = reaching_cornerstones(kb, case)
    # A rule that already held on the way down adds nothing as an exception to itself.
    seen: set[str] = {format_condition(t.node.condition) for t in classify(kb, case).trace if t.held}
    out: list[Suggestion] = []
    for cond in candidates:
        if not _holds(cond, case) or (cornerstone is not None and _holds(cond, cornerstone)):
            continue
        text = format_condition(cond)
        if text in seen:
            continue
        seen.add(text)
        out.append(Suggestion(text, cond, sum(1 for c in stored if not _holds(cond, c))))
    out.sort(key=lambda s: (-s.excludes, len(s.text)))
    return tuple(out[:limit])


def _candidates(name: str, value: Value, other: Value | None, spec: FeatureSpec | None) -> list[Condition]:
    if isinstance(value, bool):
        return [FeatureTest(name) if value else Not(FeatureTest(name))]
    if isinstance(value, str):  # a category: its value, or (with a cornerstone) not the other's
        if value == other:
            return []
        named: list[Condition] = [Compare(Feature(name), "==", Symbol(value))]
        if isinstance(other, str):
            named.append(Compare(Feature(name), "!=", Symbol(other)))
        return named
    if isinstance(other, str):
        return []
    v = float(value)
    if other is None or isinstance(other, bool):
        out: list[Condition] = []
        low = spec.low if spec is not None and spec.low is not None else None
        high = spec.high if spec is not None and spec.high is not None else None
        if high is not None and v < high:
            out.append(_cmp(name, "<", _roundest_between(v, high)))
        if low is not None and low < v:
            out.append(_cmp(name, ">", _roundest_between(low, v)))
        return out
    o = float(other)
    if v == o:
        return []
    op = ">" if v > o else "<"
    # The roundest number strictly between the two: the fewest digits that still separate
    # them; when written out it no longer does (values a few ulps apart), the cornerstone's own.
    cut = _cmp(name, op, _roundest_between(min(v, o), max(v, o)))
    if _holds(cut, {name: v}) and not _holds(cut, {name: o}):
        return [cut]
    return [_cmp(name, op, o)]


def _cmp(name: str, op: str, threshold: float) -> Compare:
    # The value is what the text says, so that the rule committed is the rule shown; the
    # caller re-checks it on the case and the cornerstone after this rounding.
    text = _num_text(threshold)
    return Compare(Feature(name), op, Number(float(text), text))


def _num_text(x: float) -> str:
    text = f"{x:.10g}"
    if float(text) != x:
        text = repr(x)  # the shortest text that reads back as this very number
    return "0" if text in ("-0", "0") else text


def _roundest_between(low: float, high: float) -> float:
    from rdrkit.tui.differences import roundest_between

    return roundest_between(low, high)


def changed_cornerstones(
    before: KnowledgeBase, after: KnowledgeBase, *, own: str | None = None
) -> tuple[tuple[str, Case, str | None], ...]:
    """The stored cornerstones whose conclusion differs between two trees (``own`` path left out).

    The same form as ``rdrkit.engine.affected_cornerstones``: (owner's path, case, conclusion after).
    """
    out = []
    for path, node in before.nodes():
        if node.cornerstone is None or path == own:
            continue
        then = classify(before, node.cornerstone).conclusion
        now = classify(after, node.cornerstone).conclusion
        if then != now:
            out.append((path, node.cornerstone, now))
    return tuple(out)
