"""Nonsense is refused with a word, never accepted silently; CSV messages say what is wrong."""

from pathlib import Path

import pytest

from rdrkit.cli import main

KBS = Path(__file__).resolve().parents[1] / "knowledge_bases"
MC, SC = str(KBS / "mc_full.rdr"), str(KBS / "sc_avoid.rdr")


def test_lint_statistics_with_a_machine_format_is_refused(capsys):
    assert main(["lint", "--statistics", "--format", "json", MC]) == 2
    assert "--statistics prints a table" in capsys.readouterr().err


def test_lint_says_which_folder_holds_no_rule_files(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    main(["lint", str(tmp_path / "empty")])
    assert "no .rdr files found in" in capsys.readouterr().err
    main(["lint", MC, str(tmp_path / "empty")])
    assert f"no .rdr files found in {tmp_path / 'empty'}" in capsys.readouterr().err


def test_test_with_nothing_to_test_is_not_a_pass(tmp_path, capsys):
    kb = tmp_path / "kb.rdr"
    kb.write_text("IF TRUE: EXPLORE\n")
    assert main(["test", str(kb)]) == 2
    assert "nothing to test" in capsys.readouterr().err


def test_diff_across_two_environments_is_refused(capsys):
    assert main(["diff", MC, SC]) == 2
    assert "is for rdrkit/MountainCar-v0" in capsys.readouterr().err


def test_diff_of_a_file_against_another_env_is_refused(capsys):
    assert main(["diff", MC, MC, "--env", "CartPole-v1"]) == 2
    assert "is a knowledge base for rdrkit/MountainCar-v0, not CartPole-v1" in capsys.readouterr().err
    assert main(["diff", MC, MC, "--env", "rdrkit/MountainCar-v0"]) == 0


@pytest.mark.parametrize(
    "text, where, message",
    [
        (
            'position,velocity,expected\n-0.5,"0.01,GO RIGHT\n-0.5,0.01,GO RIGHT\n',
            ":2:6:",
            "quote is not closed",
        ),
        ("position;velocity;expected\n-0.5;0.01;GO RIGHT\n", ":1:9:", "separated by semicolons"),
        ("position\tvelocity\texpected\n-0.5\t0.01\tGO RIGHT\n", ":1:9:", "separated by tabs"),
        (b"position,velocity,expected\n-0.5,0\x00,GO RIGHT\n", ":2:7:", "a case file (CSV) is text"),
        ("position,velocity,expected\n-0.5,1_0,GO RIGHT\n", ":2:6:", "'1_0' is not a number"),
    ],
)
def test_case_file_messages_say_what_is_wrong(tmp_path, capsys, text, where, message):
    cases = tmp_path / "c.csv"
    cases.write_bytes(text if isinstance(text, bytes) else text.encode())
    assert main(["test", MC, str(cases)]) == 2
    err = capsys.readouterr().err
    assert f"{cases}{where} error: " in err and message in err
