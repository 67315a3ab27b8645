"""``Span``: a place in a file, a compact value with the API of a four-field frozen dataclass.

It is packed into one number (rdrkit/span.py says how), so these tests pin what the
packing must not change: the fields come back as given, on either side of the float/int
boundary; equality and hashing are by value and never with a number; it is immutable; and
the number it is made of does not leak as arithmetic, ordering or falsiness.
"""

from __future__ import annotations

import copy
import operator
import pickle
import tracemalloc
from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from rdrkit.conditions import Span
from rdrkit.span import line_span

TOP = 2**62 - 1  # the largest number a Span holds
FIELDS = ("line", "column", "end_line", "end_column")
numbers = st.one_of(st.integers(0, 300), st.integers(0, 2**31), st.integers(0, TOP))


def fields(span: Span) -> tuple[int, int, int, int]:
    return span.line, span.column, span.end_line, span.end_column


@given(numbers, numbers, numbers, numbers)
def test_the_four_numbers_come_back_as_given(line, column, end_line, end_column):
    span = Span(line, column, end_line, end_column)
    assert fields(span) == (line, column, end_line, end_column)
    assert span == Span(line=line, column=column, end_line=end_line, end_column=end_column)


@pytest.mark.parametrize(
    "numbers",
    [
        (0, 0, 0, 0),
        (1, 1, 1, 1),
        (1, 999_990, 1, 999_993),  # a comparison at the end of a 1 MB line
        (1, 2**30, 1, 2**30 + 7),
        (1, 2**40, 1, 2**40 + 7),  # past a float's exact bits: the int form
        (70_000, 5, 2**26, 3),  # an end column before the start column, on a later line
        (9, 12, 3, 1),  # ends before it starts: not made by the parser, still a value
        (TOP, TOP, TOP, TOP),
        (TOP, 0, 0, TOP),
        (0, TOP, TOP, 0),
    ],
)
def test_large_and_odd_numbers_round_trip(numbers):
    span = Span(*numbers)
    assert fields(span) == numbers
    assert span == Span(*numbers) and hash(span) == hash(Span(*numbers))
    assert repr(span) == "Span(line={}, column={}, end_line={}, end_column={})".format(*numbers)


def test_equality_and_hash_are_by_value():
    a, b = Span(2, 4, 2, 16), Span(2, 4, 2, 16)
    assert operator.eq(a, b) and not operator.ne(a, b) and hash(a) == hash(b)
    assert len({a, b, Span(2, 4, 2, 17)}) == 2
    assert {a: "x"}[b] == "x"
    for i in range(4):  # each field counts
        other = [2, 4, 2, 16]
        other[i] += 1
        assert operator.ne(a, Span(*other)) and not operator.eq(a, Span(*other))
    big = Span(1, 2**40, 1, 2**40 + 1)  # an int inside, where a is a float inside
    assert big == Span(1, 2**40, 1, 2**40 + 1) and big != a


@pytest.mark.parametrize("span", [Span(2, 4, 2, 16), Span(1, 2**40, 1, 2**40 + 1)])
def test_a_span_is_not_equal_to_any_number(span):
    for number in (int(span), float(int(span)), 0, 2, True):
        assert operator.ne(span, number) and operator.ne(number, span)
        assert not operator.eq(span, number) and not operator.eq(number, span)
    assert span != Fraction(int(span)) and span != (2, 4, 2, 16) and span is not None


def test_repr_and_str_read_as_the_dataclass_did():
    span = Span(2, 4, 2, 16)
    assert repr(span) == "Span(line=2, column=4, end_line=2, end_column=16)"
    assert str(span) == f"{span}" == repr(span)


@pytest.mark.parametrize("span", [Span(2, 4, 2, 16), Span(1, 2**40, 1, 2**40 + 1)])
def test_a_span_is_immutable(span):
    for name in FIELDS:
        with pytest.raises(AttributeError):
            setattr(span, name, 3)
    with pytest.raises(AttributeError):
        span.other = 1  # no __dict__: no new attributes either
    assert fields(Span(2, 4, 2, 16)) == (2, 4, 2, 16)


@pytest.mark.parametrize("span", [Span(2, 4, 2, 16), Span(1, 2**40, 1, 2**40 + 1)])
def test_the_number_inside_does_not_leak(span):
    for use in (
        lambda: span + 1,
        lambda: 1 + span,
        lambda: span - span,
        lambda: span * 2,
        lambda: span // 2,
        lambda: span & 1,
        lambda: span >> 1,
        lambda: -span,
        lambda: abs(span),
        lambda: span < span,
        lambda: span <= 3,
        lambda: operator.gt(3, span),  # int's operator, given a Span
        lambda: sorted([span, span]),
        lambda: max(span, span),
        lambda: float(span),
        lambda: round(span),
        lambda: f"{span:d}",
        lambda: f"{span:.2f}",
    ):
        with pytest.raises(TypeError):
            use()


def test_every_span_is_true():
    # callers write ``span or default``: a span at 0, 0 (a token without a place) is a span
    assert Span(0, 0, 0, 0) and bool(Span(0, 0, 0, 0)) is True
    assert (Span(0, 0, 0, 0) or None) == Span(0, 0, 0, 0)


@pytest.mark.parametrize(
    "numbers, error",
    [
        ((-1, 1, 1, 1), ValueError),
        ((1, 1, 1, -2), ValueError),
        ((2**62, 1, 1, 1), ValueError),
        ((1, 1, 1, 2**70), ValueError),
        ((1.0, 1, 1, 1), TypeError),
        ((None, 1, 1, 1), TypeError),
        (("1", 1, 1, 1), TypeError),
    ],
)
def test_numbers_a_span_cannot_hold_are_refused_clearly(numbers, error):
    with pytest.raises(error, match="Span"):
        Span(*numbers)


@pytest.mark.parametrize("span", [Span(2, 4, 3, 1), Span(1, 2**40, 1, 2**40 + 1)])
def test_copies_and_pickles_are_equal_spans(span):
    for made in (
        copy.copy(span),
        copy.deepcopy(span),
        *(pickle.loads(pickle.dumps(span, protocol)) for protocol in range(pickle.HIGHEST_PROTOCOL + 1)),
    ):
        assert isinstance(made, Span) and made == span and fields(made) == fields(span)


def test_patterns_match_by_position_and_by_name():
    match Span(2, 4, 3, 1):
        case Span(line, column, end_line, end_column):
            assert (line, column, end_line, end_column) == (2, 4, 3, 1)
    match Span(2, 4, 3, 1):
        case Span(end_line=3, column=column):
            assert column == 4
        case _:
            pytest.fail("a keyword pattern did not match")


def test_a_span_on_a_long_line_costs_40_bytes():
    # the reason for the packing: four fields cost 64 bytes, and an int object each past 256
    spans: list[Span | None] = [None] * 10_000
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        for i in range(len(spans)):
            spans[i] = Span(1, 500_000 + i, 1, 500_003 + i)
        per_span = (tracemalloc.get_traced_memory()[0] - before) / len(spans)
    finally:
        tracemalloc.stop()
    assert per_span < 41, f"{per_span:.1f} bytes per span"


_positions = st.integers(0, 2**62 - 1) | st.integers(0, 2**20)


@given(_positions, _positions, _positions)
def test_line_span_is_the_span_of_a_place_on_one_line(line, column, end_column):
    try:
        want = Span(line, column, line, end_column)
    except ValueError:
        return
    got = line_span(line, column, end_column)
    assert got == want and type(got) is type(want) and hash(got) == hash(want)
    assert (got.line, got.column, got.end_line, got.end_column) == (line, column, line, end_column)


def test_line_span_refuses_what_span_refuses():
    with pytest.raises(ValueError):
        line_span(-1, 1, 2)
    with pytest.raises(ValueError):
        line_span(1, 2**62, 2**62 + 1)
