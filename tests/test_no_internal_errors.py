"""Inputs that were internal errors in 0.2: deep TOML, symbolic-link loops, an infinite size limit."""

import pytest

from rdrkit.cli import main

DEEP_ARRAY = "[" * 5000 + "]" * 5000
DEEP_TABLE = "{a = " * 5000 + "1" + "}" * 5000


def _clean(err: str) -> None:
    assert "internal error" not in err and "Traceback" not in err


@pytest.mark.parametrize("value", [DEEP_ARRAY, DEEP_TABLE])
@pytest.mark.parametrize("command", ["experiment", "sweep"])
def test_deeply_nested_toml_configs_are_located_errors(tmp_path, capsys, command, value):
    config = tmp_path / "c.toml"
    key = "[sweep]\nexperiments = " if command == "sweep" else "[experiments.A]\nagent = "
    config.write_text(key + value + "\n")
    assert main([command, str(config), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    _clean(err)
    assert f"{config}:2:" in err and "nested more than 100 deep" in err


@pytest.mark.parametrize("value", [DEEP_ARRAY, DEEP_TABLE])
def test_deeply_nested_lint_settings_are_an_error(tmp_path, capsys, value):
    (tmp_path / "pyproject.toml").write_text("[tool.rdrkit.lint]\nselect = " + value + "\n")
    kb = tmp_path / "kb.rdr"
    kb.write_text("IF TRUE: A\n")
    assert main(["lint", str(kb)]) == 2
    err = capsys.readouterr().err
    _clean(err)
    assert "pyproject.toml" in err and "nested more than 100 deep (at line 2" in err


def test_nesting_inside_strings_and_comments_does_not_count(tmp_path):
    from rdrkit import tomltext

    text = 'a = "' + "[" * 500 + '"\n# ' + "{" * 500 + "\nb = [[1], [2]]\n"
    assert tomltext.loads(text) == {"a": "[" * 500, "b": [[1], [2]]}


@pytest.mark.parametrize("argv", [["lint"], ["lint", "--fix"], ["validate"], ["check"], ["fmt"]])
def test_a_symbolic_link_loop_is_a_read_error(tmp_path, capsys, argv):
    loop = tmp_path / "loop.rdr"
    loop.symlink_to(loop)
    assert main([*argv, str(loop)]) == 2
    err = capsys.readouterr().err
    _clean(err)
    assert "loop.rdr" in err and "symbolic links" in err


@pytest.mark.parametrize("value", ["inf", "-inf", "nan", "1e400"])
def test_an_infinite_size_limit_is_refused(tmp_path, capsys, monkeypatch, value):
    kb = tmp_path / "kb.rdr"
    kb.write_text("IF TRUE: A\n")
    monkeypatch.setenv("RDRKIT_MAX_INPUT_BYTES", value)
    assert main(["check", str(kb)]) == 2
    err = capsys.readouterr().err
    _clean(err)
    assert "RDRKIT_MAX_INPUT_BYTES" in err
