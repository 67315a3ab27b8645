"""Live checking of a typed condition and suggestions from the differences."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.conditions import Truth, evaluate
from rdrkit.engine import add_rule
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID, schema_for
from rdrkit.kb import Case, KnowledgeBase, Node
from rdrkit.syntax import parse_condition
from rdrkit.tui.rulecheck import check_condition, suggest_conditions
from tests.profiles import examples

MC = schema_for(MOUNTAIN_CAR_ID)
FEATURES = MC.header().features


def _kb_with_cornerstone(cornerstone: Case) -> KnowledgeBase:
    kb = KnowledgeBase(root=Node(Truth(True), "EXPLORE"), header=MC.header())
    return add_rule(kb, cornerstone, parse_condition("velocity > -1"), "GO RIGHT").kb


def test_check_reports_syntax_error_with_its_column():
    c = check_condition("velocity >> 0", Case.of(position=0.1, velocity=0.0), None)
    assert c.condition is None and c.column == 11 and not c.ok


def test_check_names_an_unknown_feature_and_the_close_one():
    c = check_condition("velocty > 0", Case.of(position=0.1, velocity=0.0), None, ("position", "velocity"))
    assert c.condition is None and "did you mean 'velocity'" in c.error


def test_check_tests_the_case_and_the_cornerstone():
    case, corner = Case.of(position=-0.5, velocity=0.01), Case.of(position=-0.5, velocity=-0.01)
    good = check_condition("velocity > 0", case, corner)
    assert good.ok and good.holds_on_case and good.holds_on_cornerstone is False
    both = check_condition("position < 0", case, corner)
    assert both.holds_on_case and both.holds_on_cornerstone and not both.ok
    neither = check_condition("velocity > 1", case, corner)
    assert neither.holds_on_case is False and not neither.ok


def test_empty_text_asks_for_a_condition():
    assert "type a condition" in check_condition("  ", Case.of(velocity=0.0), None).error


def test_suggestions_without_cornerstone_cut_at_round_numbers_in_the_range():
    kb = KnowledgeBase(root=Node(Truth(True), "EXPLORE"), header=MC.header())
    texts = [
        s.text for s in suggest_conditions(kb, Case.of(position=-0.47, velocity=-0.0123), None, FEATURES)
    ]
    assert "velocity < 0" in texts and "position < 0" in texts


cases = st.builds(
    lambda p, v: Case.of(position=p, velocity=v),
    st.floats(-1.2, 0.6, allow_nan=False),
    st.floats(-0.07, 0.07, allow_nan=False),
)


@settings(max_examples=examples(1.2))
@given(cases, cases)
def test_every_suggestion_holds_on_the_case_and_excludes_the_cornerstone(case, corner):
    kb = _kb_with_cornerstone(corner)
    suggestions = suggest_conditions(kb, case, corner, FEATURES)
    if dict(case) != dict(corner):
        assert suggestions
    ranks = [s.excludes for s in suggestions]
    assert ranks == sorted(ranks, reverse=True)
    for s in suggestions:
        assert evaluate(s.condition, case) and not evaluate(s.condition, corner)
        assert parse_condition(s.text) == s.condition  # the text shown is the rule committed
