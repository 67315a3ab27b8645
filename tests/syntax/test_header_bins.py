"""``bins=N`` on a feature line: read, written back by fmt, and refused where it is wrong."""

from __future__ import annotations

import pytest

from rdrkit.errors import RdrSyntaxError
from rdrkit.syntax import format_kb, parse

TEXT = (
    "@env CartPole-v1\n"
    '@feature pole-angle number [-0.418, 0.418] bins=12 "the angle"\n'
    "@feature speed number [1, 3] {1, 2, 3} bins=3\n"
    "@feature x number\n"
    "IF pole-angle > 0 : EXPLORE\n"
)


def test_bins_are_read_and_round_trip() -> None:
    kb = parse(TEXT)
    assert [f.bins for f in kb.header.features] == [12, 3, None]
    text = format_kb(kb)
    assert "bins=12" in text and "{1, 2, 3} bins=3" in text
    assert parse(text) == kb
    assert format_kb(parse(text)) == text


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("@feature x number bin=3", "takes bins=N here, not bin="),
        ("@feature x bool bins=3", "only number features have bins"),
        ("@feature x number bins=0", "whole number"),
        ("@feature x number [0, 1] bins=1.5", "whole number"),
    ],
)
def test_bad_bins_are_located_errors(line: str, message: str) -> None:
    with pytest.raises(RdrSyntaxError) as err:
        parse(line + "\n")
    assert message in str(err.value)
    assert err.value.location.line == 1
