"""Two rows with one case and two answers: ``rdrkit fit`` says so, for both kinds of tree.

It said "auto gave no rule" (single) and "no condition holds on the case and not on the
cornerstone of line ?" (multiple: the rule was added by the fit and has no line yet).
"""

from __future__ import annotations

import pytest

from rdrkit.cli import main

ROWS = "taxi-row,taxi-col,passenger,destination,expected\n0,0,red,green,PICKUP\n1,1,red,green,NORTH\n0,0,red,green,SOUTH\n"


@pytest.mark.parametrize("kind", ["single", "multiple"])
def test_a_case_twice_with_two_answers_is_named_with_its_twin(tmp_path, capsys, monkeypatch, kind):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "twins.csv").write_text(ROWS)
    code = main(["fit", "new.rdr", "--env", "Taxi-v3", "--kind", kind, "--cases", "twins.csv", "--dry-run"])
    out = capsys.readouterr()
    assert code == 1
    said = out.out + out.err
    assert "twins.csv:4: still wrong: the same case as twins.csv:2, which expects PICKUP" in said
    assert "line ?" not in said
    assert not (tmp_path / "new.rdr").exists()  # --dry-run writes nothing
