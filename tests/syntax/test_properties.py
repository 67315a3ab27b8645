"""Properties: what format writes, parse reads back; format is stable; no text crashes parse."""

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rdrkit.conditions import evaluate
from rdrkit.errors import RdrkitError
from rdrkit.kb import KnowledgeBase
from rdrkit.syntax import (
    count_comments,
    format_case,
    format_condition,
    format_kb,
    parse,
    parse_case,
    parse_condition,
    parse_counting_comments,
)
from tests.strategies import cases, conditions, knowledge_bases

SETTINGS = settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(knowledge_bases())
def test_parse_reads_back_what_format_writes(kb):
    text = format_kb(kb)
    again, comments = parse_counting_comments(text)
    assert again == kb
    assert comments == count_comments(kb)


@SETTINGS
@given(knowledge_bases())
def test_format_is_idempotent(kb):
    text = format_kb(kb)
    assert format_kb(parse(text)) == text


@SETTINGS
@given(conditions)
def test_conditions_round_trip(c):
    assert parse_condition(format_condition(c)) == c


@SETTINGS
@given(conditions, cases)
def test_a_formatted_condition_means_the_same(c, case):
    full = dict.fromkeys(["x"], 0.0) | dict(case)
    again = parse_condition(format_condition(c))
    try:
        expected = evaluate(c, full)
    except KeyError:
        return
    assert evaluate(again, full) == expected


@SETTINGS
@given(cases)
def test_cases_round_trip(case):
    assert parse_case(format_case(case)) == case


def _parses_or_rdrkit_error(text):
    try:
        assert isinstance(parse(text), KnowledgeBase)
    except RdrkitError:
        pass


@settings(max_examples=1000, deadline=None)
@given(st.text())
def test_any_text_gives_a_tree_or_an_rdrkit_error(text):
    _parses_or_rdrkit_error(text)


_pieces = st.sampled_from(
    [
        "IF ",
        "NO TRUE NODE",
        "NO FALSE NODE",
        " AND ",
        " OR ",
        "NOT ",
        "(",
        ")",
        ":",
        " ",
        "  ",
        "\t",
        "\n",
        "\n  ",
        "\n    ",
        "x",
        "right-front-close",
        " > ",
        "<=",
        "==",
        "=>",
        "-0.53",
        "1e9",
        ".5",
        "GO LEFT",
        "EXPLORE",
        "TRUE",
        "#c",
        '"s"',
        "@title ",
        "@env a/b",
        "@feature x number [0, 1]",
        "@conclusion A -> 1",
        "@cornerstone x=1",
        "@added by=me",
        "\r\n",
        "\ufeff",
        "\x00",
        "é",
    ]
)


@settings(max_examples=400, deadline=None)
@given(st.lists(_pieces, max_size=30).map("".join))
def test_rule_like_text_gives_a_tree_or_an_rdrkit_error(text):
    _parses_or_rdrkit_error(text)


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(knowledge_bases(max_nodes=4), st.data())
def test_mutated_files_give_a_tree_or_an_rdrkit_error(kb, data):
    text = format_kb(kb)
    for _ in range(data.draw(st.integers(1, 3))):
        i = data.draw(st.integers(0, len(text)))
        j = data.draw(st.integers(i, min(len(text), i + 4)))
        text = text[:i] + data.draw(_pieces) + text[j:]
    _parses_or_rdrkit_error(text)
