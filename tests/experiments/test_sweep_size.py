"""A sweep says how big it is before it runs, and refuses one beyond the cap unless --large."""

import time

import pytest

from rdrkit.cli import main
from rdrkit.experiments import ConfigError
from rdrkit.experiments.sweep_config import MAX_SETTINGS, parse_sweep, setting_count

TEN = "[" + ", ".join(str(0.05 + i / 100) for i in range(10)) + "]"
HUGE = (
    '[sweep]\nexperiments = ["UQL"]\nruns = 1\nepisodes = 1\n[axes]\n'
    + "seed = [0,1,2,3,4,5,6,7,8,9]\nmax_steps = [100,200,300,400,500,600,700,800,900,1000]\n"
    + "".join(f"{k} = {TEN}\n" for k in ("alpha", "gamma", "epsilon", "ppr_decay"))
)


def test_the_settings_are_counted_without_building_them():
    axes = {"a": [1, 2, 3], "b": [1, 2], "c": [1, 2, 3, 4]}
    assert setting_count(axes, "product") == 24
    assert setting_count(axes, "one-at-a-time") == 1 + 2 + 1 + 3


def test_a_product_of_six_axes_of_ten_values_is_refused_at_once():
    began = time.perf_counter()
    with pytest.raises(ConfigError, match=r"s.toml:5:1: .*1,000,000 settings .* over the limit of 10,000"):
        parse_sweep(HUGE, "s.toml", max_settings=MAX_SETTINGS)
    assert time.perf_counter() - began < 30  # counted, not built (building took a minute and 739 MB)


def test_the_cli_refuses_it_and_names_the_way_out(tmp_path, capsys):
    config = tmp_path / "s.toml"
    config.write_text(HUGE)
    assert main(["sweep", str(config), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "1,000,000 settings" in err and "--large" in err and "one-at-a-time" in err
    assert not (tmp_path / "out").exists()


def test_the_cli_says_how_big_the_sweep_is_before_it_runs(tmp_path, capsys):
    config = tmp_path / "s.toml"
    config.write_text(
        '[sweep]\nexperiments = ["UQL", "PI-R"]\nruns = 3\nepisodes = 4\n[axes]\nseed = [0, 1]\n'
    )
    blocker = tmp_path / "out"
    blocker.write_text("a file where the results directory would go")
    assert main(["sweep", str(config), "--out", str(blocker)]) == 2
    err = capsys.readouterr().err
    assert f"{config}: 2 settings (product), 4 experiments, 12 runs, 48 episodes at most" in err


def test_an_experiment_says_how_big_it_is_before_it_runs(tmp_path, capsys):
    config = tmp_path / "e.toml"
    config.write_text(
        '[defaults]\nenv = "rdrkit/MountainCar-v0"\nruns = 3\nepisodes = 4\n'
        '[experiments.UQL]\nagent = "q"\n[experiments.PI-R]\nagent = "pi"\nuser = "informative-realistic"\n'
    )
    blocker = tmp_path / "out"
    blocker.write_text("a file where the results directory would go")
    assert main(["experiment", str(config), "--out", str(blocker), "--runs", "5"]) == 2
    err = capsys.readouterr().err
    assert f"{config}: 2 experiments, 10 runs, 40 episodes at most" in err
