"""docs/language.md, feature by feature: what the parser builds from each form."""

import pytest

from rdrkit.conditions import And, Compare, Feature, FeatureTest, Group, Not, Number, Or, Span, Truth
from rdrkit.kb import Case, Comments, Provenance
from rdrkit.syntax import parse, parse_case, parse_condition


def cond(text):
    return parse_condition(text)


def cmp(name, op, value, text=None):
    return Compare(Feature(name), op, Number(value, text or str(value)))


def test_rule_line_with_and_without_colon():
    a = parse("IF velocity > 0: GO RIGHT\n").root
    b = parse("IF velocity > 0 GO RIGHT\n").root
    assert a == b
    assert a.conclusion == "GO RIGHT"
    assert a.condition == cmp("velocity", ">", 0.0, "0")


def test_children_are_true_then_false_and_one_child_is_true():
    kb = parse("IF 1==1: A\n  IF x > 1: B\n  IF x < 0: C\n")
    assert kb.root.true.conclusion == "B" and kb.root.false.conclusion == "C"
    only = parse("IF 1==1: A\n  IF x > 1: B\n")
    assert only.root.true.conclusion == "B" and only.root.false is None


def test_placeholders_hold_empty_slots():
    kb = parse("IF 1==1: A\n  NO TRUE NODE\n  IF x < 0: C\n")
    assert kb.root.true is None and kb.root.false.conclusion == "C"
    kb = parse("IF 1==1: A\n  IF x > 1: B\n  NO FALSE NODE\n")
    assert kb.root.false is None and kb.root.true.conclusion == "B"


@pytest.mark.parametrize(
    "text",
    [
        "IF a AND\n  b: X\n",
        "IF a AND\nb: X\n",
        "IF a AND\n        b: X\n",
        "IF (a AND\n b): X\n",
        "IF (\n  a OR b): X\n",
        "IF a AND NOT\n b: X\n",
        "IF a AND b:\n  X\n",
        "IF a AND b:\nX\n",
    ],
)
def test_wrapped_lines_continue_whatever_the_indentation(text):
    root = parse(text).root
    assert root.conclusion == "X"
    assert root.true is None and root.false is None


def test_wrapped_rule_then_children_keep_their_own_indentation():
    kb = parse("IF 1==1: A\n  IF p < -0.53 AND\n    p > -0.86: B\n    IF v >= 0: C\n  IF q: D\n")
    assert kb.root.true.conclusion == "B"
    assert kb.root.true.true.conclusion == "C"
    assert kb.root.false.conclusion == "D"


@pytest.mark.parametrize(
    "text, expected",
    [
        ("x < 1", cmp("x", "<", 1.0, "1")),
        ("1 > x", Compare(Number(1.0, "1"), ">", Feature("x"))),
        ("x<=-0.53", cmp("x", "<=", -0.53, "-0.53")),
        ("x >= .5", cmp("x", ">=", 0.5, ".5")),
        ("x == 1e-3", cmp("x", "==", 0.001, "1e-3")),
        ("x != +2", cmp("x", "!=", 2.0, "+2")),
        ("1==1", Compare(Number(1.0, "1"), "==", Number(1.0, "1"))),
        ("TRUE", Truth(True)),
        ("FALSE", Truth(False)),
        ("right-front-close", FeatureTest("right-front-close")),
        ("x_2", FeatureTest("x_2")),
    ],
)
def test_atoms(text, expected):
    assert cond(text) == expected


def test_precedence_not_and_or():
    a, b, c, d = (FeatureTest(n) for n in "abcd")
    assert cond("a OR b AND c") == Or((a, And((b, c))))
    assert cond("NOT a AND b") == And((Not(a), b))
    assert cond("a AND b AND c OR d") == Or((And((a, b, c)), d))
    assert cond("NOT NOT a") == Not(Not(a))


def test_parentheses_are_kept_as_groups():
    a, b, c = (FeatureTest(n) for n in "abc")
    assert cond("(a OR b) AND c") == And((Group(Or((a, b))), c))
    assert cond("NOT (a)") == Not(Group(a))


def test_spans_point_into_the_source():
    kb = parse("# c\nIF velocity > 0: GO RIGHT\n")
    node = kb.root
    assert node.span == Span(2, 1, 2, 26)
    assert node.conclusion_span == Span(2, 18, 2, 26)
    assert node.condition.span == Span(2, 4, 2, 16)
    assert node.condition.left.span == Span(2, 4, 2, 12)


def test_comments_blank_lines_and_placeholder_comments():
    text = (
        "# top\n"
        "IF 1==1: A  # root\n"
        "\n"
        "  # above b\n"
        "  IF x > 1: B\n"
        "  NO FALSE NODE  # nothing else\n"
        "# the end\n"
    )
    kb = parse(text)
    assert kb.root.comments == Comments((" top",), " root", False)
    assert kb.root.true.comments == Comments((" above b",), None, True)
    assert kb.root.false_comments == Comments((), " nothing else", False)
    assert kb.trailing_comments == (" the end",)


def test_comments_inside_a_wrapped_rule_lead_it():
    kb = parse("IF a AND  # first part\n  b: X  # whole rule\n")
    assert kb.root.comments == Comments((" first part",), " whole rule", False)


def test_crlf_and_bom_are_accepted():
    plain = parse("IF 1==1: A\n  IF x > 1: B\n")
    assert parse("\ufeffIF 1==1: A\r\n  IF x > 1: B\r\n") == plain
    assert parse("IF 1==1: A\n  IF x > 1: B") == plain  # no final line end


def test_tabs_indent_consistently():
    assert parse("IF 1==1: A\n\tIF x > 1: B\n\t\tIF y: C\n").root.true.true.conclusion == "C"


def test_empty_and_comment_only_files_are_empty_knowledge_bases():
    assert parse("").root is None
    kb = parse("# nothing yet\n\n")
    assert kb.root is None and kb.trailing_comments == (" nothing yet",)


def test_header():
    kb = parse(
        '@title "MC"\n'
        '@description "one line \\"quoted\\""\n'
        "@env rdrkit/MountainCar-v0\n"
        '@source "paper"\n'
        '@feature position number [-1.2, 0.6] "metres"\n'
        "@feature speed number {1, 1.5, 2}\n"
        "@feature left bool\n"
        "@conclusion GO LEFT -> 0\n"
        '@conclusion EXPLORE "no advice"\n'
        "@no-advice EXPLORE\n"
        '@meta author "ann"\n'
        "IF 1==1: EXPLORE\n"
    )
    h = kb.header
    assert (h.title, h.description, h.env, h.source) == (
        "MC",
        'one line "quoted"',
        "rdrkit/MountainCar-v0",
        "paper",
    )
    pos = h.feature("position")
    assert (pos.type, pos.low, pos.high, pos.description) == ("number", -1.2, 0.6, "metres")
    assert h.feature("speed").values == (1.0, 1.5, 2.0)
    assert h.feature("left").type == "bool"
    assert [(c.name, c.action, c.description) for c in h.conclusions] == [
        ("GO LEFT", 0, None),
        ("EXPLORE", None, "no advice"),
    ]
    assert h.no_advice == "EXPLORE" and kb.no_advice == "EXPLORE"
    assert h.meta == (("author", "ann"),)


def test_node_metadata():
    kb = parse(
        "IF 1==1: EXPLORE\n"
        "  IF v > 0: GO RIGHT\n"
        "    @cornerstone position=-0.52, velocity=0.0031, left=true\n"
        '    @added by=sim:MC-FULL at=2026-12-13T10:00:00Z episode=3 step=120 note="from the paper"\n'
        "    IF v > 0.05: GO LEFT\n"
    )
    node = kb.root.true
    assert node.cornerstone == Case((("position", -0.52), ("velocity", 0.0031), ("left", True)))
    assert node.provenance == Provenance("sim:MC-FULL", "2026-12-13T10:00:00Z", 3, 120, "from the paper")
    assert node.true.conclusion == "GO LEFT"


def test_parse_case():
    assert parse_case("position=-0.5, velocity=0.01") == Case.of(position=-0.5, velocity=0.01)
    assert parse_case("left=true,right=false,front=1") == Case.of(left=True, right=False, front=1.0)
    assert parse_case("  ") == Case()
