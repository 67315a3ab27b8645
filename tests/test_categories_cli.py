"""The commands on a categorical knowledge base: check, classify, show, schema, diff."""

from __future__ import annotations

import json
from pathlib import Path

from rdrkit.cli import main

ROOT = Path(__file__).resolve().parents[1]
TAXI = ROOT / "knowledge_bases" / "gym" / "taxi.rdr"


def test_the_bundled_taxi_file_checks_and_lints_clean(capsys):
    assert main(["check", "-q", str(TAXI)]) == 0
    assert main(["lint", str(TAXI)]) == 0


def test_classify_takes_and_shows_category_values_by_name(capsys):
    case = "taxi-row=0,taxi-col=4,passenger=green,destination=red"
    assert main(["classify", str(TAXI), "--case", case, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["conclusion"] == "PICKUP" and out["case"]["passenger"] == "green"
    assert (
        main(["classify", str(TAXI), "--case", "taxi-row=0,taxi-col=4,passenger=gren,destination=red"]) == 2
    )
    err = capsys.readouterr().err
    assert "passenger is a category" in err and "did you mean green?" in err
    assert main(["classify", str(TAXI), "--case", "taxi-row=0,taxi-col=4,passenger=2,destination=red"]) == 2


def test_schema_names_taxi_s_categories(capsys):
    assert main(["schema", "--env", "Taxi-v3"]) == 0
    out = capsys.readouterr().out
    assert "@feature passenger category {red, green, yellow, blue, in-taxi}" in out
    assert "@feature destination category {red, green, yellow, blue}" in out


def test_a_taxi_file_of_codes_is_refused_with_the_names_of_the_codes(tmp_path, capsys):
    old = tmp_path / "old.rdr"
    old.write_text(
        "@env Taxi-v3\n@feature passenger number [0, 4] {0, 1, 2, 3, 4}\nIF 1==1: EXPLORE\n"
        "  IF passenger == 2: PICKUP\n"
    )
    assert main(["check", str(old)]) == 1
    err = capsys.readouterr().err
    assert "'passenger' is a category in Taxi-v3" in err and "2 is yellow" in err


def test_diff_finds_the_region_a_category_changes(tmp_path, capsys):
    a, b = tmp_path / "a.rdr", tmp_path / "b.rdr"
    head = "@feature w category {sunny, rain, snow}\n@feature t number [0, 10]\n"
    a.write_text(head + "IF 1==1: EXPLORE\n  IF w in {rain, snow}: UMBRELLA\n")
    b.write_text(head + "IF 1==1: EXPLORE\n  IF w == rain: UMBRELLA\n")
    assert main(["diff", str(a), str(b)]) == 1
    out = capsys.readouterr().out
    assert "where w == snow" in out and "w=snow" in out
