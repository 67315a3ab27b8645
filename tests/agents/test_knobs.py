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


def test_the_spec_has_every_knob_with_its_default_and_collects_them() -> None:
    """``Knobs`` is the one definition: the spec's fields follow it, and ``knobs()`` reads them all."""
    from dataclasses import fields

    from rdrkit.agents.knobs import KNOB_FIELDS, KNOB_OPTIONS

    spec_defaults = {f.name: f.default for f in fields(ExperimentSpec)}
    assert {name: spec_defaults.get(name) for name in KNOB_FIELDS} == {
        f.name: f.default for f in fields(Knobs)
    }
    changed = {
        name: ("paper" if name == "mc_start" else 0.5) for name in ("ppr_decay", "reuse_floor", "mc_start")
    }
    assert ExperimentSpec("X", MC, "q", **changed).knobs() == Knobs(**changed)  # type: ignore[arg-type]  # a dict of mixed value types
    for name, options in KNOB_OPTIONS.items():
        assert getattr(Knobs(), name) == options[0]  # the default is listed first
        with pytest.raises(RdrValueError, match=f"{name} must be"):
            ExperimentSpec("X", MC, "q", **{name: "no-such-option"})  # type: ignore[arg-type]  # a wrong value on purpose


def test_every_table_has_one_home() -> None:
    """The CLI, the session and the users' table read the kinds' and knobs' tables, not copies."""
    from rdrkit.agents import user_table
    from rdrkit.agents.kinds import USER_KINDS
    from rdrkit.agents.knobs import DEFAULT_RETENTION, RETENTIONS, SESSION_RETENTION
    from rdrkit.commands import teach
    from rdrkit.tui import trainer_factory

    assert teach.RETENTIONS is RETENTIONS and DEFAULT_RETENTION == RETENTIONS[0] == "ppr"
    assert trainer_factory.DEFAULT_RETENTION == SESSION_RETENTION in RETENTIONS
    assert tuple(USER_KINDS.values()) == (user_table.EVALUATIVE, user_table.INFORMATIVE, user_table.RULES)
    assert {k.advice for k in KINDS.values()} - {None} == set(USER_KINDS)


def test_the_new_retentions_are_options_of_the_spec() -> None:
    ExperimentSpec("X", MC, "rdr", "rules:mc_reversed", retention="trial")
    ExperimentSpec("X", MC, "rdr", "rules:mc_full", retention="always")
    with pytest.raises(RdrValueError, match="did you mean 'trial'"):
        ExperimentSpec("X", MC, "rdr", "rules:mc_full", retention="trail")
