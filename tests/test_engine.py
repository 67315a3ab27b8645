"""The RDR algorithm of docs/language.md ("How a case is classified") on hand-built trees (no parser needed)."""

import pytest

from rdrkit.conditions import Compare, Feature, Number, Truth
from rdrkit.engine import add_rule, affected_cornerstones, classify, difference, remove_leaf
from rdrkit.errors import CornerstoneConflictError, RuleDoesNotHoldError
from rdrkit.kb import Case, KnowledgeBase, Node


def cmp(name, op, value):
    return Compare(Feature(name), op, Number(value))


MC_FULL = KnowledgeBase(
    Node(
        Compare(Number(1), "==", Number(1)),
        "EXPLORE",
        true=Node(cmp("velocity", ">", 0), "GO RIGHT", false=Node(cmp("velocity", "<=", 0), "GO LEFT")),
    )
)


def test_classify_follows_true_then_false_children():
    r = classify(MC_FULL, {"position": -0.5, "velocity": -0.01})
    assert r.conclusion == "GO LEFT"
    assert r.classification_path == "TF"
    assert r.insertion_path == "TF"
    assert r.slot == "true"
    assert [(t.path, t.held) for t in r.trace] == [("", True), ("T", False), ("TF", True)]
    assert r.trace[1].values == (("velocity", -0.01),)


def test_no_advice_conclusion_gives_no_advice():
    kb = KnowledgeBase(Node(Truth(True), "EXPLORE"))
    r = classify(kb, {})
    assert r.conclusion == "EXPLORE" and r.advice is None and r.slot == "true"


def test_root_that_fails_gives_no_conclusion_and_false_slot():
    kb = KnowledgeBase(Node(cmp("x", ">", 1), "A"))
    r = classify(kb, {"x": 0})
    assert r.conclusion is None and r.classification_path is None
    assert r.insertion_path == "" and r.slot == "false" and r.new_node_path == "F"


def test_add_rule_inserts_at_insertion_node_slot_with_cornerstone():
    case = Case.of(position=-1.0, velocity=-0.01)
    ins = add_rule(MC_FULL, case, cmp("position", "<", -0.9), "GO RIGHT")
    assert ins.path == "TFT"
    assert ins.node.cornerstone == case
    assert classify(ins.kb, case).conclusion == "GO RIGHT"
    # the old tree is unchanged (values, not mutation)
    assert classify(MC_FULL, case).conclusion == "GO LEFT"


def test_add_rule_refuses_rule_false_on_case():
    with pytest.raises(RuleDoesNotHoldError):
        add_rule(MC_FULL, Case.of(velocity=0.5), cmp("velocity", "<", 0), "GO LEFT")


def test_add_rule_refuses_rule_true_on_cornerstone_and_lists_differences():
    first = add_rule(
        MC_FULL, Case.of(position=-1.0, velocity=-0.01), cmp("position", "<", -0.9), "GO RIGHT"
    ).kb
    with pytest.raises(CornerstoneConflictError) as err:
        add_rule(first, Case.of(position=-1.1, velocity=-0.01), cmp("position", "<", -0.95), "GO LEFT")
    assert [d.feature for d in err.value.differences] == ["position"]
    accepted = add_rule(
        first,
        Case.of(position=-1.1, velocity=-0.01),
        cmp("position", "<", -0.95),
        "GO LEFT",
        accept_cornerstone_change=True,
    )
    assert affected_cornerstones(
        first, Case.of(position=-1.1, velocity=-0.01), cmp("position", "<", -0.95), "GO LEFT"
    )
    assert classify(accepted.kb, Case.of(position=-1.0, velocity=-0.01)).conclusion == "GO LEFT"


def test_difference_lists_changed_and_missing_features():
    d = difference({"a": 1, "b": True}, {"a": 1, "b": False, "c": 2})
    assert [(x.feature, x.case_value, x.cornerstone_value) for x in d] == [("b", True, False), ("c", None, 2)]


def test_remove_leaf_undoes_add_rule():
    ins = add_rule(MC_FULL, Case.of(position=-1.0, velocity=-0.01), cmp("position", "<", -0.9), "GO RIGHT")
    assert remove_leaf(ins.kb, ins.path) == MC_FULL


def test_deep_chain_equality_and_classification_do_not_recurse():
    node = None
    for i in range(5000):
        node = Node(cmp("x", ">", i), "C", true=node)
    kb = KnowledgeBase(node)
    assert kb == KnowledgeBase(node)
    assert len(kb) == 5000
    assert classify(kb, {"x": 10**9}).conclusion == "C"


def test_a_failing_false_child_keeps_the_last_held_conclusion():
    """docs/language.md's example: the walk never backtracks, and a failed FALSE child
    leaves the conclusion of the last rule that held."""
    kb = KnowledgeBase(
        Node(
            Truth(True),
            "EXPLORE",
            true=Node(
                cmp("velocity", ">", 0),
                "GO RIGHT",
                true=Node(cmp("position", ">", 0.5), "DO NOTHING"),
                false=Node(cmp("velocity", "<", 0), "GO LEFT"),
            ),
        )
    )
    r = classify(kb, {"velocity": 0.0, "position": 0.0})
    assert (r.conclusion, r.classification_path, r.insertion_path, r.slot) == ("EXPLORE", "", "TF", "false")
    r = classify(kb, {"velocity": 0.01, "position": 0.0})
    assert (r.conclusion, r.classification_path, r.insertion_path, r.slot) == ("GO RIGHT", "T", "TT", "false")
