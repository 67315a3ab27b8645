"""MCRDR's cornerstone review lists exactly the cornerstones whose conclusions a new rule changes.

``add_rule`` no longer classifies a cornerstone the new rule's condition does not hold on, or
that does not reach its parent (both trees give it the same conclusions). The oracle here
classifies every cornerstone in both trees, as the review did before.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from rdrkit.multiple import add_rule, classify_all
from rdrkit.syntax import parse
from tests.random_trees import cases, condition

DATA = Path(__file__).parent / "authoring" / "data" / "fit_multiple"


def _oracle(old, new):
    out = []
    for path, node in old.nodes():
        if node.cornerstone is not None:
            before = classify_all(old, node.cornerstone).conclusions
            after = classify_all(new, node.cornerstone).conclusions
            if set(before) != set(after):
                out.append((path, before, after))
    return out


@pytest.mark.parametrize("seed", range(6))
def test_the_review_lists_what_classifying_every_cornerstone_lists(seed):
    kb = parse((DATA / f"random{seed}.expected.rdr").read_text(), "f.rdr")
    rng = random.Random(seed)
    changed = 0
    for case in cases(1000 + seed, 40):
        held = classify_all(kb, case).satisfied
        rule = condition(rng)
        if not held or not _holds(rule, case):
            continue
        parent = rng.choice(held)
        conclusion = rng.choice(["GO LEFT", "GO RIGHT", "STOP"])
        done = add_rule(kb, case, rule, conclusion, parent=parent, accept_cornerstone_change=True)
        got = [(c.path, c.before, c.after) for c in done.changes]
        assert got == _oracle(kb, done.kb)
        changed += bool(got)
    assert changed  # some additions did change cornerstones: the comparison is not empty


def _holds(rule, case):
    from rdrkit.conditions import evaluate

    return evaluate(rule, case)
