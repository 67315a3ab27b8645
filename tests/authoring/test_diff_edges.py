"""diff at the edges: each file's @no-advice, regions with no float or beyond 2^53, exact witnesses."""

import pytest

from rdrkit.authoring.semdiff import semantic_diff
from rdrkit.cli import main
from rdrkit.engine import classify
from rdrkit.kb import Case
from rdrkit.syntax import parse

HEAD = "@feature x number\n"


def kb(body: str, header: str = HEAD):
    return parse(header + "IF TRUE: EXPLORE\n" + body, "k.rdr")


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def test_the_same_tree_under_different_no_advice_lines_differs(tmp_path, capsys):
    tree = "IF TRUE: EXPLORE\n  IF x > 1: A\n"
    old = write(tmp_path, "old.rdr", HEAD + "@no-advice EXPLORE\n" + tree)
    new = write(tmp_path, "new.rdr", HEAD + "@no-advice A\n@conclusion A\n@conclusion EXPLORE\n" + tree)
    assert main(["diff", old, new]) == 1
    out = capsys.readouterr().out
    assert "2 regions classified differently" in out and "A = no advice" in out


@pytest.mark.parametrize(
    "body",
    ["  IF x > 1e16: A\n", "  IF x > 1e308: A\n", "  IF x > 9007199254740993: A\n", "  IF x < -1e300: A\n"],
)
def test_regions_beyond_2_to_the_53_get_a_witness_that_is_in_them(tmp_path, capsys, body):
    old, new = kb(body), kb("  IF FALSE: A\n")
    (change,) = semantic_diff(old, new)
    case = Case.of(dict(change.witness))
    assert classify(old, case).conclusion == "A" and classify(new, case).conclusion == "EXPLORE"
    a = write(tmp_path, "a.rdr", HEAD + "IF TRUE: EXPLORE\n" + body)
    b = write(tmp_path, "b.rdr", HEAD + "IF TRUE: EXPLORE\n  IF FALSE: A\n")
    assert main(["diff", a, b]) == 1
    assert main(["diff", "--git", "kb.rdr", a, "0" * 40, "100644", b, "0" * 40, "100644"]) == 0
    out = capsys.readouterr().out
    assert "internal error" not in out and "e.g. x=" in out


def test_a_region_between_two_neighbouring_floats_holds_no_case(tmp_path, capsys):
    old = kb("  IF x > 0.3 AND x < 0.30000000000000004: A\n")
    assert semantic_diff(old, kb("  IF FALSE: A\n")) == []
    a = write(tmp_path, "a.rdr", HEAD + "IF TRUE: EXPLORE\n  IF x > 0.3 AND x < 0.30000000000000004: A\n")
    b = write(tmp_path, "b.rdr", HEAD + "IF TRUE: EXPLORE\n  IF FALSE: A\n")
    assert main(["diff", "--git", "kb.rdr", a, "0" * 40, "100644", b, "0" * 40, "100644"]) == 0
    assert "internal error" not in capsys.readouterr().out


def test_the_text_witness_reads_back_as_a_case_that_differs(tmp_path, capsys):
    a = write(tmp_path, "a.rdr", HEAD + "IF TRUE: EXPLORE\n  IF x > 0.1234567: A\n")
    b = write(tmp_path, "b.rdr", HEAD + "IF TRUE: EXPLORE\n  IF x > 0.1234568: A\n")
    assert main(["diff", a, b]) == 1
    line = next(t for t in capsys.readouterr().out.splitlines() if "e.g." in t)
    value = float(line.split("x=")[1])
    assert value == 0.1234568  # the shortest text that reads back, not 0.123457
    case = Case.of({"x": value})
    first, second = (parse(open(p, encoding="utf-8").read()) for p in (a, b))  # noqa: SIM115
    assert classify(first, case).conclusion != classify(second, case).conclusion
