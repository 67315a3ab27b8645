"""``rdrkit fit`` and ``rdrkit test`` on categorical columns and labels that are no bare words."""

from __future__ import annotations

import random

from rdrkit.cli import main
from rdrkit.conditions import Compare, Feature, Symbol, walk
from rdrkit.engine import classify
from rdrkit.syntax import parse_file


def _cases(path, with_header: bool) -> list[tuple[str, float, str]]:
    r = random.Random(0)
    rows = []
    for _ in range(60):
        outlook, temp = r.choice(["sunny", "overcast", "rain"]), float(r.randint(10, 35))
        play = outlook == "overcast" or (outlook == "sunny" and temp < 25)
        rows.append((outlook, temp, "Play-yes" if play else "Play-no"))
    path.write_text("outlook,temperature,expected\n" + "".join(f"{o},{t:g},{e}\n" for o, t, e in rows))
    return rows


def test_fit_splits_a_category_by_its_values_and_the_tree_reads_back(tmp_path):
    cases = tmp_path / "weather.csv"
    rows = _cases(cases, True)
    out = tmp_path / "out.rdr"
    assert main(["fit", str(tmp_path / "new.rdr"), "--cases", str(cases), "-o", str(out)]) == 0
    kb = parse_file(out)
    spec = kb.header.feature("outlook")
    assert (
        spec is not None and spec.type == "category" and set(spec.categories) == {"sunny", "overcast", "rain"}
    )
    tests = [c for _, n in kb.nodes() for c in walk(n.condition) if isinstance(c, Compare)]
    assert any(c.left == Feature("outlook") and isinstance(c.right, Symbol) for c in tests)
    for outlook, temp, expected in rows:
        assert classify(kb, {"outlook": outlook, "temperature": temp}).conclusion == expected
    assert main(["check", "-q", str(out)]) == 0
    assert main(["test", str(out), str(cases)]) == 0


def test_a_case_file_names_a_category_value_the_header_lacks(tmp_path, capsys):
    kb = tmp_path / "w.rdr"
    kb.write_text("@feature outlook category {sunny, rain}\nIF 1==1: EXPLORE\n")
    cases = tmp_path / "c.csv"
    cases.write_text("outlook,expected\nsnowy,EXPLORE\n")
    assert main(["test", str(kb), str(cases)]) == 2
    err = capsys.readouterr().err
    assert "c.csv:2:1" in err and "outlook is a category" in err and "sunny, rain" in err
