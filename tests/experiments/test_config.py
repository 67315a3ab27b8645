"""Experiment configs: the shipped ones mirror paper.py; bad ones get located, readable errors."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from rdrkit.agents.spec import AGENTS, ExperimentSpec
from rdrkit.cli import main
from rdrkit.experiments import GROUPS, ConfigError, load_config, paper_specs, parse_config
from rdrkit.experiments.config import KNOWN_AGENTS, QuickSettings

ROOT = Path(__file__).resolve().parents[2]

GOOD = """\
title = "custom"
[defaults]
env = "rdrkit/MountainCar-v0"
runs = 3
[quick]
runs = 1
[experiments.UQL]
agent = "q"
alpha = 1
[experiments.mine]
agent = "pi"
user = "informative-realistic"
ppr_decay = 0.1
episodes = 7
"""


@pytest.mark.parametrize("group", GROUPS, ids=lambda g: g.key)
def test_shipped_config_mirrors_paper_py(group):
    config = load_config(ROOT / "experiments" / f"{group.key}.toml")
    assert config.title == group.title
    assert config.quick == QuickSettings(group.quick_runs, group.quick_episodes)
    expected = tuple(ExperimentSpec(name=n, **{**group.defaults, **v}) for n, v in group.experiments.items())
    assert config.specs == expected


def test_shipped_configs_cover_reproduce_exactly():
    shipped = {p.stem for p in (ROOT / "experiments").glob("*.toml")}
    assert shipped == {g.key for g in GROUPS}
    in_configs = {s.name for g in GROUPS for s in load_config(ROOT / "experiments" / f"{g.key}.toml").specs}
    assert in_configs == {s.name for s in paper_specs()}
    assert len(paper_specs()) == 26  # the paper's 25 and PI-O-NOPPR (a claim of section 6.1 needs it)


def test_good_config_parses_with_defaults_and_numbers_widened():
    config = parse_config(GOOD, "good.toml")
    uql, mine = config.specs
    assert (uql.name, uql.runs, uql.alpha, type(uql.alpha)) == ("UQL", 3, 1.0, float)
    assert (mine.user, mine.episodes, mine.ppr_decay) == ("informative-realistic", 7, 0.1)
    assert config.quick == QuickSettings(runs=1)


def test_the_config_checker_knows_the_engines_agents():
    assert set(KNOWN_AGENTS) == set(AGENTS)


BAD = [
    (
        '[defaults]\nenv = "rdrkit/MountainCar-v0"\nepisodez = 3\n[experiments.U]\nagent = "q"\n',
        "bad.toml:3:1: unknown key 'episodez' in [defaults]; did you mean 'episodes'?",
    ),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\n  runs = "10"\n',
        "bad.toml:4:3: 'runs' must be an integer, found a string '10'",
    ),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "qq"\n',
        "bad.toml:3:1: unknown agent 'qq'; did you mean 'q'?",
    ),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCr-v0"\nagent = "q"\n',
        "bad.toml:2:1: unknown env 'rdrkit/MountainCr-v0'; did you mean 'rdrkit/MountainCar-v0'?",
    ),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "pi"\nuser = "informative-realist"\n',
        "bad.toml:4:1: unknown user 'informative-realist'; did you mean 'informative-realistic'?",
    ),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\nalpha = 2\n',
        "bad.toml:4:1: 'alpha' must be > 0 and <= 1, found 2",
    ),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\nruns = 0\n',
        "bad.toml:4:1: 'runs' must be >= 1 and <= 99999, found 0",
    ),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\nseed = true\n',
        "bad.toml:4:1: 'seed' must be an integer, found a boolean True",
    ),
    ('[experiments.U]\nenv = "rdrkit/MountainCar-v0"\n', "bad.toml:1:1: experiment 'U' needs 'agent'"),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\nuser = "informative-realistic"\n',
        "bad.toml:1:1: U: agent 'q' takes no user",
    ),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\nppr_schedule = "linar"\n',
        "bad.toml:1:1: U: ppr_schedule must be 'multiplicative' or 'linear', not 'linar'; did you mean 'linear'?",
    ),
    (
        'titel = "x"\n[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\n',
        "bad.toml:1:1: unknown key 'titel' in the config's top level; did you mean 'title'?",
    ),
    (
        '[quick]\nepisodes = 2.5\n[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\n',
        "bad.toml:2:1: 'episodes' must be an integer, found a number 2.5",
    ),
    (
        '[experiments."a b"]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\n',
        "bad.toml:1:1: experiment name 'a b' must be letters",
    ),
    ("experiments = 3\n", "bad.toml:1:1: [experiments] must be a table, found an integer"),
    ('title = "x"\n', "the config defines no experiment"),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\nq_init = nan\n',
        "bad.toml:4:1: 'q_init' must be a finite number, found a number nan",
    ),
    ('[experiments.U]\nenv = "rdrkit/MountainCar-v0\nagent = "q"\n', "bad.toml:2:"),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\nepisodes = 100001\n',
        "bad.toml:4:1: 'episodes' must be >= 1 and <= 100000, found 100001",
    ),
    (
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\nmax_steps = 1000001\n',
        "bad.toml:4:1: 'max_steps' must be >= 1 and <= 1000000, found 1000001",
    ),
]


@pytest.mark.parametrize("text, expected", BAD)
def test_bad_config_is_a_located_readable_error(text, expected):
    with pytest.raises(ConfigError) as info:
        parse_config(text, "bad.toml")
    assert expected in str(info.value)
    assert all(p[0].file == "bad.toml" for p in info.value.problems)


def test_every_problem_is_reported_at_once_in_line_order():
    text = (
        '[defaults]\nenv = "rdrkit/MountainCar-v0"\n[experiments.A]\nagent = "q"\nrunz = 1\n'
        '[experiments.B]\nagent = "pi"\nuser = "nobody"\n'
    )
    with pytest.raises(ConfigError) as info:
        parse_config(text, "bad.toml")
    lines = [p[0].line for p in info.value.problems]
    assert lines == [5, 8]


def test_cli_reports_a_bad_config_without_a_traceback(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\nepsilom = 0.1\n')
    assert main(["experiment", str(bad), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:4:1: error: unknown key 'epsilom'" in err and "did you mean 'epsilon'?" in err
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_cli_reports_a_missing_config(tmp_path, capsys):
    assert main(["experiment", str(tmp_path / "nope.toml"), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "No such file" in err and "Traceback" not in err


def test_cli_only_with_an_unknown_name_suggests_one(tmp_path, capsys):
    good = tmp_path / "good.toml"
    good.write_text(GOOD)
    assert main(["experiment", str(good), "--only", "mime", "--out", str(tmp_path / "out")]) == 2
    assert "did you mean 'mine'?" in capsys.readouterr().err


def test_a_users_own_knowledge_base_is_found_relative_to_the_config(tmp_path):
    (tmp_path / "kbs").mkdir()
    (tmp_path / "kbs" / "mine.rdr").write_text("IF TRUE: EXPLORE\n  IF velocity < 0: GO LEFT\n")
    text = '[experiments.R]\nenv = "rdrkit/MountainCar-v0"\nagent = "rdr"\nuser = "rules:kbs/{}"\n'
    config = parse_config(text.format("mine.rdr"), str(tmp_path / "c.toml"))
    assert config.specs[0].user == f"rules:{(tmp_path / 'kbs' / 'mine.rdr').resolve()}"
    with pytest.raises(ConfigError, match=r"c.toml:4:1: user 'rules:kbs/nope.rdr': no knowledge base at"):
        parse_config(text.format("nope.rdr"), str(tmp_path / "c.toml"))
    (tmp_path / "kbs" / "bad.rdr").write_text("whatever\n")  # checked when the config is read
    with pytest.raises(ConfigError, match=r"c.toml:4:1: R: user .*bad.rdr:1:1: unexpected 'whatever'"):
        parse_config(text.format("bad.rdr"), str(tmp_path / "c.toml"))


@pytest.mark.parametrize("command", ["experiment", "sweep"])
def test_cli_refuses_a_config_that_is_not_a_regular_file(tmp_path, capsys, command):
    # A device or a FIFO nobody writes would be read forever; both are refused at once.
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    for config in ("/dev/zero", str(fifo)):
        assert main([command, config, "--out", str(tmp_path / "out")]) == 2
        assert f"rdrkit: error: {config}: not a regular file" in capsys.readouterr().err
