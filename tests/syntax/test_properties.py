"""Properties: what format writes, parse reads back; format is stable; no text crashes parse."""

import contextlib

from hypothesis import given, settings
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
from tests.profiles import examples
from tests.strategies import cases, conditions, knowledge_bases, mutate, rule_like_texts


@given(knowledge_bases())
def test_parse_reads_back_what_format_writes(kb):
    text = format_kb(kb)
    again, comments = parse_counting_comments(text)
    assert again == kb
    assert comments == count_comments(kb)


@given(knowledge_bases())
def test_format_is_idempotent(kb):
    text = format_kb(kb)
    assert format_kb(parse(text)) == text


@given(conditions)
def test_conditions_round_trip(c):
    assert parse_condition(format_condition(c)) == c


@given(conditions, cases)
def test_a_formatted_condition_means_the_same(c, case):
    full = dict.fromkeys(["x"], 0.0) | dict(case)
    again = parse_condition(format_condition(c))
    try:
        expected = evaluate(c, full)
    except KeyError:
        return
    assert evaluate(again, full) == expected


@given(cases)
def test_cases_round_trip(case):
    assert parse_case(format_case(case)) == case


def _parses_or_rdrkit_error(text):
    with contextlib.suppress(RdrkitError):
        assert isinstance(parse(text), KnowledgeBase)


@settings(max_examples=examples(20))  # cheap: a fuzz test earns many examples
@given(st.text())
def test_any_text_gives_a_tree_or_an_rdrkit_error(text):
    _parses_or_rdrkit_error(text)


@settings(max_examples=examples(8))
@given(rule_like_texts)
def test_rule_like_text_gives_a_tree_or_an_rdrkit_error(text):
    _parses_or_rdrkit_error(text)


@settings(max_examples=examples(2))
@given(knowledge_bases(max_nodes=4), st.data())
def test_mutated_files_give_a_tree_or_an_rdrkit_error(kb, data):
    _parses_or_rdrkit_error(mutate(format_kb(kb), data))
