"""Bad input: every case gets a located, readable error (never a traceback, never lark's
internal names), fast, with a hint for the common slips."""

import re
import time

import pytest

from rdrkit.errors import RdrkitError, RdrSyntaxError
from rdrkit.fileio import decode_source
from rdrkit.syntax import parse, parse_condition, render_syntax_error
from rdrkit.syntax.build_conditions import MAX_CONDITION_DEPTH
from rdrkit.syntax.postlex import MAX_OPEN

# (name, text, line, column, words in the message, words in the hint)
CASES = [
    ("arrow for >=", "IF 1==1: A\n  IF velocity => 0: B\n", 2, 15, "unexpected '=>'", ">="),
    ("arrow for <=", "IF x =< 1: A\n", 1, 6, "unexpected", "<="),
    ("single =", "IF x = 1: A\n", 1, 6, "unexpected '='", "=="),
    (
        "missing conclusion",
        "IF 1==1: A\n  IF velocity > 0\n",
        2,
        18,
        "no conclusion",
        "IF <condition>: <CONCLUSION>",
    ),
    ("missing conclusion at eof", "IF velocity > 0", 1, 16, "no conclusion", "CONCLUSION"),
    ("third child", "IF 1==1: A\n  IF a: X\n  IF b: Y\n  IF c: Z\n", 4, 3, "at most two children", "indent"),
    ("bad dedent", "IF 1==1: A\n    IF a: X\n  IF b: Y\n", 3, 1, "matches no open level", "one level deeper"),
    ("tabs after spaces", "IF 1==1: A\n  IF a: X\n\tIF b: Y\n", 3, 1, "tabs", "do not mix"),
    ("tab and space in one indent", "IF 1==1: A\n \tIF a: X\n", 2, 2, "mixes tabs and spaces", "spaces only"),
    ("placeholder as root", "NO TRUE NODE\n", 1, 1, "placeholder", "root"),
    ("false placeholder as root", "NO FALSE NODE\n", 1, 1, "placeholder", "root"),
    ("python call", 'IF __import__("os").system("ls"): X\n', 1, 4, "unexpected", "not Python"),
    ("python attribute", "IF x.real > 0: X\n", 1, 5, "unexpected", "not Python"),
    ("python lambda", "IF (lambda: 1)(): X\n", 1, 11, "unexpected", "not Python"),
    ("lower-case and", "IF a > 0 and b < 1: X\n", 1, 10, "unexpected 'and'", "write AND"),
    ("lower-case conclusion", "IF a > 0: go right\n", 1, 11, "unexpected 'go'", "upper-case"),
    ("unclosed parenthesis", "IF (a AND b: X\n", 1, 12, "'(' is not closed", "')'"),
    ("unmatched parenthesis", "IF a): X\n", 1, 5, "no matching '('", None),
    ("second root", "IF 1==1: A\nIF b: B\n", 2, 1, "one root rule", "indent"),
    ("wrapped line at end of file", "IF a AND\n", 1, 9, "end of file", None),
    ("indented first line", "  IF a: X\n", 1, 1, "must not be indented", "column 1"),
    (
        "placeholder with a child",
        "IF 1==1: A\n  NO TRUE NODE\n    IF a: X\n",
        3,
        5,
        "unexpected indentation",
        None,
    ),
    (
        "false placeholder first",
        "IF 1==1: A\n  NO FALSE NODE\n  IF a: X\n",
        2,
        3,
        "NO FALSE NODE stands in the TRUE",
        "TRUE first",
    ),
    (
        "a category ordered",
        "@feature w category {a, b}\nIF w < a: X\n",
        2,
        4,
        "w is a category; < compares numbers",
        "w == a",
    ),
    ("empty conclusion", 'IF a: ""\n', 1, 7, "a conclusion is not empty", "between the quotes"),
    ("a set twice", "IF w in {a, b, a}: X\n", 1, 16, "a is in the set twice", None),
    (
        "number feature with names",
        "@feature w number {a, b}\nIF w: X\n",
        1,
        19,
        "only a category feature has values by name",
        "category",
    ),
    ("category without values", "@feature w category\nIF w == a: X\n", 1, 12, "by name", "{low, middle"),
    (
        "nan is no number",
        "IF 1==1: X\n  IF velocity > nan: Y\n",
        2,
        17,
        "nan is not a number",
        "velocity > 0",
    ),
    ("inf is no number", "IF inf <= velocity: Y\n", 1, 4, "inf is not a number", "velocity >= 0"),
    (
        "infinite range",
        "@feature velocity number [-inf, inf]\nIF 1==1: X\n",
        1,
        27,
        "-inf is not a number",
        "leave the range out",
    ),
    (
        "file ends after a wrapped rule's ':'",
        "IF 1==1: X\n  IF a > 0: Y\n\n  IF velocity > 0:",
        4,
        19,
        "this rule has no conclusion",
        "write it after the ':'",
    ),
    ("keyword in conclusion", "IF a: GO AND STOP\n", 1, 10, "unexpected 'AND'", "not keywords"),
    ("keyword as conclusion", "IF a: NOT SURE\n", 1, 7, "unexpected 'NOT'", "not keywords"),
    ("arithmetic", "IF x > 1 - 2: A\n", 1, 10, "unexpected '-'", "arithmetic"),
    ("unknown header line", '@titel "x"\nIF a: A\n', 1, 1, "unknown line @titel", "@title"),
    (
        "header after the root",
        'IF 1==1: A\n  IF a: X\n  @title "late"\n',
        3,
        3,
        "@title is a header line",
        "top of the file",
    ),
    (
        "cornerstone in the header",
        "@cornerstone a=1\nIF a: A\n",
        1,
        1,
        "@cornerstone belongs under its rule",
        "deeper",
    ),
    ("bad feature type", "@feature x numbr\nIF a: A\n", 1, 12, "number or bool", "did you mean number"),
    ("duplicate header line", '@title "a"\n@title "b"\nIF a: A\n', 2, 1, "given twice", None),
    ("range from high to low", "@feature x number [1, 0]\nIF a: A\n", 1, 20, "high to low", "[0, 1]"),
    ("bad cornerstone value", "IF a: A\n  @cornerstone a=1, b=@\n", 2, 23, "", None),
    ("bad cornerstone separator", "IF a: A\n  @cornerstone a=1 b=2\n", 2, 20, "in @cornerstone", None),
    (
        "unknown provenance field",
        "IF a: A\n  @added by=me epsiode=3\n",
        2,
        16,
        "no field 'epsiode'",
        "episode",
    ),
    ("provenance without by", "IF a: A\n  @added at=now\n", 2, 3, "needs by=", None),
    ("two cornerstones", "IF a: A\n  @cornerstone a=1\n  @cornerstone a=2\n", 3, 3, "second", None),
    ("bad string escape", '@title "a\\qb"\nIF a: A\n', 1, 8, "invalid escape", None),
    ("huge number", "IF x > 1e999: A\n", 1, 8, "too large", None),
    ("non-breaking space", "IF x >\u00a01: A\n", 1, 7, "non-breaking space", "ordinary space"),
    ("nul character", "IF a\x00: X\n", 1, 5, "NUL", None),
    (
        "file ends after a wrapped rule's AND",
        "IF 1==1: A\n  IF a: B\n    IF x: C\n\n  IF velocity > 0 AND\n",
        5,
        22,
        "unexpected end of file: expected a condition",
        None,
    ),
    ("lower-case if", "if a: A\n", 1, 1, "unexpected 'if'", "upper case"),
]

INTERNAL = re.compile(r"\b_NL\b|_INDENT|_DEDENT|__ANON|\bCWORD\b|COMPARE_OP|\bNAME\b|\$END|\bLPAR\b|\bRPAR\b")


@pytest.mark.parametrize("name, text, line, column, message, hint", CASES, ids=[c[0] for c in CASES])
def test_bad_input_gets_a_located_readable_error(name, text, line, column, message, hint):
    with pytest.raises(RdrSyntaxError) as info:
        parse(text, "bad.rdr")
    err = info.value
    assert (err.location.line, err.location.column) == (line, column), render_syntax_error(err)
    assert message in err.message
    if hint is not None:
        assert err.hint is not None and hint in err.hint
    shown = render_syntax_error(err)
    assert shown.startswith(f"bad.rdr:{line}:{column}: ")
    assert not INTERNAL.search(shown), shown
    if text.splitlines()[line - 1].strip():
        lines = shown.splitlines()
        assert lines[2].strip().startswith("^")  # a caret under the place


def test_rendering_shows_line_caret_and_hint():
    with pytest.raises(RdrSyntaxError) as info:
        parse("IF 1==1: A\n  IF velocity => 0: B\n", "mc.rdr")
    assert render_syntax_error(info.value).splitlines() == [
        "mc.rdr:2:15: unexpected '=>': expected AND, OR, a conclusion (upper-case words such as GO LEFT), "
        "a comparison (<, <=, >, >=, ==, !=) or ':'",
        "    IF velocity => 0: B",
        "                ^",
        "hint: did you mean >=?",
    ]
    coloured = render_syntax_error(info.value, color=True)
    assert "\x1b[" in coloured and "mc.rdr:2:15" in coloured


def test_bytes_that_are_not_text_are_located_errors():
    with pytest.raises(RdrSyntaxError) as info:
        decode_source(b"IF 1==1: A\n  IF x: \xff\n", "f.rdr")
    assert (info.value.location.line, info.value.location.column) == (2, 9)
    with pytest.raises(RdrSyntaxError) as info:
        decode_source(b"IF a: A\nIF\x00", "f.rdr")
    assert (info.value.location.line, info.value.location.column) == (2, 3)
    with pytest.raises(RdrSyntaxError, match="UTF-16"):
        decode_source("IF a: A".encode("utf-16"), "f.rdr")
    assert decode_source(b"\xef\xbb\xbfIF a: A\r\n", "f.rdr") == "IF a: A\n"


def test_deep_nesting_of_rules_parses_without_recursion():
    depth = 3000
    text = "".join("  " * i + f"IF x > {i}: A\n" for i in range(depth))
    kb = parse(text)
    assert kb.depth() == depth
    assert kb == parse(text)  # equality is iterative too


def test_absurdly_nested_conditions_are_refused_with_a_location():
    for text in ("IF " + "(" * 5000 + "a" + ")" * 5000 + ": X\n", "IF " + "NOT " * 5000 + "a: X\n"):
        with pytest.raises(RdrSyntaxError, match="nests more than"):
            parse(text)
    assert parse("IF " + "(" * 50 + "a" + ")" * 50 + ": X\n").root.conclusion == "X"


def test_a_run_of_open_levels_is_refused_where_it_passes_the_limit():
    # Up to MAX_OPEN levels open at once, the depth is checked when the innermost part is read
    # (the error points at the level past MAX_CONDITION_DEPTH, counted from the inside) ...
    inside = "IF " + "(" * MAX_OPEN + "a" + ")" * MAX_OPEN + ": X\n"
    with pytest.raises(RdrSyntaxError, match="nests more than 100 levels deep") as info:
        parse(inside)
    first = 4 + MAX_OPEN - MAX_CONDITION_DEPTH  # that group's "(" ...
    assert (info.value.location.line, info.value.location.column) == (1, first)
    assert (
        info.value.location.end_column == len(inside) - 4 - MAX_OPEN + MAX_CONDITION_DEPTH + 1
    )  # ... to its ")"
    # ... past that, the line is refused at the "(" or NOT that opens one more, read no further.
    for opener in ("(", "NOT ", "NOT (a OR "):
        text = "IF " + opener * (MAX_OPEN + 1) + "a" + ": X\n"
        with pytest.raises(RdrSyntaxError, match="nests more than 100 levels deep") as info:
            parse(text)
        opened = MAX_OPEN + 1 if opener != "NOT (a OR " else MAX_OPEN // 2 + 1
        column = 4 + len(opener) * (opened - 1)
        assert (info.value.location.line, info.value.location.column) == (1, column), opener
    # An operand closes the NOTs before it: a long line of them opens one at a time.
    many = parse("IF " + " AND ".join(["NOT a"] * (3 * MAX_OPEN)) + " AND NOT (NOT (b)): X\n")
    assert len(many.root.condition.operands) == 3 * MAX_OPEN + 1


def test_megabyte_lines_parse_or_fail_located_and_fast():
    long_rule = "IF " + " AND ".join(["a > 1"] * 20000) + ": X\n"
    assert len(parse(long_rule).root.condition.operands) == 20000
    start = time.process_time()
    with pytest.raises(RdrSyntaxError) as info:
        parse("IF " + "(" * 1_000_000 + ": X\n")
    assert time.process_time() - start < 30
    shown = render_syntax_error(info.value)
    assert max(len(line) for line in shown.splitlines()) < 400  # the line is shown in a window
    comment = parse("#" + "x" * 1_000_000 + "\nIF a: X\n")
    assert len(comment.root.comments.leading[0]) == 1_000_000


def test_condition_errors_name_the_condition_source():
    with pytest.raises(RdrkitError) as info:
        parse_condition("velocity >")
    assert str(info.value).startswith("<condition>:1:")
