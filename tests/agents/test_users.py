"""The simulated users: accuracy, availability, memory, knowledge limits, rules given once."""

from __future__ import annotations

import numpy as np
import pytest

from rdrkit.agents import Advisor, Opportunity, RuleUser, SimulatedUser, make_user
from rdrkit.agents.optimal import optimal_action
from rdrkit.agents.users import UserProfile, user_profile
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID as CAR
from rdrkit.envs.schemas import SENSOR_NAMES
from rdrkit.errors import RdrValueError
from rdrkit.kb import Case
from rdrkit.syntax import bundled_kb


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
    sensors = dict.fromkeys(SENSOR_NAMES, False)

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


# -- the intended rule users, the handoffs, and the repeat option ------------------------------

GRID = [(p, v) for p in np.linspace(-1.2, 0.6, 37) for v in (-0.05, -0.001, 0.0, 0.001, 0.05)]
REGIONS = {
    "mc_half": lambda p: p < -0.53,
    "mc_quarter": lambda p: -0.86 < p < -0.53,
    "mc_middle": lambda p: -0.63 < p < -0.43,
}


@pytest.mark.parametrize("name", sorted(REGIONS))
def test_intended_users_push_with_the_motion_inside_their_region_only(name: str) -> None:
    from rdrkit.engine import classify

    kb = bundled_kb(name)
    for p, v in GRID:
        expected = ("GO RIGHT" if v >= 0 else "GO LEFT") if REGIONS[name](p) else None
        assert classify(kb, {"position": p, "velocity": v}).advice == expected, (p, v)


@pytest.mark.parametrize("name", sorted(REGIONS))
def test_typeset_users_advise_outside_their_region(name: str) -> None:
    from rdrkit.engine import classify

    kb = bundled_kb(f"typeset/{name}")
    outside = [(p, v) for p, v in GRID if not REGIONS[name](p) and v < 0]
    assert all(classify(kb, {"position": p, "velocity": v}).advice == "GO LEFT" for p, v in outside)
    assert make_user(f"rules:typeset/{name}", MC, persistent=True, rng=None).name.endswith("-TYPESET")


def teach(name: str, episodes: int = 8) -> tuple[int, object]:
    """Run an RDR agent with user ``name`` and return (interactions, its final tree)."""
    from rdrkit.agents import Trainer

    advisor = make_user(name, MC, persistent=True, rng=np.random.default_rng(0))
    trainer = Trainer(MC, "rdr", advisor, seed=3, max_steps=300)
    for _ in range(episodes):
        trainer.run_episode()
    return trainer.interactions, trainer.kb


@pytest.mark.parametrize(
    ("handoff", "count"), [("", 3), ("+scoped", 2)]
)  # the path handoff gives the paper's 3, region rule included
def test_handed_rules_never_advise_outside_the_users_region(handoff: str, count: int) -> None:
    from rdrkit.engine import classify

    interactions, kb = teach(f"rules:mc_half{handoff}")
    assert interactions == count
    for p, v in GRID:
        if not REGIONS["mc_half"](p):
            assert classify(kb, {"position": p, "velocity": v}).advice is None, (p, v)


def test_the_leaf_handoff_leaks_the_users_advice_outside_its_region() -> None:
    from rdrkit.engine import classify

    _, kb = teach("rules:mc_half+leaf")
    leaked = [
        p
        for p, v in GRID
        if not REGIONS["mc_half"](p) and classify(kb, {"position": p, "velocity": v}).advice
    ]
    assert leaked


def test_path_handoff_hands_the_region_rule_first_but_recommends_its_own_conclusion() -> None:
    u = make_user("rules:mc_half", MC, persistent=True, rng=None)
    first = u.advise(opp(-0.7, -0.01, intended=1))
    assert first is not None and first.action == 0  # GO LEFT: what its tree says here
    assert first.conclusion == "GO RIGHT" and first.condition == bundled_kb("mc_half").node_at("T").condition
    second = u.advise(opp(-0.7, -0.01, intended=1))
    assert second is not None and second.conclusion == "GO LEFT"
    assert u.advise(opp(-0.7, -0.01, intended=1)) is None  # nothing new to hand over here
    assert u.given == {"T", "TTF"}


def test_a_repeating_user_advises_a_state_again_and_options_are_checked() -> None:
    again = user("informative-optimistic+repeat", persistent=True)
    assert all(again.advise(opp(-0.5, 0.02, state=7)) is not None for _ in range(3))
    with pytest.raises(RdrValueError, match="did you mean 'repeat'"):
        user("informative-optimistic+repaet")
    with pytest.raises(RdrValueError, match="did you mean 'leaf'"):
        make_user("rules:mc_half+lef", MC, persistent=True, rng=None)


@pytest.mark.parametrize(
    ("agent", "name"),
    [
        ("rdr", "rules:mc_half+leaf"),
        ("rdr", "rules:mc_quarter+scoped"),
        ("rdr", "rules:typeset/mc_middle"),
        ("rdr", "rules:sc_avoid"),
        ("pi", "informative-realistic+repeat"),
        ("pe", "evaluative-realistic+repeat"),
    ],
)
def test_the_batch_engine_gives_the_reference_numbers_for_every_user_option(agent: str, name: str) -> None:
    from rdrkit.agents import ExperimentSpec, RunResults, run_batch, run_reference

    env = CAR if "sc_" in name else MC
    spec = ExperimentSpec("T", env, agent, name, runs=2, episodes=3, seed=5, max_steps=250)
    batch = run_batch(spec, [0, 1])
    assert batch.same_as(RunResults.concat([run_reference(spec, r) for r in (0, 1)]))
    assert batch.interactions.sum() > 0
