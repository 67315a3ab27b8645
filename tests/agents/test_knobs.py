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
        ({"car_collision": "resets"}, "car_collision is the self-driving car's knob"),
        ({"car_collision": "restarts", "env": CAR}, "car_collision must be 'ends' or 'resets'"),
        ({"reuse_floor": 1.5}, r"reuse_floor must lie in \[0, 1\]"),
        ({"goal_position": "paper", "env": CAR}, "Mountain Car's knobs"),
        ({"bins": "offset", "env": CAR}, "Mountain Car's knobs"),
        ({"retention": "per-visit", "ppr_clock": "step"}, "ppr_clock must be 'episode'"),
        ({"unavailable": "lose"}, "did you mean 'lost'"),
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


def test_the_session_defaults_to_the_retention_that_met_the_whole_bar() -> None:
    """Issue 21's rule: the session leaves "floor" only for a retention meeting all 44 lines;
    "trial-recheck" did on seed 3 (docs/agents.md, "The bar, measured"), "trial" did not."""
    from rdrkit.agents.knobs import SESSION_RETENTION, TRIAL_MARGINS
    from rdrkit.tui.trainer_factory import make_trainer

    assert SESSION_RETENTION == "trial-recheck" and TRIAL_MARGINS[SESSION_RETENTION] > 0
    from rdrkit.agents.rdr_model import initial_kb

    trainer = make_trainer(MC, agent="rdr", advisor=None, seed=0, kb=initial_kb(MC))
    assert trainer.knobs.retention == "trial-recheck"
    assert trainer.trials is not None and trainer.trials.margin == TRIAL_MARGINS["trial-recheck"]


def test_the_new_retentions_are_options_of_the_spec() -> None:
    ExperimentSpec("X", MC, "rdr", "rules:mc_reversed", retention="trial")
    ExperimentSpec("X", MC, "rdr", "rules:mc_full", retention="always")
    with pytest.raises(RdrValueError, match="did you mean 'trial'"):
        ExperimentSpec("X", MC, "rdr", "rules:mc_full", retention="trail")


def test_issue_22_readings_are_what_they_say() -> None:
    """Each new reading's defining behaviour, on the smallest example that shows it."""
    from rdrkit.agents.optimal import optimal_action, wrong_actions
    from rdrkit.envs import discretiser

    pi = KINDS["pi"]
    assert reuse_probability(pi, Knobs(ppr_clock="step"), 50, 0, 2) == 0.8 * 0.95**2
    assert reuse_probability(pi, Knobs(), 2, 0, 50) == 0.8 * 0.95**2
    at_rest = {"position": -0.5, "velocity": 0.0}
    assert optimal_action(MC, at_rest) == 0 and optimal_action(MC, at_rest, "right") == 2
    assert optimal_action(MC, {"position": -0.5, "velocity": -0.01}, "right") == 0
    assert wrong_actions(MC, 0, 3) == [1, 2] and wrong_actions(MC, 0, 3, "opposite") == [2, 2]
    assert wrong_actions(CAR, 3, 5, "opposite") == [2, 2, 2, 2]
    equal, offset = discretiser(MC), discretiser(MC, offset=True)
    # velocity 0 is a bin edge of the equal bins and the middle of an offset bin
    assert equal.index([-0.5, -0.001]) != equal.index([-0.5, 0.0])
    assert offset.index([-0.5, -0.001]) == offset.index([-0.5, 0.0]) == offset.index([-0.5, 0.001])
    assert offset.n_states == equal.n_states == 400


def test_the_paper_goal_is_the_track_end() -> None:
    import gymnasium

    from rdrkit.envs import register_envs

    register_envs()
    for goal, done in ((0.5, True), (0.6, False)):
        env = gymnasium.make(MC, goal_position=goal).unwrapped
        env.reset(seed=0)
        env.state = (0.51, 0.01)  # one step carries it past gymnasium's goal, short of the paper's
        assert env.step(2)[2] is done and 0.5 < env.state[0] < 0.6


def test_lost_states_cut_persistent_interactions_and_accumulate_keeps_wrong_advice() -> None:
    from rdrkit.agents import run_batch
    from rdrkit.agents.optimal import optimal_action
    from rdrkit.agents.reference import make_trainer

    spec = ExperimentSpec("X", MC, "pe", "evaluative-realistic", runs=2, episodes=4)
    asked, lost = (
        run_batch(spec.with_(unavailable=u), [0, 1]).interactions.sum() for u in ("asked-again", "lost")
    )
    assert lost < 0.6 * asked  # an unavailable user's pairs are gone: about availability x pairs
    wrong = {}
    for option in ("repeat", "accumulate"):
        trainer = make_trainer(
            ExperimentSpec(
                "X", MC, "pi-noppr", f"informative-pessimistic+{option}", episodes=3, max_steps=400
            ),
            0,
        )
        for _ in range(3):
            trainer.run_episode()
        kept = [s for s in range(400) if trainer.retained_action[s] >= 0]
        # a kept state's optimal action, read at the middle of its bin
        d = trainer.discretiser
        mids = {
            s: {
                "position": d.lows[0] + (s // 20 + 0.5) * d.widths[0],
                "velocity": d.lows[1] + (s % 20 + 0.5) * d.widths[1],
            }
            for s in kept
        }
        wrong[option] = sum(trainer.retained_action[s] != optimal_action(MC, mids[s]) for s in kept) / len(
            kept
        )
    assert wrong["accumulate"] > wrong["repeat"] + 0.1
