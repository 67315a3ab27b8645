"""The batch classifier equals the engine, row by row and in its per-rule counts."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.classifier import BatchClassifier
from rdrkit.engine import classify
from rdrkit.errors import MissingFeatureError, RdrValueError
from rdrkit.kb import KnowledgeBase
from rdrkit.syntax import BUNDLED, bundled_kb, parse
from tests.profiles import examples
from tests.strategies import conditions_on, trees

FEATURES = ("x", "y", "b")
NUMBERS = (-1.0, 0.0, 0.5, 1.0)
VALUES = (*NUMBERS, 2.0, math.nan)


@settings(max_examples=examples(1))
@given(
    trees(max_nodes=12, condition=conditions_on(FEATURES, NUMBERS)),
    st.lists(st.tuples(*[st.sampled_from(VALUES)] * len(FEATURES)), max_size=40),
    st.integers(1, 16),
)
def test_batch_equals_the_engine_with_per_rule_counts(root, rows, block):
    kb = KnowledgeBase(root)
    batch = BatchClassifier(kb, FEATURES, block=block)  # small blocks: counts add up across them
    X = np.array(rows, dtype=float).reshape(len(rows), len(FEATURES))
    routing = batch.route(X)
    evaluated, fired, answered = Counter(), Counter(), Counter()
    for r, row in enumerate(rows):
        want = classify(kb, dict(zip(FEATURES, row, strict=True)))
        got = routing.node[r]
        assert (batch.paths[got] if got >= 0 else None) == want.classification_path
        assert (batch.conclusions[batch.classify(X[r : r + 1])[0]] if got >= 0 else None) == want.conclusion
        for step in want.trace:
            evaluated[step.path] += 1
            fired[step.path] += step.held
        answered[want.classification_path] += 1
    assert routing.evaluated.tolist() == [evaluated[p] for p in batch.paths]
    assert routing.fired.tolist() == [fired[p] for p in batch.paths]
    assert routing.answered.tolist() == [answered[p] for p in batch.paths]
    by_name = batch.route({f: X[:, j] for j, f in enumerate(FEATURES)})
    assert np.array_equal(by_name.node, routing.node) and np.array_equal(by_name.fired, routing.fired)


@pytest.mark.parametrize("name", BUNDLED)
def test_paper_kbs_on_their_feature_space(name):
    kb = bundled_kb(name)
    features = [f.name for f in kb.header.features]
    rng = np.random.default_rng(1)
    X = np.column_stack([rng.uniform(-1.2, 0.6, 500), rng.uniform(-0.07, 0.07, 500)])
    if name == "sc_avoid":
        X = np.column_stack([rng.integers(0, 2, size=(500, 8)), rng.choice(np.arange(1, 5.5, 0.5), 500)])
    batch = BatchClassifier(kb, features)
    for row, g in zip(X, batch.classify(X), strict=True):
        case = dict(zip(features, row.tolist(), strict=True))
        if name == "sc_avoid":
            case = {f: bool(v) if f != "velocity" else v for f, v in case.items()}
        assert batch.conclusions[g] == classify(kb, case).conclusion


def test_deep_tree_and_nan():
    depth = 1500
    kb = parse("".join("  " * i + f"IF x > {i}: C{i % 7}\n" for i in range(depth)))
    batch = BatchClassifier(kb, ["x"])
    assert batch.paths[batch.node_index(np.array([[3000.0]]))[0]] == "T" * (depth - 1)
    kb = parse("IF 1==1: A\n  IF x < 0: B\n    NO TRUE NODE\n    IF x: C\n")
    batch = BatchClassifier(kb, ["x"])
    assert batch.conclusions[batch.classify(np.array([[math.nan]]))[0]] == "C"


def test_empty_tree_and_bad_input():
    empty = BatchClassifier(KnowledgeBase(), ["x"])
    assert empty.classify(np.zeros((3, 1))).tolist() == [-1, -1, -1]
    assert empty.route(np.zeros((3, 1))).evaluated.tolist() == []
    kb = parse("IF x > 0 AND y: A\n")
    assert BatchClassifier(kb).features == ("x", "y")  # by default, the features the tree reads
    with pytest.raises(MissingFeatureError):
        BatchClassifier(kb, ["x"])
    with pytest.raises(RdrValueError, match=r"shape \(n, 2\)"):
        BatchClassifier(kb, ["x", "y"]).classify(np.zeros((2, 3)))
    with pytest.raises(MissingFeatureError):
        BatchClassifier(kb, ["x", "y"]).route({"x": np.zeros(2)})
    with pytest.raises(RdrValueError, match="differ in length"):
        BatchClassifier(kb, ["x", "y"]).route({"x": np.zeros(2), "y": np.zeros(3)})
    with pytest.raises(RdrValueError, match="distinct"):
        BatchClassifier(kb, ["x", "x"])
