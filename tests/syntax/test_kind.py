"""The ``@kind`` header line and the children of a ``@kind multiple`` tree (docs/language.md)."""

from __future__ import annotations

import pytest

from rdrkit.errors import RdrSyntaxError
from rdrkit.kb import Case
from rdrkit.syntax import format_checked, format_kb, parse
from tests.syntax.test_canonical import agree, fast

MCRDR = """\
@kind multiple
@feature x number [0, 10]
IF TRUE: EXPLORE
  IF x > 1: GO LEFT
    @cornerstone x=2
    IF x > 5: STOP
    # the third child
    IF x > 7: GO RIGHT
  IF x < 3: GO RIGHT
"""


def test_children_under_kind_multiple_are_a_chain_of_exceptions():
    kb = parse(MCRDR)
    assert kb.header.kind == "multiple" and kb.header.multiple
    got = [(path, node.conclusion) for path, node in kb.nodes()]
    # the first child in the TRUE slot, each next one in the FALSE slot of the one before
    assert got == [("", "EXPLORE"), ("T", "GO LEFT"), ("TT", "STOP"), ("TTF", "GO RIGHT"), ("TF", "GO RIGHT")]
    assert kb.node_at("TTF").comments.leading == (" the third child",)
    assert kb.node_at("T").cornerstone == Case.of(x=2.0)


def test_an_mcrdr_file_formats_to_itself_and_both_paths_read_it_alike():
    kb = parse(MCRDR)
    assert format_checked(kb) == MCRDR
    assert fast(MCRDR) is not None
    assert agree(MCRDR)  # the same tree, spans and comments from the fast path and the full parser


@pytest.mark.parametrize(
    "text",
    [
        "@kind multiple\nIF a: X\n  NO TRUE NODE\n  IF b: Y\n",
        "@kind multiple\nIF a: X\n  IF b: Y\n  NO FALSE NODE\n",
        "@kind multiple\nIF a: X\nIF b: Y\n",
        "@kind multiple\nIF a: X\n  IF b: Y\n  @cornerstone a=1\n",
        "@kind multiple\n@conclusion STOP\nIF a: STOP\n",
    ],
)
def test_the_fast_path_hands_over_mcrdr_errors(text):
    assert not agree(text)


def test_both_paths_agree_on_wide_mcrdr_trees_with_comments():
    text = "@kind multiple\n# top\nIF TRUE: EXPLORE\n" + "".join(
        f"  # rule {i}\n  IF x > {i}: GO LEFT  # t{i}\n    @cornerstone x={i + 1}\n\n    IF y < {i}: STOP\n"
        for i in range(40)
    )
    assert agree(text)
    assert agree(format_kb(parse(text)))


def test_the_same_layout_without_kind_multiple_is_a_third_child_error():
    three = MCRDR.replace("  IF x < 3", "    IF x < 1: DO NOTHING\n  IF x < 3")
    assert len(parse(three)) == 6
    with pytest.raises(RdrSyntaxError, match="at most two children"):
        parse(three.replace("@kind multiple\n", ""))


def test_kind_single_is_todays_meaning_and_is_kept_by_fmt():
    text = "@kind single\nIF a: X\n  IF b: Y\n  IF c: Z\n"
    kb = parse(text)
    assert kb.header.kind == "single" and not kb.header.multiple
    assert kb.root is not None and kb.root.true is not None and kb.root.false is not None
    assert kb.root.true.conclusion == "Y" and kb.root.false.conclusion == "Z"
    assert kb.root.true.false is None
    assert format_checked(kb) == text
    assert parse(text.replace("@kind single\n", "")).root == kb.root


def test_kind_is_written_in_canonical_order():
    text = '@conclusion X\n@kind multiple\n@title "t"\nIF a: X\n'
    assert format_kb(parse(text)) == '@title "t"\n@kind multiple\n@conclusion X\nIF a: X\n'


@pytest.mark.parametrize(
    ("text", "message", "hint"),
    [
        ("@kind multi\nIF a: X\n", "@kind is single or multiple, not multi", "did you mean multiple?"),
        ("@kind mcrdr\nIF a: X\n", "@kind is single or multiple, not mcrdr", "write @kind multiple"),
        ("@kind multiple\n@kind single\nIF a: X\n", "@kind is given twice", None),
        (
            "@kind multiple\nIF a: X\n  NO TRUE NODE\n  IF b: Y\n",
            "NO TRUE NODE has no place",
            "delete this line",
        ),
        (
            "@kind multiple\n@conclusion STOP\nIF a: X\n",
            "STOP is the stopping rule's conclusion",
            "delete this line",
        ),
        (
            "@kind multiple\n@no-advice STOP\nIF a: X\n",
            "STOP is the stopping rule's conclusion",
            "delete this line",
        ),
        ("@kind multiple\nIF a: X\nIF b: Y\n", None, None),  # one root, as for single
    ],
)
def test_kind_errors_are_located(text, message, hint):
    with pytest.raises(RdrSyntaxError) as info:
        parse(text)
    err = info.value
    assert err.location.line >= 1
    if message is not None:
        assert message in err.message
    if hint is not None:
        assert err.hint is not None and hint in err.hint


def test_stop_is_an_ordinary_conclusion_under_kind_single():
    kb = parse("@conclusion STOP -> 3\nIF a: STOP\n")
    assert kb.root is not None and kb.root.conclusion == "STOP"
    assert kb.header.conclusion("STOP") is not None


def test_a_deep_and_wide_mcrdr_tree_reads_back():
    lines = ["@kind multiple", "IF TRUE: EXPLORE"]
    lines += [f"  IF x > {i}: GO LEFT" for i in range(300)]
    lines += ["  " * (d + 1) + f"IF y > {d}: STOP" for d in range(1, 300)]
    text = "\n".join(lines) + "\n"
    kb = parse(text)
    assert len(kb) == 1 + 300 + 299
    assert format_checked(kb) == text


@pytest.mark.parametrize("seed", range(40))
def test_random_mcrdr_trees_format_read_back_and_both_paths_agree(seed):
    from tests.random_trees import mcrdr_kb

    kb = mcrdr_kb(seed)
    text = format_checked(kb)  # checks parse(text) == kb, and that a second run changes nothing
    assert parse(text) == kb
    assert agree(text)
