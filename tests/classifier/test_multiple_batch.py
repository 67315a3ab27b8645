"""The batch classifier of @kind multiple trees equals rdrkit.multiple.classify_all row by row."""

from __future__ import annotations

import numpy as np
import pytest

from rdrkit.classifier import MultiBatchClassifier
from rdrkit.errors import RdrValueError
from rdrkit.multiple import classify_all
from rdrkit.syntax import bundled_kb, parse
from tests.random_trees import FEATURES, cases, mcrdr_kb


@pytest.mark.parametrize("seed", range(20))
def test_every_rule_gives_on_the_rows_classify_all_says(seed):
    kb = mcrdr_kb(seed)
    rows = cases(seed, 200)
    batch = MultiBatchClassifier(kb, FEATURES)
    gives = batch.gives(np.array([[c[f] for f in FEATURES] for c in rows]))
    for case, row in zip(rows, gives, strict=True):
        assert tuple(p for p, g in zip(batch.paths, row, strict=True) if g) == tuple(
            sorted(classify_all(kb, case).paths, key=batch.paths.index)
        )


def test_first_is_the_first_giving_rule_and_only_mcrdr_is_read():
    kb = bundled_kb("multiple/mc_multi")
    batch = MultiBatchClassifier(kb, ("position", "velocity"))
    X = np.array([[-1.15, -0.01], [0.55, 0.01], [-0.5, 0.0]])
    assert [batch.paths[i] if i >= 0 else None for i in batch.first(X)] == ["TF", None, "TFFF"]
    with pytest.raises(RdrValueError, match="not @kind multiple"):
        MultiBatchClassifier(parse("IF TRUE: A\n"))
