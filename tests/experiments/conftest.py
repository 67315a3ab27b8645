"""Fixtures for the experiment tests: the fake engine's name and its call log."""

from __future__ import annotations

import pytest

FAKE_ENGINE = "tests.experiments.fake_engine"


@pytest.fixture
def engine_log(tmp_path, monkeypatch):
    """The file the fake engine logs its calls to (read it with ``calls(engine_log)``)."""
    path = tmp_path / "engine.log"
    monkeypatch.setenv("RDRKIT_FAKE_ENGINE_LOG", str(path))
    return path


def calls(path) -> list[str]:
    """The chunks the fake engine computed, in order."""
    return path.read_text().splitlines() if path.exists() else []


def tiny_specs(runs: int = 4, episodes: int = 5, names=("UQL", "PI-R", "MCRDR-FULL")):
    """A few small specs (the fake engine ignores what the agents would do)."""
    from rdrkit.agents.spec import ExperimentSpec

    users = {
        "UQL": None,
        "PI-R": "informative-realistic",
        "MCRDR-FULL": "rules:mc_full",
        "NPI-R": "informative-realistic",
        "PI-R-NOPPR": "informative-realistic",
        "SC-UQL": None,
    }
    agents = {
        "UQL": "q",
        "PI-R": "pi",
        "MCRDR-FULL": "rdr",
        "NPI-R": "npi",
        "PI-R-NOPPR": "pi-noppr",
        "SC-UQL": "q",
    }
    env = {"SC-UQL": "rdrkit/SelfDrivingCar-v0"}
    return tuple(
        ExperimentSpec(
            name=n,
            env=env.get(n, "rdrkit/MountainCar-v0"),
            agent=agents[n],
            user=users[n],
            runs=runs,
            episodes=episodes,
        )
        for n in names
    )
