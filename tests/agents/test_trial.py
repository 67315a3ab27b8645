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


def arms_over(trials: RuleTrials, returns: dict[str, float], n: int) -> list[bool]:
    """Unit T's arm in each of ``n`` episodes (T the only unit)."""
    return [episode(trials, returns)["T"] for _ in range(n)]


def test_trial_recheck_re_tries_a_unit_whose_lead_is_small_after_every_episode() -> None:
    """Advice only a little better than the untrained agent (870 steps against the cap's
    1000): "trial" settles on it and tries it again after 5, then 25 episodes; with a margin,
    its lead (130 < 0.25 x 870) keeps it on trial every other episode."""
    small_lead = {"all": -870.0, "T": -1000.0}
    plain, recheck = RuleTrials(growth=5.0, step=0.25), RuleTrials(growth=5.0, step=0.25, margin=0.25)
    for trials in (plain, recheck):
        trials.unit("T")
        trials.plan()
    assert arms_over(plain, small_lead, 10) == [True, False] + [True] * 5 + [False] + [True] * 2
    assert arms_over(recheck, small_lead, 10) == [True, False] * 5
    assert recheck.units["T"].close(0.25) and not recheck.units["T"].close(0.0)


def test_trial_recheck_drops_the_unit_once_the_agent_alone_overtakes_it() -> None:
    trials = RuleTrials(growth=5.0, step=0.25, margin=0.25)
    trials.unit("T")
    trials.plan()
    arms_over(trials, {"all": -870.0, "T": -1000.0}, 4)
    # the agent learns: its own episodes now take 500 steps; the next recheck sees it, the
    # unit is dropped, and (a change of mind) tried once more, followed, after one episode
    arms = arms_over(trials, {"all": -870.0, "T": -500.0}, 8)
    assert arms == [True, False, False, True] + [False] * 4
    assert not trials.units["T"].preferred() and not trials.units["T"].close(0.25)


def test_trial_recheck_keeps_good_advice_on_the_growing_schedule() -> None:
    """A large lead (120 steps against 1000) is never close: the arms are "trial"'s."""
    good = {"all": -120.0, "T": -1000.0}
    plain, recheck = RuleTrials(growth=5.0, step=0.25), RuleTrials(growth=5.0, step=0.25, margin=0.25)
    for trials in (plain, recheck):
        trials.unit("T")
        trials.plan()
    assert arms_over(recheck, good, 40) == arms_over(plain, good, 40)
    assert recheck.units["T"].trials == 3


def test_trial_recheck_is_a_retention_the_engines_judge_by_trials() -> None:
    from rdrkit.agents.knobs import TRIAL_MARGIN, TRIAL_MARGINS

    assert TRIAL_MARGINS == {"trial": 0.0, "trial-recheck": TRIAL_MARGIN} and TRIAL_MARGIN > 0
    assert reuse_probability(KINDS["pi"], Knobs(retention="trial-recheck"), 90, 0) == 1.0
    knobs = Knobs(retention="trial-recheck")
    trainer = Trainer(MC, "rdr", None, seed=3, kb=taught(), knobs=knobs, max_steps=300)
    assert trainer.trials is not None and trainer.trials.margin == TRIAL_MARGIN
    plain = Trainer(MC, "rdr", None, seed=3, kb=taught(), knobs=Knobs(retention="trial")).trials
    assert plain is not None and plain.margin == 0.0
