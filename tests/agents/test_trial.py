"""Trial retention: each unit of kept advice followed while following it has paid off."""

from __future__ import annotations

import pytest

from rdrkit.agents import Trainer
from rdrkit.agents.kinds import KINDS
from rdrkit.agents.knobs import Knobs, reuse_probability
from rdrkit.agents.rdr_model import initial_kb, insert_rule
from rdrkit.agents.trial import ACTIONS, RuleTrials
from rdrkit.kb import Provenance
from rdrkit.syntax import parse_condition

MC = "rdrkit/MountainCar-v0"


def episode(
    trials: RuleTrials, returns: dict[str, float], *, fired: tuple[str, ...] | None = None
) -> dict[str, bool]:
    """One episode: which units were followed, after crediting the return of the arms taken.

    The episode's return is looked up by the arms: ``returns[key]`` when unit ``key`` alone
    is not followed, ``returns["all"]`` when every unit is.
    """
    arms = {k: r.follows for k, r in trials.units.items()}
    for key in trials.units if fired is None else fired:
        trials.follows(key)
    off = [k for k, on in arms.items() if not on]
    trials.end_episode(returns["all"] if not off else returns.get(",".join(off), -1000.0))
    return arms


def test_a_new_unit_is_followed_then_tried_unfollowed_after_one_episode() -> None:
    trials = RuleTrials(growth=5.0, step=0.25)
    trials.unit("T")
    trials.plan()
    assert episode(trials, {"all": -120.0, "T": -1000.0}) == {"T": True}
    assert episode(trials, {"all": -120.0, "T": -1000.0}) == {"T": False}  # the first trial
    record = trials.units["T"]
    assert (record.on_episodes, record.off_episodes, record.trials) == (1, 1, 1)
    assert record.advantage() == 880.0
    # a good rule keeps being followed; its next trial comes after 5 more episodes
    arms = [episode(trials, {"all": -120.0, "T": -1000.0})["T"] for _ in range(7)]
    assert arms == [True, True, True, True, True, False, True]


def test_a_unit_that_does_worse_than_the_agent_alone_is_dropped() -> None:
    trials = RuleTrials(growth=5.0, step=0.25)
    trials.unit("T")
    trials.plan()
    episode(trials, {"all": -500.0, "T": -400.0})
    episode(trials, {"all": -500.0, "T": -400.0})
    record = trials.units["T"]
    assert not record.follows and record.trials == 1  # the first comparison is no change of mind
    for _ in range(5):  # not followed, until its trial (followed) after 5 episodes
        assert not episode(trials, {"all": -100.0, "T": -400.0})["T"]
    assert episode(trials, {"all": -100.0, "T": -400.0})["T"]  # the trial does far better
    assert record.follows and record.trials == 0  # the evidence changed its mind: checked again soon
    assert record.on_return == -300.0


def test_a_tie_goes_to_not_following() -> None:
    trials = RuleTrials(growth=5.0, step=0.25)
    trials.unit("T")
    trials.plan()
    episode(trials, {"all": -1000.0, "T": -1000.0})  # both arms at the step cap
    episode(trials, {"all": -1000.0, "T": -1000.0})
    assert trials.units["T"].preferred() is False


def test_one_unit_is_on_trial_at_a_time_and_only_it_is_credited() -> None:
    trials = RuleTrials(growth=5.0, step=0.25)
    for key in ("T", "TF"):
        trials.unit(key)
    trials.plan()
    returns = {"all": -120.0, "T": -600.0, "TF": -900.0}
    assert episode(trials, returns) == {"T": True, "TF": True}
    assert episode(trials, returns) == {"T": False, "TF": True}  # T's trial; TF waits
    t, tf = trials.units["T"], trials.units["TF"]
    assert (t.off_episodes, tf.on_episodes) == (1, 1)  # TF is not credited with T's trial
    assert episode(trials, returns) == {"T": True, "TF": False}
    assert (tf.off_return, t.on_return) == (-900.0, -120.0)


def test_a_unit_made_during_an_episode_is_not_credited_with_it() -> None:
    trials = RuleTrials(growth=5.0, step=0.25)
    trials.plan()
    trials.follows("T")  # a rule inserted mid-episode: followed at once
    trials.end_episode(-1000.0)
    record = trials.units["T"]
    assert (record.on_episodes, record.follows, record.on_trial) == (0, True, False)


def test_a_unit_on_trial_that_did_not_apply_stays_due() -> None:
    trials = RuleTrials(growth=5.0, step=0.25)
    for key in ("T", "TF"):
        trials.unit(key)
    trials.plan()
    episode(trials, {"all": -120.0})
    assert trials.units["T"].on_trial
    episode(trials, {"all": -120.0}, fired=("TF",))  # T never applied: TF's episode counts
    assert trials.units["T"].on_trial and trials.units["TF"].on_episodes == 2


def taught() -> object:
    """The teaching session's case: two right rules in the model before the first step."""
    kb = initial_kb(MC)
    for text, speed, conclusion in (("velocity < 0", -0.01, "GO LEFT"), ("velocity >= 0", 0.01, "GO RIGHT")):
        prov = Provenance(by="teacher", episode=0, step=0)
        kb, _ = insert_rule(
            kb, {"position": -0.5, "velocity": speed}, parse_condition(text), conclusion, prov
        )
    return kb


def test_the_trainer_follows_each_rule_by_its_arm() -> None:
    assert reuse_probability(KINDS["pi"], Knobs(retention="trial"), 90, 0) == 1.0
    assert reuse_probability(KINDS["pi"], Knobs(retention="always"), 90, 0) == 1.0
    trainer = Trainer(MC, "rdr", None, seed=3, kb=taught(), knobs=Knobs(retention="trial"), max_steps=300)
    assert trainer.trials is not None and list(trainer.trials.units) == ["T", "TF"]
    chosen: dict[tuple[int, bool], set[str]] = {}
    while trainer.episode < 2:
        record = trainer.step()
        chosen.setdefault((record.episode, record.case["velocity"] < 0), set()).add(record.chosen_by)
    # episode 0 follows both rules on every step; episode 1 tries "T" (velocity < 0) unfollowed
    assert chosen[(0, True)] == chosen[(0, False)] == chosen[(1, False)] == {"advice"}
    assert "advice" not in chosen[(1, True)]
    units = trainer.trials.units
    assert (units["T"].trials, units["T"].off_episodes, units["TF"].on_episodes) == (1, 1, 1)
    assert trainer.ppr_probability() == 0.5  # episode 2: TF's trial, T back or dropped


@pytest.mark.parametrize("agent", ["pi", "pe"])
def test_state_based_advice_is_one_unit(agent: str) -> None:
    import numpy as np

    from rdrkit.agents import make_user

    user = "informative-realistic" if agent == "pi" else "evaluative-realistic"
    advisor = make_user(user, MC, persistent=True, rng=np.random.default_rng(0))
    trainer = Trainer(MC, agent, advisor, seed=0, knobs=Knobs(retention="trial"), max_steps=200)
    for _ in range(3):
        trainer.run_episode()
    assert trainer.trials is not None
    assert list(trainer.trials.units) == [ACTIONS if agent == "pi" else "evaluations"]


def test_trial_retention_is_deterministic() -> None:
    def steps() -> list[int]:
        trainer = Trainer(MC, "rdr", None, seed=5, kb=taught(), knobs=Knobs(retention="trial"), max_steps=300)
        for _ in range(6):
            trainer.run_episode()
        return trainer.episode_steps

    assert steps() == steps()
