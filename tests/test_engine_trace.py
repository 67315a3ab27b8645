"""``classify`` builds its trace when it is read: that trace, and everything else ``classify``
gives, equals what the eager walk of 0.2 gave (kept here as the reference), on any tree and
case, whatever the caller does to its case afterwards; and ``evaluate``/``features_read``,
read inline now for the commonest conditions, equal their 0.2 forms."""

from __future__ import annotations

import math
import pickle
from collections.abc import Iterator, Mapping

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.conditions import (
    And,
    Compare,
    Feature,
    FeatureTest,
    Group,
    Not,
    Number,
    Or,
    Truth,
    evaluate,
    features_read,
    walk,
)
from rdrkit.engine import Classification, TraceStep, classify
from rdrkit.errors import MissingFeatureError
from rdrkit.kb import Case, KnowledgeBase
from rdrkit.syntax import bundled_kb
from tests.profiles import examples
from tests.strategies import conditions, conditions_on, trees

FEATURES = ("x", "y", "b")
NUMBERS = (-1.0, 0.0, 0.5, 1.0)
VALUES = (*NUMBERS, 2.0, math.nan, True, False)


# ---- 0.2's evaluation and walk, the reference ------------------------------------------


def reference_evaluate(c, case):
    while isinstance(c, Group):
        c = c.inner
    if isinstance(c, Compare):
        left = c.left.value if isinstance(c.left, Number) else _value(case, c.left.name)
        right = c.right.value if isinstance(c.right, Number) else _value(case, c.right.name)
        return reference_compare(left, c.op, right)
    if isinstance(c, FeatureTest):
        return bool(_value(case, c.name))
    if isinstance(c, Truth):
        return c.value
    if isinstance(c, Not):
        return not reference_evaluate(c.operand, case)
    if isinstance(c, And):
        return all(reference_evaluate(o, case) for o in c.operands)
    if isinstance(c, Or):
        return any(reference_evaluate(o, case) for o in c.operands)
    raise TypeError(f"not a condition: {c!r}")


def reference_compare(a, op, b):
    if op == "<":
        return a < b
    if op == "<=":
        return a <= b
    if op == ">":
        return a > b
    if op == ">=":
        return a >= b
    if op == "==":
        return a == b
    if op == "!=":
        return a != b
    raise ValueError(f"unknown comparison operator {op!r}")


def _value(case, name):
    try:
        return case[name]
    except KeyError:
        raise MissingFeatureError(name, tuple(case)) from None


def reference_features(condition):
    seen = {}
    for c in walk(condition):
        if isinstance(c, FeatureTest):
            seen.setdefault(c.name)
        elif isinstance(c, Compare):
            for side in (c.left, c.right):
                if isinstance(side, Feature):
                    seen.setdefault(side.name)
    return tuple(seen)


def reference_classify(kb, case):
    """(conclusion, advice, classification_path, insertion_path, slot, trace) as 0.2 built them."""
    trace, node, path, conclusion, classification_path = [], kb.root, "", None, None
    while node is not None:
        held = reference_evaluate(node.condition, case)
        values = tuple((f, case[f]) for f in reference_features(node.condition) if f in case)
        trace.append(TraceStep(path, node, held, values))
        if held:
            conclusion, classification_path = node.conclusion, path
            node, path = node.true, path + "T"
        else:
            node, path = node.false, path + "F"
    if not trace:
        return (None, None, None, None, None, ())
    advice = None if conclusion is None or conclusion == kb.no_advice else conclusion
    slot = "true" if trace[-1].held else "false"
    return (conclusion, advice, classification_path, trace[-1].path, slot, tuple(trace))


def got(result: Classification) -> tuple:
    fields = (
        result.conclusion,
        result.advice,
        result.classification_path,
        result.insertion_path,
        result.slot,
    )
    return (*fields, result.trace)


class Reading(Mapping):
    """A mapping that is neither a dict nor a Case (its trace is built at once)."""

    def __init__(self, values):
        self.values = dict(values)

    def __getitem__(self, key):
        return self.values[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.values)

    def __len__(self) -> int:
        return len(self.values)


# ---- the properties ---------------------------------------------------------------------

_cases = st.lists(st.tuples(*[st.sampled_from(VALUES)] * len(FEATURES)), min_size=1, max_size=8)


@settings(max_examples=examples(1))
@given(
    trees(max_nodes=8, condition=conditions_on(FEATURES, NUMBERS)),
    _cases,
    st.sampled_from([dict, Case.of, Reading]),
)
def test_classify_and_its_trace_equal_the_eager_walk(root, rows, kind):
    kb = KnowledgeBase(root)
    for row in rows:
        case = kind(dict(zip(FEATURES, row, strict=True)))
        want = reference_classify(kb, case)
        result = classify(kb, case)
        assert got(result) == want
        assert result.trace is result.trace  # built once
        assert result == classify(kb, case) and hash(result) == hash(classify(kb, case))


@settings(max_examples=examples(0.5))
@given(trees(max_nodes=6, condition=conditions_on(FEATURES, NUMBERS)), _cases, _cases)
def test_the_trace_reads_the_case_as_it_was_when_classified(root, rows, later):
    kb = KnowledgeBase(root)
    case = dict(zip(FEATURES, rows[0], strict=True))
    want = reference_classify(kb, case)
    result = classify(kb, case)
    case.update(zip(FEATURES, later[0], strict=True))  # a caller reusing its dict
    case.pop("x")
    assert got(result) == want


@settings(max_examples=examples(1))
@given(trees(max_nodes=6, condition=conditions_on(FEATURES[:2], NUMBERS)), st.sampled_from(VALUES))
def test_a_missing_feature_is_the_same_error(root, value):
    kb = KnowledgeBase(root)
    case = {"x": value}  # no y
    try:
        want = reference_classify(kb, case)
    except MissingFeatureError as err:
        with pytest.raises(MissingFeatureError) as raised:
            classify(kb, case)
        assert str(raised.value) == str(err)
    else:
        assert got(classify(kb, case)) == want


@settings(max_examples=examples(2))
@given(conditions, st.dictionaries(st.sampled_from(["a", "b", "velocity", "x"]), st.sampled_from(VALUES)))
def test_evaluate_and_features_read_equal_their_reference(condition, case):
    assert features_read(condition) == reference_features(condition)
    try:
        want = reference_evaluate(condition, case)
    except MissingFeatureError as err:
        with pytest.raises(MissingFeatureError) as raised:
            evaluate(condition, case)
        assert str(raised.value) == str(err)
    else:
        assert evaluate(condition, case) == want
        assert type(evaluate(condition, case)) is type(want)


def test_an_unknown_operator_is_still_a_value_error():
    for op in ("=>", ["<"]):
        with pytest.raises(ValueError, match="unknown comparison operator"):
            evaluate(Compare(Feature("x"), op, Number(1)), {"x": 0})  # type: ignore[arg-type]  # a bad op, on purpose


@pytest.mark.parametrize("name", ["mc_full", "mc_half", "mc_quarter", "mc_middle"])
def test_the_paper_trees_on_a_grid(name):
    kb = bundled_kb(name)
    for p in (-1.2, -0.9, -0.6, -0.53, -0.2, 0.3, 0.6):
        for v in (-0.07, -0.01, 0.0, 0.01, 0.07):
            case = {"position": p, "velocity": v}
            assert got(classify(kb, case)) == reference_classify(kb, case)


def test_a_classification_reads_pickles_and_prints_as_before():
    kb = bundled_kb("mc_full")
    result = classify(kb, {"position": -0.5, "velocity": 0.01})
    again = pickle.loads(pickle.dumps(result))
    assert again == result and got(again) == got(result)
    fields = ("conclusion", "advice", "classification_path", "insertion_path", "slot", "trace", "kb")
    assert repr(result) == "Classification(" + ", ".join(f"{f}={getattr(result, f)!r}" for f in fields) + ")"
    match result:
        case Classification(conclusion, advice, _, _, slot, trace, _):
            assert (conclusion, advice, slot, len(trace)) == ("GO RIGHT", "GO RIGHT", "true", 2)
    made = Classification("A", "A", "", "", "true", (), kb)
    assert made.trace == () and made != result
    with pytest.raises(AttributeError):
        result.conclusion = "B"  # type: ignore[misc]  # a frozen value, on purpose


def test_an_empty_tree_has_an_empty_trace():
    result = classify(KnowledgeBase(), {"x": 1.0})
    assert got(result) == (None, None, None, None, None, ())
