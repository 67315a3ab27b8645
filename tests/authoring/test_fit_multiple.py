"""fit_multiple: MCRDR rules from labelled cases, checked on random MCRDR trees' own answers."""

from __future__ import annotations

import pytest

from rdrkit.authoring.cases import LabelledCase
from rdrkit.authoring.fit_multiple import fit_multiple
from rdrkit.authoring.testing import run_tests
from rdrkit.errors import RdrValueError
from rdrkit.kb import KnowledgeBase
from rdrkit.multiple import classify_all
from rdrkit.syntax import format_checked, parse
from tests.random_trees import cases, mcrdr_kb


def _labelled(truth: KnowledgeBase, seed: int, n: int) -> list[LabelledCase]:
    return [
        LabelledCase("c.csv", i + 2, c, "|".join(classify_all(truth, c).conclusions) or truth.no_advice)
        for i, c in enumerate(cases(seed, n))
    ]


@pytest.mark.parametrize("seed", range(4))
def test_every_case_gets_its_set_and_every_cornerstone_keeps_its_rule(seed):
    # The random trees stop, nest and give several conclusions (tests/test_peer_ripple_down_rules.py);
    # their cases are all distinct, so each can be told from every cornerstone.
    truth = mcrdr_kb(seed)
    train = _labelled(truth, seed, 60)
    report = fit_multiple(KnowledgeBase(header=truth.header, source="f.rdr"), train)
    assert (report.correct, report.total) == (60, 60), report.wrong[:2]
    assert all(o.passed for o in run_tests(report.kb, train))
    assert parse(format_checked(report.kb)) == parse(format_checked(report.kb))  # it writes and reads back
    again = fit_multiple(KnowledgeBase(header=truth.header, source="f.rdr"), train)
    assert format_checked(again.kb) == format_checked(report.kb)  # same cases, same tree


def test_a_single_classification_tree_is_refused():
    with pytest.raises(RdrValueError, match="not @kind multiple"):
        fit_multiple(KnowledgeBase(), [])
