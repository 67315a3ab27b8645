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


# A file that names Taxi only by its @env (no @feature lines) is typed by the environment's
# schema: its cases give categories by name and a name Taxi lacks is an error, as with a header.
ENV_ONLY = (
    "@env Taxi-v3\nIF TRUE: EXPLORE\n  IF passenger == red AND taxi-row == 0 AND taxi-col == 0: PICKUP\n"
)


def test_classify_checks_a_case_against_the_environment_of_an_env_only_file(tmp_path, capsys):
    kb = tmp_path / "taxi.rdr"
    kb.write_text(ENV_ONLY)
    good = "taxi-row=0,taxi-col=0,passenger=red,destination=blue"
    assert main(["classify", str(kb), "--case", good]) == 0
    assert "PICKUP" in capsys.readouterr().out
    for bad, said in [
        ("taxi-row=0,taxi-col=0,passenger=purple,destination=blue", "passenger is a category"),
        ("taxi-row=0,taxi-col=0,passenger=2,destination=blue", "passenger is a category"),
        ("taxi-row=0,taxi-col=0,pasenger=red,destination=blue", "no feature 'pasenger'"),
    ]:
        assert main(["classify", str(kb), "--case", bad]) == 2, bad
        err = capsys.readouterr().err
        assert said in err and "Traceback" not in err, err


def test_a_case_file_is_typed_by_the_environment_of_an_env_only_file(tmp_path, capsys):
    kb, cases = tmp_path / "taxi.rdr", tmp_path / "cases.csv"
    kb.write_text(ENV_ONLY)
    head = "taxi-row,taxi-col,passenger,destination,expected\n"
    cases.write_text(head + "0,0,red,blue,PICKUP\n0,1,red,blue,EXPLORE\n")
    assert main(["test", str(kb), str(cases)]) == 0
    capsys.readouterr()
    cases.write_text(head + "0,0,red,blue,PICKUP\n0,0,purple,blue,PICKUP\n")
    assert main(["test", str(kb), str(cases)]) == 2
    err = capsys.readouterr().err
    assert f"{cases}:3:5" in err and "'purple' is not one of its values" in err
    cases.write_text(head + "0,0,red,blue,PICK UP\n")
    assert main(["test", str(kb), str(cases)]) == 2
    assert "PICK UP" in capsys.readouterr().err


def test_schema_names_lets_a_names_file_name_the_codes_check_accepts(tmp_path, capsys):
    # Blackjack's dealer card and usable ace are codes rdrkit does not name; --names names them,
    # and the header it prints is one check accepts and the rules read by name.
    names = tmp_path / "names.toml"
    cards = ["none", "ace", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]
    names.write_text(f"[categories]\ndealer-card = {cards!r}\nusable-ace = ['no', 'yes']\n".replace("'", '"'))
    assert main(["schema", "--env", "Blackjack-v1", "--names", str(names)]) == 0
    header = capsys.readouterr().out
    assert "@feature dealer-card category {none, ace, two," in header
    assert "@feature usable-ace category {no, yes}" in header
    kb = tmp_path / "bj.rdr"
    kb.write_text(
        header + "IF TRUE: EXPLORE\n  IF dealer-card == ace AND usable-ace == no AND player-sum < 17: HIT\n"
    )
    assert main(["check", str(kb)]) == 0, capsys.readouterr().err
    assert main(["lint", str(kb)]) == 0
    from rdrkit.policy import RulePolicy

    policy = RulePolicy(str(kb))
    assert policy((12, 1, 0)) == 1 and policy((12, 1, 1)) is None and policy((12, 2, 0)) is None
    # the wrong number of names, or names over Taxi's own categories, are still refused
    wrong = header.replace("{no, yes}", "{no, yes, maybe}")
    kb.write_text(wrong + "IF TRUE: EXPLORE\n")
    assert main(["check", str(kb)]) == 1
    assert "unless the header names each of its 2 codes (3 names are given)" in capsys.readouterr().err
    kb.write_text("@env Taxi-v3\n@feature passenger category {r, g, y, b, t}\nIF TRUE: EXPLORE\n")
    assert main(["check", str(kb)]) == 1
    assert "has the categories red, green, yellow, blue, in-taxi in Taxi-v3" in capsys.readouterr().err
    # a paper environment's built-in schema is what its rules read: no names over its Booleans
    kb.write_text("@env rdrkit/SelfDrivingCar-v0\n@feature front category {no, yes}\nIF TRUE: EXPLORE\n")
    assert main(["check", str(kb)]) == 1


def test_diff_of_an_env_only_file_reads_category_values_as_values(tmp_path, capsys):
    kb = tmp_path / "taxi.rdr"
    kb.write_text(ENV_ONLY)
    assert main(["diff", str(kb), str(TAXI)]) == 1
    out = capsys.readouterr().out
    witnesses = [ln.strip()[len("e.g. ") :] for ln in out.splitlines() if ln.strip().startswith("e.g. ")]
    assert witnesses
    for w in witnesses:  # every witness is a Taxi case: its four features, no feature 'red'
        assert [pair.split("=")[0] for pair in w.split(", ")] == [
            "taxi-row",
            "taxi-col",
            "passenger",
            "destination",
        ], w


def test_a_misspelt_category_value_has_an_unsafe_fix_that_lint_applies_checked(tmp_path, capsys):
    kb = tmp_path / "taxi.rdr"
    kb.write_text(
        "@env Taxi-v3\n@kind multiple\nIF TRUE: EXPLORE\n  IF passenger == gren: PICKUP\n"
        "  IF passenger in {red, yelow} AND destination != yelow: NORTH\n    IF passenger != gren: STOP\n"
    )
    assert main(["lint", "--fix", str(kb)]) == 1  # a guess: not applied without --unsafe-fixes
    assert "hidden fixes can be enabled with the --unsafe-fixes option" in capsys.readouterr().out
    main(["lint", "--fix", "--unsafe-fixes", str(kb)])
    text = kb.read_text()
    # every misspelling of the category's value, each by its own category's values
    assert "passenger == green" in text and "passenger != green" in text
    assert "passenger in {red, yellow}" in text and "destination != yellow" in text
    capsys.readouterr()
    assert main(["check", str(kb)]) == 0
    # a header category: the value is a value there too
    own = tmp_path / "w.rdr"
    own.write_text(
        "@kind multiple\n@feature w category {dry, wet}\n@conclusion GO LEFT\nIF TRUE: EXPLORE\n  IF w == wett OR w in {wett}: GO LEFT\n"
    )
    main(["lint", "--fix", "--unsafe-fixes", str(own)])
    assert "IF w == wet OR w in {wet}: GO LEFT" in own.read_text()


def test_a_misspelt_feature_read_by_a_set_test_is_renamed_by_its_fix(tmp_path, capsys):
    kb = tmp_path / "g.rdr"
    kb.write_text(
        "@feature gear number [1, 3] {1, 2, 3}\n@conclusion X\nIF TRUE : EXPLORE\n  IF geer in {1, 2} : X\n"
    )
    main(["lint", "--fix", "--unsafe-fixes", str(kb)])
    assert "IF gear in {1, 2} : X" in kb.read_text(), capsys.readouterr()  # the verified write refused it
