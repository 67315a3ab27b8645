"""One verdict: check rejects a header that contradicts @env, as lint does; a config's rules user
for the wrong environment, or an env rules cannot use, is found when the config is read."""

import pytest

from rdrkit.cli import main


def test_check_rejects_a_header_that_contradicts_its_env_as_lint_does(tmp_path, capsys):
    kb = tmp_path / "kb.rdr"
    kb.write_text("@env rdrkit/MountainCar-v0\n@conclusion GO LEFT -> 7\nIF TRUE: EXPLORE\n")
    assert main(["lint", str(kb)]) == 1
    assert "RDR205" in capsys.readouterr().out
    assert main(["check", str(kb)]) == 1
    err = capsys.readouterr().err
    assert f"{kb}:2:1: error: 'GO LEFT' is action 0" in err and "RDR205" in err


def test_check_still_accepts_a_gymnasium_id_lint_does_not_know_by_heart(tmp_path, capsys):
    kb = tmp_path / "kb.rdr"
    kb.write_text("@env CartPole-v1\nIF TRUE: EXPLORE\n  IF pole-angle > 0: PUSH RIGHT\n")
    assert main(["check", str(kb)]) == 0, capsys.readouterr().err


@pytest.mark.parametrize(
    "user, env, message",
    [
        ("rules:mc_full", "CartPole-v1", "is a knowledge base for rdrkit/MountainCar-v0, not CartPole-v1"),
        ("rules:sc_avoid", "rdrkit/MountainCar-v0", "is a knowledge base for rdrkit/SelfDrivingCar-v0"),
    ],
)
def test_a_rules_user_for_the_wrong_env_is_found_when_the_config_is_read(
    tmp_path, capsys, user, env, message
):
    config = tmp_path / "c.toml"
    config.write_text(
        f'[experiments.A]\nagent = "rdr"\nenv = "{env}"\nuser = "{user}"\nruns = 1\nepisodes = 1\n'
    )
    out = tmp_path / "out"
    assert main(["experiment", str(config), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"{config}:4:1: error: A: user '{user}' {message}" in err
    assert not out.exists()  # no manifest left behind


def test_a_users_own_kb_that_reads_other_features_is_found_when_the_config_is_read(tmp_path, capsys):
    (tmp_path / "mine.rdr").write_text("IF TRUE: EXPLORE\n  IF speed > 0: GO LEFT\n")
    config = tmp_path / "c.toml"
    config.write_text(
        '[experiments.A]\nagent = "rdr"\nenv = "rdrkit/MountainCar-v0"\nuser = "rules:mine.rdr"\nruns = 1\n'
    )
    assert main(["experiment", str(config), "--out", str(tmp_path / "out")]) == 2
    assert "reads speed, which rdrkit/MountainCar-v0 does not have" in capsys.readouterr().err


def test_an_env_rules_cannot_use_says_why_not_unknown(tmp_path, capsys):
    config = tmp_path / "pendulum.toml"
    config.write_text('[experiments.A]\nagent = "q"\nenv = "Pendulum-v1"\nruns = 1\nepisodes = 1\n')
    assert main(["experiment", str(config), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "unknown env" not in err and "the action space is Box" in err and "Discrete" in err
