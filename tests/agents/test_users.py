"""The simulated users: accuracy, availability, memory, knowledge limits, rules given once."""

from __future__ import annotations

import numpy as np
import pytest

from rdrkit.agents import Advisor, Opportunity, RuleUser, SimulatedUser, make_user
from rdrkit.agents.optimal import optimal_action
from rdrkit.agents.users import UserProfile, user_profile
from rdrkit.errors import RdrValueError
from rdrkit.kb import Case
from rdrkit.syntax import bundled_kb

MC = "rdrkit/MountainCar-v0"
CAR = "rdrkit/SelfDrivingCar-v0"


def opp(position: float, velocity: float, intended: int = 1, state: int = 0) -> Opportunity:
    return Opportunity(
        MC, Case.of(position=position, velocity=velocity), state, intended, "X", "greedy", None, 0, 0
    )


def user(name: str, persistent: bool = False, seed: int = 0) -> SimulatedUser:
    made = make_user(name, MC, persistent=persistent, rng=np.random.default_rng(seed))
    assert isinstance(made, SimulatedUser)
    return made


def test_optimal_mountain_car_action_pushes_in_the_direction_of_motion() -> None:
    assert optimal_action(MC, Case.of(position=-0.5, velocity=0.01)) == 2
    assert optimal_action(MC, Case.of(position=-0.5, velocity=-0.01)) == 0
    assert optimal_action(MC, Case.of(position=-0.5, velocity=0.0)) == 0


def test_optimistic_informative_user_always_recommends_the_optimal_action() -> None:
    u = user("informative-optimistic")
    rng = np.random.default_rng(3)
    for _ in range(200):
        p, v = rng.uniform(-1.2, 0.6), rng.uniform(-0.07, 0.07)
        advice = u.advise(opp(p, v))
        assert advice is not None and advice.action == (2 if v > 0 else 0)


def test_evaluative_user_rewards_the_optimal_action_and_punishes_others() -> None:
    u = user("evaluative-optimistic")
    assert u.advise(opp(-0.5, 0.02, intended=2)).evaluation == 1.0
    assert u.advise(opp(-0.5, 0.02, intended=0)).evaluation == -1.0
    assert u.advise(opp(-0.5, 0.02, intended=1)).evaluation == -1.0


@pytest.mark.parametrize("name", ["informative-realistic", "evaluative-realistic", "informative-pessimistic"])
def test_realistic_and_pessimistic_users_match_the_paper_table(name: str) -> None:
    u = user(name, seed=5)
    profile = user_profile(name, MC)
    answers = [u.advise(opp(-0.5, 0.02, intended=2)) for _ in range(20000)]
    given = [a for a in answers if a is not None]
    assert len(given) / len(answers) == pytest.approx(profile.availability, abs=0.015)
    right = [a for a in given if (a.action == 2 if profile.kind == "informative" else a.evaluation == 1.0)]
    assert len(right) / len(given) == pytest.approx(profile.accuracy, abs=0.025)


def test_wrong_advice_is_a_non_optimal_action() -> None:
    wrong = SimulatedUser(
        UserProfile("W", "informative", 0.0, 1.0), MC, persistent=False, rng=np.random.default_rng(0)
    )
    actions = {wrong.advise(opp(-0.5, 0.02)).action for _ in range(200)}
    assert actions == {0, 1}


def test_a_persistent_agents_user_advises_a_state_once_and_a_state_action_once() -> None:
    informative = user("informative-optimistic", persistent=True)
    assert informative.advise(opp(-0.5, 0.02, state=7)) is not None
    assert informative.advise(opp(-0.5, 0.02, state=7, intended=0)) is None
    assert informative.advise(opp(-0.5, 0.02, state=8)) is not None
    evaluative = user("evaluative-optimistic", persistent=True)
    assert evaluative.advise(opp(-0.5, 0.02, state=7, intended=0)) is not None
    assert evaluative.advise(opp(-0.5, 0.02, state=7, intended=0)) is None
    assert evaluative.advise(opp(-0.5, 0.02, state=7, intended=2)) is not None
    again = user("informative-optimistic", persistent=False)
    assert all(again.advise(opp(-0.5, 0.02, state=7)) is not None for _ in range(3))


@pytest.mark.parametrize(
    ("name", "inside", "outside"),
    [("state:MC-HALF", -0.6, -0.5), ("state:MC-QUARTER", -0.7, -0.9), ("state:MC-MIDDLE", -0.5, -0.7)],
)
def test_knowledge_limits(name: str, inside: float, outside: float) -> None:
    u = user(name)
    assert u.profile.accuracy == u.profile.availability == 1.0
    assert u.advise(opp(inside, 0.01)) is not None
    assert u.advise(opp(outside, 0.01)) is None


def test_car_avoid_user_turns_away_from_an_obstacle_on_one_side_only() -> None:
    u = make_user("state:SC-AVOID", CAR, persistent=False, rng=np.random.default_rng(0))
    sensors = dict.fromkeys(
        (
            "front",
            "front-close",
            "left-front",
            "left-front-close",
            "right-front",
            "right-front-close",
            "left",
            "right",
        ),
        False,
    )

    def ask(**on: bool):
        case = Case.of({**sensors, **on, "velocity": 2.0})
        return u.advise(Opportunity(CAR, case, 0, 4, "DO NOTHING", "greedy", None, 0, 0))

    assert ask(right=True).action == 2  # TURN LEFT
    assert ask(**{"left-front-close": True}).action == 3  # TURN RIGHT
    assert ask(right=True, left=True) is None
    assert ask(front=True) is None


def test_rule_user_answers_only_in_disagreement_and_gives_each_rule_once() -> None:
    u = make_user("rules:mc_full", MC, persistent=True, rng=np.random.default_rng(0))
    assert isinstance(u, RuleUser) and u.name == "sim:MC-FULL"
    assert u.advise(opp(-0.5, 0.02, intended=2)) is None  # agrees: GO RIGHT
    advice = u.advise(opp(-0.5, 0.02, intended=0))
    assert advice is not None and advice.action == 2 and advice.conclusion == "GO RIGHT"
    assert advice.condition == bundled_kb("mc_full").node_at("T").condition
    assert u.advise(opp(-0.4, 0.03, intended=0)) is None  # that rule was handed over already
    left = u.advise(opp(-0.5, -0.02, intended=2))
    assert left is not None and left.action == 0 and left.conclusion == "GO LEFT"
    assert u.advise(opp(-0.5, -0.02, intended=2)) is None
    assert u.given == {"T", "TF"}


def test_users_are_advisors_and_unknown_names_are_errors() -> None:
    assert isinstance(user("informative-realistic"), Advisor)
    assert isinstance(make_user("rules:mc_half", MC, persistent=True, rng=np.random.default_rng(0)), Advisor)
    with pytest.raises(RdrValueError, match="did you mean 'informative-realistic'"):
        user("informative-realistik")
    with pytest.raises(RdrValueError, match="is for rdrkit/SelfDrivingCar-v0"):
        user("state:SC-AVOID")
