"""The engine's knobs: their schedules, and bad values refused with a hint."""

from __future__ import annotations

import pytest

from rdrkit.agents import ExperimentSpec
from rdrkit.agents.kinds import KINDS
from rdrkit.agents.knobs import Knobs, epsilon_at, reuse_probability
from rdrkit.errors import RdrValueError

MC, CAR = "rdrkit/MountainCar-v0", "rdrkit/SelfDrivingCar-v0"


def test_schedules() -> None:
    pi, noppr = KINDS["pi"], KINDS["pi-noppr"]
    assert epsilon_at(0.1, Knobs(), 30) == 0.1
    assert epsilon_at(0.1, Knobs(epsilon_schedule="decaying", epsilon_decay=0.5), 2) == 0.025
    assert reuse_probability(pi, Knobs(), 1, 99) == 0.8 * 0.95
    assert reuse_probability(pi, Knobs(retention="per-visit"), 99, 1) == 0.8 * 0.95
    assert reuse_probability(pi, Knobs(retention="floor", reuse_floor=0.3), 60, 0) == 0.3
    assert reuse_probability(noppr, Knobs(retention="floor"), 60, 0) == 1.0


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"retention": "per_visit"}, "did you mean 'per-visit'"),
        ({"epsilon_schedule": "decay"}, "did you mean 'decaying'"),
        ({"mc_start": "paper", "env": CAR}, "Mountain Car's knobs"),
        ({"car_start_velocity": "random"}, "the self-driving car's knob"),
        ({"reuse_floor": 1.5}, r"reuse_floor must lie in \[0, 1\]"),
    ],
)
def test_bad_knobs_are_refused(changes: dict, message: str) -> None:
    with pytest.raises(RdrValueError, match=message):
        ExperimentSpec(**{"name": "X", "env": MC, "agent": "q", **changes})


def test_defaults_are_todays_engine() -> None:
    assert ExperimentSpec("X", MC, "q").knobs() == Knobs()


def test_the_retention_names_and_the_sessions_default_have_one_home() -> None:
    from rdrkit.agents import spec
    from rdrkit.agents.knobs import DEFAULT_TEACH_RETENTION, RETENTIONS
    from rdrkit.commands import teach

    assert spec.RETENTIONS is RETENTIONS and RETENTIONS[0] == "ppr"  # the paper's, every experiment's
    assert sorted(teach.RETENTIONS) == sorted(RETENTIONS)  # the CLI's copy (no engine import)
    assert teach.RETENTIONS[0] == DEFAULT_TEACH_RETENTION
    ExperimentSpec("X", MC, "rdr", "rules:mc_reversed", retention="trial")
    with pytest.raises(RdrValueError, match="did you mean 'trial'"):
        ExperimentSpec("X", MC, "rdr", "rules:mc_full", retention="trail")
