"""gymnasium's "Taxi-v3 is out of date" is not printed where rdrkit makes the env; other warnings are.

rdrkit registers Taxi-v3 again (gymnasium dropped it) as Taxi-v4 with the same defaults, and
gymnasium then warns on every make. ``rdrkit schema --env Taxi-v3 --names``, ``rdrkit
validate --env Taxi-v3`` and ``rdrkit experiment`` on Taxi printed it on stderr.
"""

from __future__ import annotations

import os
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

gymnasium = pytest.importorskip("gymnasium")

from rdrkit.envs import register_envs  # noqa: E402
from rdrkit.gym_make import make  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
OUT_OF_DATE = "Taxi-v3 is out of date"


def _warned(call) -> list[str]:
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        call()
    return [str(w.message) for w in seen]


def test_gymnasium_itself_warns_about_the_alias():
    """The control: without rdrkit's make the warning is there (so the tests below can fail)."""
    register_envs()
    assert any(OUT_OF_DATE in m for m in _warned(lambda: gymnasium.make("Taxi-v3")))


def test_rdrkits_make_is_quiet_about_the_alias_and_keeps_every_other_warning():
    register_envs()
    got = _warned(lambda: make("Taxi-v3", render_mode="no-such-mode"))
    assert not any(OUT_OF_DATE in m for m in got)
    assert any("no-such-mode" in m for m in got)  # gymnasium's render-mode warning stays


def test_another_env_is_made_as_gymnasium_makes_it():
    got = _warned(lambda: make("FrozenLake-v1", render_mode="no-such-mode"))
    assert any("no-such-mode" in m for m in got)


def _stderr(*args: str, cwd: Path = ROOT) -> str:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.pop("PYTHONWARNINGS", None)
    done = subprocess.run(
        [sys.executable, "-m", "rdrkit", *args], cwd=cwd, capture_output=True, text=True, env=env, timeout=300
    )
    assert done.returncode == 0, done.stderr
    return done.stderr


def test_schema_with_a_names_file_says_nothing_on_stderr(tmp_path):
    names = tmp_path / "names.toml"
    names.write_text('actions = ["SOUTH", "NORTH", "EAST", "WEST", "PICK", "DROP"]\n')
    assert OUT_OF_DATE not in _stderr("schema", "--env", "Taxi-v3", "--names", str(names))


def test_validate_on_taxi_says_nothing_about_the_alias():
    assert OUT_OF_DATE not in _stderr(
        "validate", "knowledge_bases/gym/taxi.rdr", "--env", "Taxi-v3", "--states", "50"
    )


def test_an_experiment_on_taxi_says_nothing_about_the_alias(tmp_path):
    config = tmp_path / "taxi.toml"
    rules = ROOT / "knowledge_bases" / "gym" / "taxi.rdr"
    config.write_text(
        'title = "taxi"\n[defaults]\nenv = "Taxi-v3"\nruns = 1\nepisodes = 2\nseed = 0\n'
        f'[experiments.RDR]\nagent = "rdr"\nuser = "rules:{rules}"\n'
    )
    err = _stderr("experiment", str(config), "--out", str(tmp_path / "out"), "--jobs", "1")
    assert "RDR" in err and OUT_OF_DATE not in err
