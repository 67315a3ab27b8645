"""The one condition compiler equals ``evaluate``, on one case and on columns of cases."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.classifier.conditions import always, compile_condition, never
from rdrkit.conditions import evaluate
from rdrkit.errors import MissingFeatureError
from rdrkit.syntax import parse_condition
from tests.profiles import examples
from tests.strategies import conditions_on

FEATURES = ("x", "y", "b")
NUMBERS = (-1.0, 0.0, 0.5, 1.0)
VALUES = (*NUMBERS, 2.0, math.nan)
rows = st.lists(st.tuples(*[st.sampled_from(VALUES)] * len(FEATURES)), min_size=1, max_size=12)


@settings(max_examples=examples(2))
@given(conditions_on(FEATURES, NUMBERS), rows)
def test_compiled_conditions_equal_evaluate_on_values_and_on_arrays(condition, rows):
    test = compile_condition(condition, FEATURES)
    cases = [dict(zip(FEATURES, row, strict=True)) for row in rows]
    want = [evaluate(condition, case) for case in cases]
    assert [bool(test(case)) for case in cases] == want
    cols = {f: np.array([case[f] for case in cases]) for f in FEATURES}
    assert np.broadcast_to(test(cols), (len(cases),)).tolist() == want
    assert [bool(test(c)) for c in cases] == want  # columns untouched: in-place AND/OR is safe
    assert all(np.array_equal(cols[f], [c[f] for c in cases], equal_nan=True) for f in FEATURES)


def test_booleans_and_constants() -> None:
    assert compile_condition(parse_condition("1 == 1")) is always
    assert compile_condition(parse_condition("NOT TRUE OR 2 < 1")) is never
    assert compile_condition(parse_condition("FALSE AND x > 0")) is never  # folded: reads nothing
    test = compile_condition(parse_condition("left OR NOT front"))
    assert test({"left": False, "front": True}) is False
    cols = {"left": np.array([True, False, False]), "front": np.array([True, True, False])}
    assert test(cols).tolist() == [True, False, True]


def test_an_unknown_feature_is_refused_with_a_hint() -> None:
    with pytest.raises(MissingFeatureError, match="did you mean 'velocity'"):
        compile_condition(parse_condition("velocty > 0"), ("position", "velocity"))
