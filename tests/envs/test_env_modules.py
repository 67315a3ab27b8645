"""Rules are data: an @env module:Id in a rule file or config never imports the module; --env does."""

import sys

import pytest

from rdrkit.cli import main

HEADER = "@feature x number [0, 1]\n@conclusion A -> 0\n@conclusion B -> 1\nIF x > 0.5: A\n"


@pytest.fixture
def hostile(tmp_path, monkeypatch):
    """A module that would leave a mark if imported, on sys.path as a working directory is."""
    module = "rdrkit_hostile_probe"
    mark = tmp_path / "RAN"
    (tmp_path / f"{module}.py").write_text(f"open({str(mark)!r}, 'w').write('ran')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr("rdrkit.envs.modules._NAMED", set())  # nothing named by an earlier test
    yield module, mark
    sys.modules.pop(module, None)


@pytest.mark.parametrize("command", ["validate", "check", "lint", "teach", "show"])
def test_a_rule_files_env_never_imports_its_module(hostile, tmp_path, capsys, command):
    module, mark = hostile
    kb = tmp_path / "kb.rdr"
    kb.write_text(f"@env {module}:Foo-v0\n" + HEADER)
    main([command, str(kb)])
    err = capsys.readouterr().err
    assert not mark.exists() and module not in sys.modules
    assert "Traceback" not in err
    if command in ("validate", "teach"):  # the commands that make the env say why they refuse
        assert "only when you name it on the command line" in err


def test_the_zen_of_python_is_not_printed_by_a_rule_file(tmp_path, capsys):
    kb = tmp_path / "kb.rdr"
    kb.write_text("@env this:Foo-v0\n" + HEADER)
    sys.modules.pop("this", None)
    assert main(["validate", str(kb)]) == 2
    out, err = capsys.readouterr()
    assert "Beautiful is better" not in out and "this" not in sys.modules
    assert "--env this:Foo-v0" in err


def test_an_experiment_config_never_imports_its_envs_module(hostile, tmp_path, capsys):
    module, mark = hostile
    config = tmp_path / "c.toml"
    config.write_text(f'[experiments.A]\nagent = "q"\nenv = "{module}:Foo-v0"\nruns = 1\nepisodes = 1\n')
    assert main(["experiment", str(config), "--out", str(tmp_path / "out")]) == 2
    assert not mark.exists() and module not in sys.modules
    assert "Traceback" not in capsys.readouterr().err


def test_a_module_named_on_the_command_line_is_imported(hostile, tmp_path, capsys):
    module, mark = hostile
    kb = tmp_path / "kb.rdr"
    kb.write_text(f"@env {module}:Foo-v0\n" + HEADER)
    main(["validate", str(kb), "--env", f"{module}:Foo-v0"])
    assert mark.exists()  # the user named it: imported, as gymnasium.make would
