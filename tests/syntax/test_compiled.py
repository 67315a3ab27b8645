"""The compiled paths give exactly what the engine gives, single case and batch."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.compiled import BatchClassifier, compile_kb
from rdrkit.conditions import features_read
from rdrkit.engine import classify
from rdrkit.errors import MissingFeatureError, RdrValueError
from rdrkit.kb import KnowledgeBase
from rdrkit.syntax import BUNDLED, bundled_kb, parse
from tests.profiles import examples
from tests.strategies import trees

_values = st.one_of(st.booleans(), st.floats(allow_infinity=False), st.sampled_from([0.0, 1.0, -0.53, 0.5]))


def _features(kb):
    seen = {}
    for _, node in kb.nodes():
        for f in features_read(node.condition):
            seen.setdefault(f)
    return tuple(seen)


@settings(max_examples=examples(1.2))
@given(trees(max_nodes=8), st.data())
def test_compiled_and_batch_agree_with_the_engine(root, data):
    kb = KnowledgeBase(root)
    features = _features(kb)
    rows = (
        data.draw(st.lists(st.tuples(*[_values] * len(features)), min_size=1, max_size=20))
        if features
        else [()] * 3
    )
    compiled = compile_kb(kb)
    batch = BatchClassifier(kb, features)
    X = np.array([[float(v) for v in row] for row in rows], dtype=float).reshape(len(rows), len(features))
    got_concl, got_node = batch.classify(X), batch.node_index(X)
    for i, row in enumerate(rows):
        case = dict(zip(features, row, strict=False))
        want = classify(kb, case)
        assert compiled.conclusion(case) == want.conclusion
        assert (batch.conclusions[got_concl[i]] if got_concl[i] >= 0 else None) == want.conclusion
        assert (batch.paths[got_node[i]] if got_node[i] >= 0 else None) == want.classification_path


@pytest.mark.parametrize("name", BUNDLED)
def test_paper_kbs_on_a_grid(name):
    kb = bundled_kb(name)
    compiled = compile_kb(kb)
    features = [f.name for f in kb.header.features]
    rng = np.random.default_rng(1)
    X = rng.uniform(-1.2, 0.6, size=(500, len(features)))
    if name == "sc_avoid":
        X = np.column_stack(
            [rng.integers(0, 2, size=(500, 8)), rng.choice(np.arange(1, 5.5, 0.5), 500)]
        ).astype(float)
    batch = BatchClassifier(kb, features)
    got = batch.classify(X)
    for row, g in zip(X, got, strict=False):
        case = {
            f: (bool(v) if kb.header.feature(f).type == "bool" else float(v))
            for f, v in zip(features, row, strict=False)
        }
        want = classify(kb, case)
        assert compiled.conclusion(case) == want.conclusion == batch.conclusions[g]
        assert compiled.advice(case) == want.advice


def test_deep_trees_use_the_loop():
    depth = 1500
    kb = parse("".join("  " * i + f"IF x > {i}: C{i % 7}\n" for i in range(depth)))
    compiled = compile_kb(kb)
    for x in (-1, 10, 1499.5, 3000):
        assert compiled.conclusion({"x": x}) == classify(kb, {"x": x}).conclusion
    batch = BatchClassifier(kb, ["x"])
    assert batch.paths[batch.node_index(np.array([[3000.0]]))[0]] == "T" * (depth - 1)


def test_empty_tree_and_bad_input():
    empty = KnowledgeBase()
    assert compile_kb(empty).conclusion({}) is None
    assert list(BatchClassifier(empty, ["x"]).classify(np.zeros((3, 1)))) == [-1, -1, -1]
    kb = parse("IF x > 0 AND y: A\n")
    with pytest.raises(MissingFeatureError):
        BatchClassifier(kb, ["x"])
    with pytest.raises(RdrValueError):
        BatchClassifier(kb, ["x", "y"]).classify(np.zeros((2, 3)))
    with pytest.raises(KeyError):
        compile_kb(kb).conclusion({"x": 1.0})


def test_nan_is_treated_as_python_does():
    kb = parse("IF 1==1: A\n  IF x < 0: B\n    NO TRUE NODE\n    IF x: C\n")
    case = {"x": math.nan}
    assert compile_kb(kb).conclusion(case) == classify(kb, case).conclusion == "C"
    batch = BatchClassifier(kb, ["x"])
    assert batch.conclusions[batch.classify(np.array([[math.nan]]))[0]] == "C"
