"""rdrkit's lean parser loop against lark's own: the same tree or the same located error on any
text, and the fallback to lark's loop when lark's internals are not what the loop expects."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from types import SimpleNamespace

from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.errors import RdrSyntaxError
from rdrkit.syntax import bundled_text, format_kb, parse, parse_case, parse_condition
from rdrkit.syntax import parser as parser_module
from rdrkit.syntax.driver import Driver, LarkLoop, make_driver
from rdrkit.syntax.parser import parser_loop
from tests.profiles import examples
from tests.strategies import knowledge_bases, mutate, rule_like_texts


@contextmanager
def lark_loop() -> Iterator[None]:
    """Parse with lark's own loop (the fallback) inside the block."""
    lark, postlex, transformer, _driver = parser_module._parser()
    saved = parser_module._PARSER
    parser_module._PARSER = (lark, postlex, transformer, LarkLoop(lark, "the test asked"))
    try:
        yield
    finally:
        parser_module._PARSER = saved


def _outcome(parse_fn, text: str) -> tuple:
    try:
        kb = parse_fn(text)
    except RdrSyntaxError as err:
        loc = err.location
        return ("error", loc.line, loc.column, loc.end_column, err.message, err.hint)
    if hasattr(kb, "nodes"):
        return ("ok", kb, format_kb(kb), [(p, n.span, n.conclusion_span) for p, n in kb.nodes()])
    return ("ok", kb)


def _same_with_both_loops(text: str, parse_fn=parse) -> None:
    assert parser_loop() == "lean"
    ours = _outcome(parse_fn, text)
    with lark_loop():
        theirs = _outcome(parse_fn, text)
    assert ours == theirs


@settings(max_examples=examples(4))
@given(st.text())
def test_any_text_same_outcome_as_lark(text):
    _same_with_both_loops(text)


@settings(max_examples=examples(2))
@given(rule_like_texts)
def test_rule_like_text_same_outcome_as_lark(text):
    _same_with_both_loops(text)


@settings(max_examples=examples(0.5))
@given(knowledge_bases(max_nodes=4), st.data())
def test_files_and_mutated_files_same_outcome_as_lark(kb, data):
    text = format_kb(kb)
    _same_with_both_loops(text)
    _same_with_both_loops(mutate(text, data))


@settings(max_examples=examples(1))
@given(rule_like_texts)
def test_conditions_and_cases_same_outcome_as_lark(text):
    _same_with_both_loops(text, parse_condition)
    _same_with_both_loops(text.replace("IF ", "x="), parse_case)


def test_bundled_files_same_outcome_as_lark():
    for name in ("mc_full", "sc_avoid"):
        _same_with_both_loops(bundled_text(name))


def _lark():
    return parser_module._parser()[0]


def test_driver_refuses_internals_of_another_shape():
    broken = SimpleNamespace(parser=SimpleNamespace(parser=None))  # no LALR_Parser inside
    chosen = make_driver(broken, lambda parse: None)  # type: ignore[arg-type]  # a parser of the wrong shape, on purpose
    assert isinstance(chosen, LarkLoop)
    assert "AttributeError" in chosen.reason


def test_driver_falls_back_when_the_probe_differs():
    calls = []

    def probe(parse):
        calls.append(parse)
        return len(calls)  # a different result for each loop

    chosen = make_driver(_lark(), probe)
    assert isinstance(chosen, LarkLoop) and "different trees" in chosen.reason


def test_driver_falls_back_when_the_lean_loop_fails_on_the_probe(monkeypatch):
    def broken_parse(self, text, start):
        raise KeyError("a state the table does not have")

    monkeypatch.setattr(Driver, "parse", broken_parse)
    chosen = make_driver(_lark(), lambda parse: parse("IF 1==1: EXPLORE\n", "start"))
    assert isinstance(chosen, LarkLoop) and "KeyError" in chosen.reason


def test_the_fallback_parses_and_reports_errors(monkeypatch):
    monkeypatch.setattr(parser_module, "_PARSER", None)
    monkeypatch.setattr(Driver, "__init__", _raise_unavailable)
    assert parser_loop().startswith("lark: ")
    kb = parse(bundled_text("mc_full"))
    assert len(kb) == 3
    try:
        parse("IF 1==1: EXPLORE\n  IF velocity => 0: GO RIGHT\n")
    except RdrSyntaxError as err:
        assert (err.location.line, err.location.column, err.hint) == (2, 15, "did you mean >=?")
    else:
        raise AssertionError("no error")
    monkeypatch.undo()
    parser_module._PARSER = None  # the next parse builds the lean loop again
    assert parser_loop() == "lean"


def _raise_unavailable(self, lark):
    from rdrkit.syntax.driver import DriverUnavailable

    raise DriverUnavailable("the test said so")
