"""The canonical layout, and the checked format run that refuses to lose anything."""

import pytest

from rdrkit.conditions import And, Compare, Feature, FeatureTest, Not, Number, Or
from rdrkit.kb import Case, Comments, KnowledgeBase, Node, Provenance
from rdrkit.syntax import (
    FormatCheckError,
    bundled_kb,
    count_comments,
    format_case,
    format_checked,
    format_condition,
    format_kb,
    parse,
    parse_counting_comments,
)

MESSY = """\
# Mountain car, by hand
IF 1==1 :EXPLORE   # root
  IF velocity>0 GO  RIGHT
    NO TRUE NODE


    # the other way
    IF velocity <=0 GO LEFT
  NO FALSE NODE
"""

CANONICAL = """\
# Mountain car, by hand
IF 1 == 1: EXPLORE  # root
  IF velocity > 0: GO RIGHT
    NO TRUE NODE

    # the other way
    IF velocity <= 0: GO LEFT
"""


def test_canonical_layout():
    assert format_kb(parse(MESSY)) == CANONICAL
    assert format_kb(parse(CANONICAL)) == CANONICAL


def test_placeholders_only_where_needed():
    assert format_kb(parse("IF a: A\n  IF b: B\n  NO FALSE NODE\n")) == "IF a: A\n  IF b: B\n"
    assert format_kb(parse("IF a: A\n  NO TRUE NODE\n  NO FALSE NODE\n")) == "IF a: A\n"
    assert format_kb(parse("IF a: A\n  NO TRUE NODE\n  IF b: B\n")) == "IF a: A\n  NO TRUE NODE\n  IF b: B\n"
    # a placeholder that carries a comment is kept, so the comment is not lost
    text = "IF a: A\n  IF b: B\n  NO FALSE NODE  # nothing here yet\n"
    assert format_kb(parse(text)) == text


def test_wrapped_rules_are_joined_and_their_comments_kept():
    text = "IF p < -0.53 AND  # left slope\n    p > -0.86: GO RIGHT  # quarter\n"
    assert format_kb(parse(text)) == "# left slope\nIF p < -0.53 AND p > -0.86: GO RIGHT  # quarter\n"


def test_number_spellings_are_kept():
    assert format_kb(parse("IF x>.5 AND y<1e-3 AND z>=+2: A\n")) == "IF x > .5 AND y < 1e-3 AND z >= +2: A\n"


def test_header_lines_in_canonical_order_with_their_comments():
    text = (
        "# about this file\n"
        "@no-advice EXPLORE\n"
        "@env rdrkit/MountainCar-v0  # the env\n"
        "# the name\n"
        '@title "MC"\n'
        "@feature position number [-1.2, 0.6]\n"
        "IF 1==1: EXPLORE\n"
    )
    out = format_kb(parse(text))
    assert out == (
        "# about this file\n"
        "# the name\n"
        '@title "MC"\n'
        "@env rdrkit/MountainCar-v0  # the env\n"
        "@feature position number [-1.2, 0.6]\n"
        "@no-advice EXPLORE\n"
        "IF 1 == 1: EXPLORE\n"
    )
    assert format_kb(parse(out)) == out


def test_metadata_lines():
    kb = KnowledgeBase(
        Node(
            Compare(Feature("v"), ">", Number(0)),
            "GO RIGHT",
            cornerstone=Case.of(position=-0.52, velocity=0.0031, left=True),
            provenance=Provenance("user:ann lee", "2026-12-13T10:00:00Z", 3, 120, 'said "go"'),
        )
    )
    assert format_kb(kb) == (
        "IF v > 0: GO RIGHT\n"
        "  @cornerstone position=-0.52, velocity=0.0031, left=true\n"
        '  @added by="user:ann lee" at=2026-12-13T10:00:00Z episode=3 step=120 note="said \\"go\\""\n'
    )
    assert parse(format_kb(kb)) == kb


def test_format_condition_adds_parentheses_only_where_the_tree_needs_them():
    a, b, c = (FeatureTest(n) for n in "abc")
    assert format_condition(And((Or((a, b)), c))) == "(a OR b) AND c"
    assert format_condition(Or((And((a, b)), c))) == "a AND b OR c"
    assert format_condition(Not(And((a, b)))) == "NOT (a AND b)"
    assert format_condition(And((a, And((b, c))))) == "a AND (b AND c)"


def test_format_case():
    assert format_case(Case.of(x=1.0, y=-0.25, z=False)) == "x=1, y=-0.25, z=false"
    with pytest.raises(ValueError):
        format_case(Case.of(x=float("nan")))


def test_format_checked_refuses_to_lose_a_comment_or_change_the_tree():
    kb, n = parse_counting_comments(MESSY)
    assert n == 3 and count_comments(kb) == 3
    assert format_checked(kb, n) == CANONICAL
    with pytest.raises(FormatCheckError, match="lost"):
        format_checked(kb, n + 1)
    # a tree the text cannot express (an empty conclusion)
    bad = KnowledgeBase(Node(FeatureTest("a"), ""))
    with pytest.raises(FormatCheckError):
        format_checked(bad)


def test_bundled_files_format_and_read_back():
    for name in ("mc_full", "mc_half", "mc_quarter", "mc_middle", "sc_avoid"):
        kb = bundled_kb(name)
        assert parse(format_checked(kb)) == kb


def test_comments_object_survives():
    kb = parse("IF a: A\n  # c\n  NO TRUE NODE\n  IF b: B\n")
    assert kb.root.true_comments == Comments((" c",))


def test_header_lines_out_of_canonical_order_keep_their_comments_and_format():
    # The fuzz campaign's (tests/fuzz/corpus/fmt-09e7b2ae30ad.bin): the formatter writes @env
    # before @no-advice, and a header read in the file's order compared unequal to the one
    # read back, so fmt refused a valid file.
    from rdrkit.syntax import format_checked, parse, parse_counting_comments

    text = "@no-advice EXPLORE  # a\n@env rdrkit/MountainCar-v0  # b\nIF velocity > 0 : GO RIGHT\n"
    kb, comments = parse_counting_comments(text, "f.rdr")
    out = format_checked(kb, comments)
    assert out.splitlines()[:2] == ["@env rdrkit/MountainCar-v0  # b", "@no-advice EXPLORE  # a"]
    assert parse(out, "f.rdr") == kb
