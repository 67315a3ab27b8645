"""Every command takes its options anywhere among its positionals, and any word after ``--``.

FINDINGS: ``rdrkit test KB --output F cases.csv`` was refused. The parser now parses every
command intermixed; these tests hold each command in ``rdrkit.cli.COMMANDS`` to it (a new
command without an example here fails the first test).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from rdrkit import cli

# command -> (the words with options between the positionals, the same words options first)
MIXED: dict[str, tuple[str, str]] = {
    "check": ("a.rdr --quiet b.rdr --color never c.rdr", "--quiet --color never a.rdr b.rdr c.rdr"),
    "fmt": ("a.rdr --check b.rdr", "--check a.rdr b.rdr"),
    "show": ("kb.rdr --format dot --case x=1", "--format dot --case x=1 kb.rdr"),
    "classify": ("--case x=1 kb.rdr --json --case y=2", "--case x=1 --json --case y=2 kb.rdr"),
    "lint": ("a.rdr --select RDR1 b.rdr --fix c.rdr", "--select RDR1 --fix a.rdr b.rdr c.rdr"),
    "validate": (
        "a.rdr --env MountainCar-v0 b.rdr --states 50",
        "--env MountainCar-v0 --states 50 a.rdr b.rdr",
    ),
    "rule": ("--list RDR101", "--list RDR101"),
    "teach": (
        "--env MountainCar-v0 kb.rdr --paused --seed 3",
        "--env MountainCar-v0 --paused --seed 3 kb.rdr",
    ),
    "experiment": ("c.toml --out o --quick", "--out o --quick c.toml"),
    "reproduce": ("--quick --out o --seed 2", "--out o --seed 2 --quick"),
    "test": (
        "kb.rdr --output F cases.csv --format json more.csv",
        "--output F --format json kb.rdr cases.csv more.csv",
    ),
    "diff": (
        "old.rdr --format json new.rdr --env MountainCar-v0",
        "--format json --env MountainCar-v0 old.rdr new.rdr",
    ),
    "fit": ("kb.rdr --cases c.csv -o out.rdr --dry-run", "--cases c.csv -o out.rdr --dry-run kb.rdr"),
    "correct": ("kb.rdr --case x=1 --want A -o out.rdr", "--case x=1 --want A -o out.rdr kb.rdr"),
    "schema": ("--names a,b --env Taxi-v3", "--env Taxi-v3 --names a,b"),
    "lsp": ("--stdio", "--stdio"),
    "sweep": ("s.toml --out o --jobs 2", "--out o --jobs 2 s.toml"),
}


def _parse(command: str, words: str) -> argparse.Namespace:
    return cli.parse([command, *words.split()], command)


def test_every_command_has_an_example():
    assert set(MIXED) == set(cli.COMMANDS)


@pytest.mark.parametrize("command", sorted(MIXED))
def test_options_may_stand_between_positionals(command):
    mixed, canonical = MIXED[command]
    assert vars(_parse(command, mixed)) == vars(_parse(command, canonical))


def _positionals(command: str) -> list[argparse.Action]:
    chosen = cli._build_parser(command)[1]
    assert chosen is not None
    return [a for a in chosen._actions if not a.option_strings]


def _given(command: str, args: argparse.Namespace) -> list[str]:
    """The positional words, in order."""
    words: list[str] = []
    for action in _positionals(command):
        value = getattr(args, action.dest)
        words += [str(v) for v in value] if isinstance(value, list) else [] if value is None else [str(value)]
    return words


@pytest.mark.parametrize("command", sorted(c for c in MIXED if _positionals(c)))
def test_a_word_after_double_dash_is_a_positional_even_with_a_leading_dash(command):
    """``rdrkit check -- -odd.rdr``: argparse's intermixed parsing dropped the ``--``."""
    words = MIXED[command][0].split()
    given = _given(command, _parse(command, " ".join(words)))
    last = given[-1]  # moved behind "--", with a leading dash
    at = len(words) - 1 - words[::-1].index(last)
    moved = [*words[:at], *words[at + 1 :], "--", f"-{last}"]
    assert _given(command, cli.parse([command, *moved], command)) == [*given[:-1], f"-{last}"]


def test_words_after_double_dash_keep_their_order_and_may_look_like_options():
    args = cli.parse(["test", "-o", "r.txt", "kb.rdr", "a.csv", "--", "-b.csv", "--format", "c.csv"], "test")
    assert (args.file, args.cases, args.output, args.format) == (
        "kb.rdr",
        ["a.csv", "-b.csv", "--format", "c.csv"],
        "r.txt",
        "text",
    )


def test_the_cli_checks_a_file_named_like_an_option(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    source = Path(cli.__file__).resolve().parent.parent / "knowledge_bases" / "mc_half.rdr"
    (tmp_path / "-odd.rdr").write_bytes(source.read_bytes())
    assert cli.main(["check", "--", "-odd.rdr"]) == 0
    assert capsys.readouterr().out.startswith("-odd.rdr: ok")
