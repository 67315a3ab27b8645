"""The postfix programs (the one compiler's lowering for compiled code) equal ``evaluate``."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.classifier.conditions import OPS, Const, Lit, Neg, lower
from rdrkit.classifier.programs import compile_programs
from rdrkit.conditions import COMPARISON_OPS, And, Compare, Feature, Not, evaluate
from rdrkit.errors import MissingFeatureError
from rdrkit.syntax import parse_condition
from tests.profiles import examples
from tests.strategies import conditions_on

pytest.importorskip("numba")
from rdrkit.classifier.programs_kernel import compare, holds

FEATURES = ("x", "y", "b")
NUMBERS = (-1.0, 0.0, 0.5, 1.0)
VALUES = (*NUMBERS, 2.0, math.nan)
rows = st.lists(st.tuples(*[st.sampled_from(VALUES)] * len(FEATURES)), min_size=1, max_size=8)


def _run(conditions, cases):
    programs = compile_programs(conditions, FEATURES)
    stack = np.empty(programs.depth, dtype=np.bool_)
    return [
        [
            bool(holds(programs.code, programs.consts, programs.start, j, np.array(row), stack))
            for j in range(len(conditions))
        ]
        for row in cases
    ]


@settings(max_examples=examples(1))
@given(st.lists(conditions_on(FEATURES, NUMBERS), min_size=1, max_size=4), rows)
def test_programs_equal_evaluate(conditions, rows):
    cases = [dict(zip(FEATURES, row, strict=True)) for row in rows]
    want = [[evaluate(c, case) for c in conditions] for case in cases]
    assert _run(conditions, rows) == want


def test_two_features_nesting_and_nan() -> None:
    texts = ["(x > 0 OR y > 0) AND NOT (b AND x == 1)", "1 < x", "NOT x < 0.5", "NOT (b OR NOT y)"]
    # two features compared: not in the language's syntax, but a condition value may hold it
    pairs = [Compare(Feature("x"), op, Feature("y")) for op in COMPARISON_OPS]
    conditions = [parse_condition(t) for t in texts] + pairs + [Not(And((pairs[0], pairs[4])))]
    cases = [(0.0, 1.0, 1.0), (1.0, 1.0, 0.0), (math.nan, 0.0, 1.0), (2.0, math.nan, math.nan)]
    want = [[evaluate(c, dict(zip(FEATURES, row, strict=True))) for c in conditions] for row in cases]
    assert _run(conditions, cases) == want


def test_operator_codes_are_the_operators_of_ops() -> None:
    for code, op in enumerate(OPS.values()):
        for x in VALUES:
            for y in VALUES:
                assert compare(x, code, y) == op(x, y)


def test_lowering_normalises_once_and_keeps_negation() -> None:
    assert lower(parse_condition("(3 > x)")) == Lit("x", "<", 3.0)
    assert lower(parse_condition("b")) == Lit("b", "!=", 0.0)
    assert lower(parse_condition("NOT x < 3")) == Neg(Lit("x", "<", 3.0))  # not x >= 3: NaN
    assert lower(parse_condition("x > 1 OR NOT 1 == 1")) == Lit("x", ">", 1.0)
    assert lower(parse_condition("TRUE OR x > 1")) == Const(True)


def test_a_program_on_an_unknown_feature_is_refused() -> None:
    with pytest.raises(MissingFeatureError):
        compile_programs([parse_condition("speed > 3")], FEATURES)
