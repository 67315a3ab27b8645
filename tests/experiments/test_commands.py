"""``rdrkit experiment`` and ``rdrkit reproduce`` end to end, on rdrkit's real engine."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest

from rdrkit.cli import main
from tests.experiments.test_pipeline import summary_schema

TINY = """\
[defaults]
env = "rdrkit/MountainCar-v0"
runs = 3
episodes = 2
[quick]
runs = 2
episodes = 1
[experiments.UQL]
agent = "q"
[experiments.PI-R]
agent = "pi"
user = "informative-realistic"
[experiments.MCRDR-FULL]
agent = "rdr"
user = "rules:mc_full"
[experiments.SC-RDR]
env = "rdrkit/SelfDrivingCar-v0"
agent = "rdr"
user = "rules:sc_avoid"
runs = 2
"""


def test_reproduce_quick_writes_every_output_and_says_where(tmp_path, capsys):
    out = tmp_path / "results"
    code = main(["reproduce", "--quick", "--runs", "2", "--episodes", "1", "--jobs", "1", "--out", str(out)])
    stdout = capsys.readouterr().out
    assert f"Results in {out}/" in stdout and "tables.md" in stdout and "sc_rules.png" in stdout
    summary = json.loads((out / "summary.json").read_text())
    failing = [c["id"] for c in summary["claims"] if not c["holds"]]
    assert len(summary["claims"]) >= 15 and code == 0  # claims are results; --strict gates on them
    assert f"of {len(summary['claims'])} claims hold (one-sided Welch" in stdout
    if failing:
        assert f"Not holding: {', '.join(failing)}." in stdout
    # quick mode says what its numbers are not, in the closing lines and in tables.md
    tables = (out / "tables.md").read_text()
    for text in (stdout, tables):
        assert "1 episodes per run, not the paper's 100" in text and "not comparable" in text
        assert "holds a different set of claims" in text  # quick mode's verdicts are not the full run's
    assert "Matched by construction, not counted: rule-counts-match-paper" in stdout
    guide = stdout.strip().splitlines()[-1].split(": ", 1)[1]
    assert guide.endswith("REPRODUCTION.md") and Path(guide).is_file()  # the pointer leads to the file
    assert all({"estimate", "ci95", "p_value", "p_holm", "verdict"} <= c.keys() for c in summary["claims"])
    jsonschema.validate(summary, summary_schema(runs=2, episodes=1))
    strict = main(
        [
            "reproduce",
            "--quick",
            "--runs",
            "2",
            "--episodes",
            "1",
            "--jobs",
            "1",
            "--out",
            str(out),
            "--strict",
        ]
    )
    assert strict == (1 if failing else 0)  # resumed from the same results
    rdr = summary["experiments"]["MCRDR-FULL"]
    assert 1 <= rdr["mean_interactions"] <= 2  # the MC-FULL user has two rules to give
    assert summary["experiments"]["UQL"]["mean_interactions"] == 0
    assert len((out / "episodes.csv").read_text().splitlines()) == 1 + 26 * 2  # 26 experiments x 2 runs


def test_experiment_results_do_not_depend_on_jobs_or_chunks(tmp_path, capsys):
    config = tmp_path / "tiny.toml"
    config.write_text(TINY)
    assert main(["experiment", str(config), "--jobs", "1", "--out", str(tmp_path / "a")]) == 0
    assert (
        main(["experiment", str(config), "--jobs", "2", "--chunk-runs", "1", "--out", str(tmp_path / "b")])
        == 0
    )
    assert (
        main(["experiment", str(config), "--jobs", "1", "--batch-runs", "2", "--out", str(tmp_path / "c")])
        == 0
    )
    for name in ("summary.json", "episodes.csv", "tables.md"):
        first = (tmp_path / "a" / name).read_bytes()
        assert first == (tmp_path / "b" / name).read_bytes() == (tmp_path / "c" / name).read_bytes(), name
    capsys.readouterr()
    # the same command again resumes: nothing left to compute
    assert main(["experiment", str(config), "--jobs", "2", "--out", str(tmp_path / "b")]) == 0
    assert "(0 runs computed, 11 reused)" in capsys.readouterr().out


def test_quick_and_overrides_change_the_specs(tmp_path, capsys):
    config = tmp_path / "tiny.toml"
    config.write_text(TINY)
    out = tmp_path / "q"
    assert (
        main(["experiment", str(config), "--quick", "--only", "UQL", "--seed", "7", "--out", str(out)]) == 0
    )
    entry = json.loads((out / "summary.json").read_text())["experiments"]["UQL"]
    assert (entry["runs"], entry["episodes"], entry["spec"]["seed"]) == (2, 1, 7)
    assert main(["experiment", str(config), "--out", str(out)]) == 2  # other results: refused
    assert "--force" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [["experiment", "x.toml"], ["reproduce"], ["sweep", "x.toml"]])
def test_an_empty_out_is_refused_not_taken_as_the_current_directory(argv, capsys):
    assert main([*argv, "--out", ""]) == 2
    assert "argument --out: give a directory" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--runs", "100000"], "argument --runs: a run count is at most 99999 (docs/experiments.md)"),
        (["--episodes", "100001"], "argument --episodes: an episode count is at most 100000"),
        (["--jobs", "1025"], "argument --jobs: a number of processes is at most 1024"),
        (["--chunk-runs", "100000"], "argument --chunk-runs: a run count is at most 99999"),
        (["--seed", str(2**63)], "argument --seed: a seed is at most 9223372036854775807"),
        (["--runs", "5000", "--episodes", "5000"], "5000 runs x 5000 episodes is more than the 10,000,000"),
    ],
)
def test_sizes_beyond_the_documented_limits_are_refused_before_anything_is_written(
    tmp_path, capsys, argv, message
):
    out = tmp_path / "out"
    assert main(["reproduce", "--quick", "--out", str(out), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not out.exists()


def test_a_config_beyond_the_limits_is_a_located_error(tmp_path, capsys):
    config = tmp_path / "big.toml"
    config.write_text(
        '[experiments.U]\nenv = "rdrkit/MountainCar-v0"\nagent = "q"\nruns = 4000\nepisodes = 4000\n'
    )
    assert main(["experiment", str(config), "--out", str(tmp_path / "out")]) == 2
    assert f"{config}:1:1: error: U: 4000 runs x 4000 episodes" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
