"""The compiled single-case classifier gives exactly the conclusion the engine gives."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.classifier import compile_kb
from rdrkit.conditions import features_read
from rdrkit.engine import classify
from rdrkit.kb import KnowledgeBase
from rdrkit.syntax import BUNDLED, bundled_kb, parse
from tests.profiles import examples
from tests.strategies import trees

_values = st.one_of(st.booleans(), st.floats(allow_infinity=False), st.sampled_from([0.0, 1.0, -0.53, 0.5]))


@settings(max_examples=examples(0.8))
@given(trees(max_nodes=8), st.data())
def test_compiled_agrees_with_the_engine(root, data):
    kb = KnowledgeBase(root)
    features = tuple(dict.fromkeys(f for _, n in kb.nodes() for f in features_read(n.condition)))
    for row in data.draw(st.lists(st.tuples(*[_values] * len(features)), min_size=1, max_size=10)):
        case = dict(zip(features, row, strict=True))
        want = classify(kb, case)
        assert compile_kb(kb).conclusion(case) == want.conclusion
        assert compile_kb(kb).advice(case) == want.advice


@pytest.mark.parametrize("name", BUNDLED)
def test_paper_kbs(name):
    kb = bundled_kb(name)
    compiled = compile_kb(kb)
    rng = np.random.default_rng(1)
    for _ in range(300):
        case = {
            f.name: bool(rng.integers(2)) if f.type == "bool" else float(rng.uniform(-1.2, 5))
            for f in kb.header.features
        }
        want = classify(kb, case)
        assert (compiled.conclusion(case), compiled.advice(case)) == (want.conclusion, want.advice)


def test_deep_trees_use_the_loop():
    depth = 1500
    kb = parse("".join("  " * i + f"IF x > {i}: C{i % 7}\n" for i in range(depth)))
    compiled = compile_kb(kb)
    for x in (-1, 10, 1499.5, 3000):
        assert compiled.conclusion({"x": x}) == classify(kb, {"x": x}).conclusion


def test_empty_tree_missing_feature_and_nan():
    assert compile_kb(KnowledgeBase()).conclusion({}) is None
    with pytest.raises(KeyError):
        compile_kb(parse("IF x > 0 AND y: A\n")).conclusion({"x": 1.0})
    kb = parse("IF 1==1: A\n  IF x < 0: B\n    NO TRUE NODE\n    IF x: C\n")
    case = {"x": math.nan}
    assert compile_kb(kb).conclusion(case) == classify(kb, case).conclusion == "C"


def test_the_single_case_path_and_the_compiler_import_no_numpy():
    import subprocess
    import sys

    code = (
        "import sys; from rdrkit.classifier import compile_kb, compile_condition; "
        "from rdrkit.syntax import bundled_kb; compile_kb(bundled_kb('mc_full')); "
        "print('numpy' in sys.modules)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.stdout.strip() == "False", proc.stderr
