"""An MCRDR advice model: a set of acceptable actions, among which the agent chooses by Q."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

from rdrkit.agents import Advice, Trainer
from rdrkit.agents.rdr_model import CONFLICT_NOTE, insert_rule
from rdrkit.agents.users import load_user_kb
from rdrkit.conditions import Compare, Feature, Number
from rdrkit.envs import register_envs
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.errors import RdrValueError
from rdrkit.kb import Case, Provenance
from rdrkit.multiple import classify_all
from rdrkit.policy import NO_ADVICE, RulePolicy
from rdrkit.syntax import bundled_kb, bundled_path
from rdrkit.wrappers import RuleAdvice

LEFT, NOTHING, RIGHT = 0, 1, 2
FAR_LEFT_FALLING = np.array([-1.15, -0.01])  # GO LEFT and GO RIGHT are both acceptable


@pytest.fixture(scope="module")
def kb():
    return bundled_kb("multiple/mc_multi")


def test_the_policy_gives_the_set_and_chooses_among_it_by_q(kb):
    policy = RulePolicy(kb)
    assert policy.actions(FAR_LEFT_FALLING) == (LEFT, RIGHT)
    assert policy(FAR_LEFT_FALLING) == LEFT  # without Q-values: the first, in file order
    assert policy(FAR_LEFT_FALLING, np.array([0.0, 5.0, 1.0])) == RIGHT  # DO NOTHING is not acceptable
    assert policy(FAR_LEFT_FALLING, np.array([2.0, 0.0, 1.0])) == LEFT
    assert policy(FAR_LEFT_FALLING, np.array([1.0, 0.0, 1.0])) == LEFT  # a tie: the first
    assert policy.advise(FAR_LEFT_FALLING, np.array([0.0, 0.0, 1.0])) == (RIGHT, 25)
    assert policy.actions(np.array([0.55, 0.01])) == ()  # stopped: no advice
    assert policy(np.array([0.55, 0.01])) is None
    rows = np.array([FAR_LEFT_FALLING, [0.55, 0.01], [-0.5, 0.0], [-1.0, 0.0]])
    assert policy.batch(rows).tolist() == [LEFT, NO_ADVICE, NOTHING, RIGHT]


def test_rule_advice_puts_every_acceptable_action_in_info(kb):
    register_envs()
    env = RuleAdvice(gymnasium.make(MC), bundled_path("multiple/mc_multi"))
    obs, info = env.reset(seed=0)
    assert info["actions"] == RulePolicy(kb).actions(obs)
    for _ in range(50):
        obs, _, terminated, truncated, info = env.step(info["advice"] if info["advice"] is not None else 1)
        assert info["advice"] == (info["actions"][0] if info["actions"] else None)
        if terminated or truncated:
            break


def test_the_trainer_chooses_the_acceptable_action_with_the_highest_q(kb):
    t = Trainer(MC, "rdr", None, seed=0, kb=kb)
    case = t.schema.case_from_observation(FAR_LEFT_FALLING)
    s = int(t.discretiser.index(FAR_LEFT_FALLING))
    t.q[s] = [0.0, 9.0, 1.0]
    assert t._retained_advice(case, s) == (None, RIGHT)
    assert t._advice_path == "TFF"  # the rule that gave GO RIGHT
    t.q[s] = [3.0, 9.0, 1.0]
    assert t._retained_advice(case, s) == (None, LEFT)
    stopped = t.schema.case_from_observation(np.array([0.55, 0.01]))
    assert t._retained_advice(stopped, 0) == (None, None)


def test_a_trainer_on_an_mcrdr_model_is_deterministic_and_follows_its_set(kb):
    def run() -> list[tuple]:
        t = Trainer(MC, "rdr", None, seed=3, kb=kb)
        records = [t.step() for _ in range(400)]
        for r in records:
            if r.chosen_by == "advice":
                assert r.action in RulePolicy(kb).actions(np.array([r.case["position"], r.case["velocity"]]))
        return [(r.state, r.action, r.chosen_by, r.reward) for r in records]

    first = run()
    assert first == run()
    assert sum(c == "advice" for _, _, c, _ in first) > 50


def test_an_advisors_rule_goes_under_the_root_of_an_mcrdr_model(kb):
    case = Case.of(position=-0.3, velocity=0.02)
    assert classify_all(kb, case).conclusions == ("GO RIGHT",)
    rule = Compare(Feature("position"), ">", Number(-0.4))
    new, path = insert_rule(kb, case, rule, "DO NOTHING", Provenance(by="test"))
    assert path == "TFFFF"  # the root's last child
    assert classify_all(new, case).conclusions == ("GO RIGHT", "DO NOTHING")
    # one that changes a cornerstone is taken all the same by a simulated user, and noted
    wide = Compare(Feature("position"), ">", Number(-2))
    noted, path = insert_rule(kb, case, wide, "DO NOTHING", Provenance(by="test"))
    assert noted.node_at(path).provenance.note == CONFLICT_NOTE
    with pytest.raises(Exception, match="cornerstone"):
        insert_rule(kb, case, wide, "DO NOTHING", Provenance(by="test"), on_conflict="raise")


def test_a_trainer_takes_an_advisors_rule_into_its_mcrdr_model(kb):
    class Once:
        kind = "rules"
        name = "once"

        def __init__(self) -> None:
            self.done = False

        def advise(self, opportunity):
            if self.done:
                return None
            self.done = True
            held = Compare(Feature("position"), "<", Number(10))
            return Advice(action=NOTHING, condition=held, conclusion="DO NOTHING")

    t = Trainer(MC, "rdr", Once(), seed=0, kb=kb)
    record = t.step()
    assert record.rule_path is not None and t.kb.node_at(record.rule_path).conclusion == "DO NOTHING"
    assert t.kb.header.multiple and record.rule_path.rstrip("F") == "T"  # a child of the root


def test_a_simulated_rule_user_refuses_an_mcrdr_knowledge_base():
    # The simulated users (and so the compiled kernel, which reads their trees) are single
    # classification: an MCRDR user is refused by name rather than read with the wrong meaning.
    with pytest.raises(RdrValueError, match=r"@kind multiple.*simulated user"):
        load_user_kb(str(bundled_path("multiple/mc_multi")))


def test_trial_retention_makes_a_unit_of_every_advising_rule_of_an_mcrdr_model(kb):
    from rdrkit.agents.knobs import Knobs

    t = Trainer(MC, "rdr", None, seed=0, kb=kb, knobs=Knobs(retention="trial"))
    assert t.trials is not None
    # the root (EXPLORE: no advice) and the stopping rule (no conclusion) are no units
    assert list(t.trials.units) == ["T", "TF", "TFF", "TFFF", "TFFFT"]
    for _ in range(200):
        t.step()  # follows and scores units by the rule that gave the chosen action


def test_the_batch_equals_one_at_a_time_on_an_mcrdr_tree(kb):
    policy = RulePolicy(kb)
    rng = np.random.default_rng(0)
    rows = np.column_stack([rng.uniform(-1.2, 0.6, 500), rng.choice([-0.02, -0.01, 0.0, 0.01, 0.02], 500)])
    assert policy.batch(rows).tolist() == [NO_ADVICE if (a := policy(r)) is None else a for r in rows]
