"""The parser's fast path (rdrkit.syntax.canonical) against the full parser: on any text it
takes, the same tree with the same spans, comments and comment count; on any other text
(every error among them) it hands over, so ``parse`` gives the full parser's outcome."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.conditions import And, Compare, Feature, FeatureTest, Or, Truth
from rdrkit.errors import RdrSyntaxError
from rdrkit.span import Span
from rdrkit.syntax import format_kb, parse, parse_counting_comments
from rdrkit.syntax import parser as parser_module
from rdrkit.syntax.parser import normalise_text
from tests.profiles import examples
from tests.strategies import (
    conclusions,
    feature_names,
    knowledge_bases,
    mutate,
    numbers,
    rule_like_texts,
    trees,
)

ROOT = Path(__file__).resolve().parents[2]


def deep(value: object) -> object:
    """``value`` as nested tuples of every field, spans and other uncompared fields included."""
    if isinstance(value, Span):
        return ("Span", type(value).__name__, value.line, value.column, value.end_line, value.end_column)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = dataclasses.fields(value)
        return (type(value).__name__, *(deep(getattr(value, f.name)) for f in fields))
    if isinstance(value, tuple | list):
        return tuple(deep(v) for v in value)
    return (type(value).__name__, value)


def fast(text: str) -> tuple[object, int] | None:
    """What the fast path makes of ``text`` (None: it hands the text to the full parser)."""
    with parser_module._LOCK:
        _lark, postlex, transformer, driver = parser_module._parser()
        return parser_module._canonical(normalise_text(text), "<string>", postlex, transformer, driver)


def full(text: str) -> tuple:
    """The full parser's outcome for ``text``: the tree (deep) and comment count, or the error."""
    counts: list[int] = []
    try:
        kb = parser_module._run(normalise_text(text), "<string>", "start", True, counts, fast=False)
    except RdrSyntaxError as err:
        loc = err.location
        return ("error", loc.line, loc.column, loc.end_column, err.message, err.hint, err.source_line)
    return ("ok", deep(kb), counts[0])


def outcome(text: str) -> tuple:
    """``parse_counting_comments``'s outcome (fast path first), in ``full``'s form."""
    try:
        kb, count = parse_counting_comments(text)
    except RdrSyntaxError as err:
        loc = err.location
        return ("error", loc.line, loc.column, loc.end_column, err.message, err.hint, err.source_line)
    return ("ok", deep(kb), count)


def agree(text: str) -> bool:
    """Both paths give the same on ``text``; whether the fast path took it."""
    taken = fast(text)
    want = full(text)
    if taken is not None:
        assert want[0] == "ok", f"the fast path accepted a text the full parser refuses: {want}"
        assert ("ok", deep(taken[0]), taken[1]) == want
    assert outcome(text) == want
    return taken is not None


# Conditions the fast path reads itself: one atom, or atoms joined by all AND or all OR.
_ops = st.sampled_from(["<", "<=", ">", ">=", "==", "!="])
_atoms = st.one_of(
    st.builds(Compare, feature_names.map(Feature), _ops, numbers()),
    st.builds(Compare, numbers(), _ops, feature_names.map(Feature)),
    st.builds(Compare, numbers(), _ops, numbers()),
    feature_names.map(FeatureTest),
    st.booleans().map(Truth),
)
flat_conditions = st.one_of(
    _atoms,
    st.lists(_atoms, min_size=2, max_size=5).map(lambda ps: And(tuple(ps))),
    st.lists(_atoms, min_size=2, max_size=5).map(lambda ps: Or(tuple(ps))),
)


@settings(max_examples=examples(1))
@given(knowledge_bases(max_nodes=6), st.data())
def test_the_fast_path_takes_every_formatted_tree_of_flat_conditions(kb, data):
    tree = data.draw(trees(6, blank_root=not kb.header.is_empty, condition=flat_conditions))
    text = format_kb(dataclasses.replace(kb, root=tree))
    taken = agree(text)
    assert taken or tree is None


@settings(max_examples=examples(1))
@given(knowledge_bases(max_nodes=5), st.data())
def test_both_paths_agree_on_formatted_and_mutated_files(kb, data):
    text = format_kb(kb)
    agree(text)
    agree(mutate(text, data))


@settings(max_examples=examples(2))
@given(rule_like_texts)
def test_both_paths_agree_on_rule_like_text(text):
    agree(text)


@settings(max_examples=examples(1))
@given(
    st.lists(
        st.sampled_from(
            [
                "IF x < 1: A",
                "  IF y: B",
                "    NO TRUE NODE",
                "  @cornerstone x=0",
                "  @added by=me",
                "# c",
                "",
                "   ",
                "IF 1==1 : C # t",
                "    IF z >= .5 AND w: D",
                "  NO FALSE NODE #p",
                '@title "t"',
                "      IF a OR b OR c: E",
            ]
        ),
        max_size=12,
    ),
    conclusions,
)
def test_both_paths_agree_on_lines_in_any_order(lines, word):
    agree("\n".join(lines).replace("E", word) + "\n")


def _bundled_and_documented() -> list[tuple[str, str]]:
    texts = [
        (str(p.relative_to(ROOT)), p.read_text(encoding="utf-8"))
        for p in sorted(ROOT.glob("knowledge_bases/**/*.rdr"))
    ]
    texts += [
        (str(p.relative_to(ROOT)), p.read_text(encoding="utf-8")) for p in sorted(ROOT.glob("docs/**/*.rdr"))
    ]
    for doc in sorted(ROOT.glob("docs/**/*.md")) + [ROOT / "README.md"]:
        blocks = doc.read_text(encoding="utf-8").split("```")[1::2]
        texts += [(f"{doc.relative_to(ROOT)} block {i}", b.split("\n", 1)[-1]) for i, b in enumerate(blocks)]
    return texts


@pytest.mark.parametrize(
    ("name", "text"), _bundled_and_documented(), ids=lambda v: v if "\n" not in v else ""
)
def test_both_paths_agree_on_bundled_and_documented_examples(name, text):
    agree(text)
    if text.lstrip().startswith(("@", "#", "IF")) and full(text)[0] == "ok":
        assert agree(format_kb(parse(text))), f"{name}: the fast path refused its canonical form"


def test_the_fast_path_takes_a_large_generated_file():
    from benchmarks.make_big_kb import build

    assert agree(format_kb(build(300)))
    assert agree(format_kb(build(120, "chain")))


@pytest.mark.parametrize(
    "text",
    [
        "IF a AND b OR c: X\n",  # AND and OR mixed: precedence is the full parser's
        "IF NOT a: X\n",
        "IF (a): X\n",
        "IF a AND\n  b: X\n",  # a wrapped line
        "IF a:\n  X\n",
        "IF a: X\n\tIF b: Y\n",  # tabs
        "IF a: X\n  IF b: Y\n  IF c: Z\n  IF d: W\n",  # a third child
        "IF a: X\n  IF b: Y\n @cornerstone a=1\n",  # a level that is not open
        "IF a: X\n  IF b: Y\n  @cornerstone a=1\n",  # metadata after a child
        "IF a: X\n  @added by=me\n  @added by=you\n",
        "IF a: X\n  @cornerstone a=1, a=2\n",
        "IF a: X\n  @added by=me step=x\n",
        "IF a: X\n  NO FALSE NODE\n",
        "IF a: X\nIF b: Y\n",  # a second root
        "  IF a: X\n",
        "IF and: X\n",
        "@feature w category {a, b}\nIF w < a: X\n",  # an ordered category: an error
        "IF w in {a, 1, a}: X\n",  # a value twice
        "IF x < inf: X\n",
        "IF x < 1e999: X\n",
        "IF a: X\n  NO TRUE NODE\n    IF b: Y\n",
        "IF a: X\n  @cornerstone a=1\n    IF b: Y\n",
        "IF " + " AND ".join(["a"] * 500) + ": X\n",  # past _MAX_LINE
        '@title "t"\n@title "u"\nIF a: X\n',
        '@title "t\nIF a: X\n',
        "# only a comment\n",
        "IF a: X\n  IF b: Y\n    @cornerstone b=1\n  @added by=me\n",
        "IF a: X\n  @cornerstone a=1, a=2\n",
        "IF a: X\n  @cornerstone a=1, b=1e999\n",
        "IF a: X\n  @cornerstone a=1,\n",
        "IF a: X\n  @added by=me episode=1x\n",
        "IF a: X\n  @added by=me bz=1\n",
        "IF a: X\n  @added at=now\n",
    ],
    ids=lambda text: text[:40],
)
def test_the_fast_path_hands_over_what_it_is_not_certain_of(text):
    assert not agree(text)


@pytest.mark.parametrize(
    "text",
    [
        "IF a: X\n",
        "# top\n\nIF 1==1 : EXPLORE  # t\n  # lead\n  IF velocity <=0 GO LEFT\n",
        '@title "t"\n\n# c\n\nIF a: X\n  @cornerstone a=true # on\n  # between\n  @added by=me\n\n  NO TRUE NODE # p\n  IF b: Y\n# end\n',
        "IF a OR b OR TRUE OR -1 != x OR 2 < 3: GO  LEFT\n",
        "IF x < y AND left-distance >= right-distance: X\n",  # two features
        "@feature w category {a, b}\nIF w == a AND w not in {b} AND x in {1, -2.5}: X\n  @cornerstone w=a, x=1\n",
        "IF a: X\n    IF b: Y\n        IF c: Z\n    IF d: W\n",
        "IF a: X\n  @cornerstone a=1, b=true, c=false, d=-.5, e=2e3\n  @added at=now by=me\n",
        '@title "t"\nIF a: X\n  @cornerstone\n  @added by=me note="a \\"note\\"" step=3\n',
        "IF a: X\n  @cornerstone a = 1 ,b=false#c\n  @added by=me at=x episode=0 step=12 note=n\n",
        # indented past _MAX_LINE (10 spaces a level), and still read
        "IF x < 1: X\n" + "".join(" " * 10 * d + f"IF x < {d}: X\n" for d in range(1, 230)),
    ],
    ids=lambda text: text[:40],
)
def test_the_fast_path_takes_canonical_and_paper_lines(text):
    assert agree(text)
