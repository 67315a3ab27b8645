"""Multiple classification (MCRDR): classification, insertion by MCRDR practice, the review list."""

from __future__ import annotations

import pytest

from rdrkit.conditions import Compare, Feature, Number
from rdrkit.engine import add_rule as add_single
from rdrkit.engine import classify
from rdrkit.errors import CornerstoneConflictError, RdrValueError, RuleDoesNotHoldError
from rdrkit.kb import Case
from rdrkit.multiple import (
    Correction,
    add_rule,
    child_paths,
    classify_all,
    context_paths,
    cornerstone_changes,
    corrections,
    parent_path,
)
from rdrkit.syntax import format_checked, parse, parse_condition
from tests.random_trees import cases, mcrdr_kb

KB = parse("""\
@kind multiple
@feature x number [0, 10]
@feature y number [0, 10]
IF TRUE: EXPLORE
  IF x > 1: GO LEFT
    @cornerstone x=2, y=0
    IF x > 5: STOP
      @cornerstone x=6, y=0
    IF x > 7: GO RIGHT
      @cornerstone x=8, y=0
  IF y > 3: GO RIGHT
    @cornerstone x=0, y=4
""")


def c(**values: float) -> Case:
    return Case.of({"x": 0.0, "y": 0.0, **values})


@pytest.mark.parametrize(
    ("case", "want", "paths"),
    [
        (c(), ("EXPLORE",), ("",)),  # no exception holds: the root's conclusion
        (c(x=2), ("GO LEFT",), ("T",)),
        (c(x=2, y=4), ("GO LEFT", "GO RIGHT"), ("T", "TF")),  # every sibling is tried
        (c(x=6), (), ()),  # a stopping rule withdraws GO LEFT and gives nothing
        (c(x=6, y=4), ("GO RIGHT",), ("TF",)),
        (c(x=8), ("GO RIGHT",), ("TTF",)),  # STOP and GO RIGHT both hold: GO RIGHT replaces GO LEFT
        (c(x=8, y=4), ("GO RIGHT",), ("TTF", "TF")),  # one conclusion, from two rules
    ],
)
def test_a_case_gets_the_last_satisfied_rule_on_every_path(case, want, paths):
    result = classify_all(KB, case)
    assert result.conclusions == want
    assert result.paths == paths
    assert result.advice == tuple(w for w in want if w != "EXPLORE")


def test_stopping_rules_and_satisfied_rules_are_reported():
    result = classify_all(KB, c(x=8))
    assert result.stopped == ("TT",)
    assert result.satisfied == ("", "T", "TT", "TTF")
    assert classify_all(KB, c(x=8, y=4)).by_conclusion() == {"GO RIGHT": ("TTF", "TF")}


def test_a_root_that_fails_gives_nothing_and_an_empty_tree_gives_nothing():
    kb = parse("@kind multiple\nIF x > 5: A\n  IF y > 1: B\n")
    assert classify_all(kb, c()).conclusions == ()
    assert classify_all(kb, c(x=6, y=2)).conclusions == ("B",)
    assert classify_all(parse("@kind multiple\n"), c()).conclusions == ()


def test_single_classification_answers_as_a_one_element_set():
    kb = parse("IF TRUE: EXPLORE\n  IF x > 1: GO LEFT\n")
    assert classify_all(kb, c(x=2)).conclusions == ("GO LEFT",)
    assert classify_all(kb, c(x=2)).paths == ("T",)
    assert classify_all(parse("IF x > 1: A\n"), c()).conclusions == ()


def test_the_single_classification_engine_refuses_an_mcrdr_tree():
    with pytest.raises(RdrValueError, match=r"@kind multiple.*classify_all"):
        classify(KB, c())
    with pytest.raises(RdrValueError, match=r"@kind multiple.*rdrkit\.multiple\.add_rule"):
        add_single(KB, c(), parse_condition("x > -1"), "A")


def test_paths_name_parents_and_contexts():
    assert [p for p, _ in child_paths("T", KB.node_at("T"))] == ["TT", "TTF"]
    assert parent_path("TTF") == "T" and parent_path("TF") == "" and parent_path("") is None
    assert context_paths("TTF") == ("", "T")


# ---- insertion -----------------------------------------------------------------------------


def cond(text: str):
    return parse_condition(text)


def test_a_wrong_conclusion_is_stopped_under_the_rule_that_gave_it():
    case = c(x=3, y=9)  # GO LEFT and GO RIGHT; GO RIGHT is wrong here
    assert classify_all(KB, case).conclusions == ("GO LEFT", "GO RIGHT")
    done = add_rule(KB, case, cond("y > 8"), "STOP", parent="TF")
    assert done.path == "TFT"
    assert classify_all(done.kb, case).conclusions == ("GO LEFT",)
    assert done.changes == ()
    assert done.node.cornerstone == case


def test_a_wrong_conclusion_is_replaced_by_an_exception():
    case = c(x=3, y=9)
    done = add_rule(KB, case, cond("y > 8"), "DO NOTHING", parent="TF")
    assert classify_all(done.kb, case).conclusions == ("GO LEFT", "DO NOTHING")


def test_a_missing_conclusion_is_added_at_the_root_as_its_last_child():
    case = c(x=2, y=1)
    done = add_rule(KB, case, cond("y > 0.5 AND y < 2"), "DO NOTHING")
    assert done.path == "TFF"
    assert classify_all(done.kb, case).conclusions == ("GO LEFT", "DO NOTHING")
    text = format_checked(done.kb)
    assert text.endswith("  IF y > 0.5 AND y < 2: DO NOTHING\n    @cornerstone x=2, y=1\n")
    assert parse(text) == done.kb


def test_a_new_rule_may_refine_the_context_of_a_satisfied_rule():
    case = c(x=3)
    done = add_rule(KB, case, cond("x > 2.5 AND x < 4"), "DO NOTHING", parent="T")
    assert done.path == "TTFF"
    assert classify_all(done.kb, case).conclusions == ("DO NOTHING",)


def test_the_first_rule_of_an_empty_tree_is_its_root():
    empty = parse("@kind multiple\n")
    done = add_rule(empty, c(), cond("TRUE"), "EXPLORE")
    assert done.path == "" and classify_all(done.kb, c()).conclusions == ("EXPLORE",)


def test_refusals_say_why():
    with pytest.raises(RuleDoesNotHoldError, match="does not hold on the case"):
        add_rule(KB, c(), cond("x > 1"), "A")
    with pytest.raises(RuleDoesNotHoldError, match=r"path 'T' .*line 5.*does not hold"):
        add_rule(KB, c(), cond("y < 1"), "A", parent="T")
    with pytest.raises(RdrValueError, match="no rule at path 'TFFFF'"):
        add_rule(KB, c(), cond("y < 1"), "A", parent="TFFFF")
    with pytest.raises(RdrValueError, match="not @kind multiple"):
        add_rule(parse("IF TRUE: A\n"), c(), cond("TRUE"), "B")


def test_every_cornerstone_whose_conclusions_change_is_listed_for_review():
    case = c(x=9)
    # "x > 1" under the root also holds on GO LEFT's cornerstone (x=2) and on the others
    changes = cornerstone_changes(KB, case, cond("x > 1"), "DO NOTHING")
    assert [(ch.path, ch.before, ch.after) for ch in changes] == [
        ("T", ("GO LEFT",), ("GO LEFT", "DO NOTHING")),
        ("TT", (), ("DO NOTHING",)),
        ("TTF", ("GO RIGHT",), ("GO RIGHT", "DO NOTHING")),
    ]
    with pytest.raises(CornerstoneConflictError, match="3 cornerstone case"):
        add_rule(KB, case, cond("x > 1"), "DO NOTHING")
    done = add_rule(KB, case, cond("x > 1"), "DO NOTHING", accept_cornerstone_change=True)
    assert len(done.changes) == 3
    assert cornerstone_changes(KB, case, cond("x > 8.5"), "DO NOTHING") == ()


def test_corrections_follow_mcrdr_practice():
    case = c(x=3, y=9)  # GO LEFT, GO RIGHT
    assert corrections(KB, case, ["GO LEFT"]) == (Correction("stop", "TF", "STOP", "GO RIGHT"),)
    assert corrections(KB, case, ["GO LEFT", "DO NOTHING"]) == (
        Correction("replace", "TF", "DO NOTHING", "GO RIGHT"),
    )
    assert corrections(KB, case, ["GO LEFT", "GO RIGHT", "DO NOTHING"]) == (
        Correction("add", "", "DO NOTHING"),
    )
    assert corrections(KB, case, ["GO LEFT", "GO RIGHT"]) == ()


def test_random_insertions_keep_every_cornerstone_and_read_back():
    # The cornerstone requirement as an invariant: after any accepted insertion, every
    # cornerstone's conclusions are what they were, and the file reads back as the tree.
    kb = mcrdr_kb(3)
    added = 0
    for case in cases(7, 60):
        result = classify_all(kb, case)
        parent = result.paths[0] if result.paths else ""
        x = case["x"]
        try:
            done = add_rule(kb, case, Compare(Feature("x"), "==", Number(x)), "DO NOTHING", parent=parent)
        except (CornerstoneConflictError, RuleDoesNotHoldError):
            continue
        before = {p: classify_all(kb, n.cornerstone).conclusions for p, n in kb.nodes() if n.cornerstone}
        for p, conclusions in before.items():
            assert set(classify_all(done.kb, done.kb.node_at(p).cornerstone).conclusions) == set(conclusions)
        assert "DO NOTHING" in classify_all(done.kb, case).conclusions
        kb = done.kb
        added += 1
    assert added > 20
    assert parse(format_checked(kb)) == kb


def test_the_single_classification_engines_refuse_an_mcrdr_tree_by_name():
    # Each reads the tree as TRUE/FALSE children: given an MCRDR one it would answer wrongly.
    from rdrkit.classifier import BatchClassifier, compile_kb
    from rdrkit.lint.coverage import coverage

    for make in (compile_kb, BatchClassifier, lambda kb: coverage(kb, "rdrkit/MountainCar-v0", 10)):
        with pytest.raises(RdrValueError, match="@kind multiple"):
            make(KB)
