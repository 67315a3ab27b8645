"""The per-run Trainer: each agent kind's key behaviour, and the RDR agent's insertion."""

from __future__ import annotations

import numpy as np
import pytest

from rdrkit.agents import Advice, ExperimentSpec, Opportunity, Trainer, initial_kb
from rdrkit.agents.rdr_model import CONFLICT_NOTE
from rdrkit.agents.reference import make_trainer
from rdrkit.conditions import Compare, Feature, Number
from rdrkit.engine import classify
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.errors import CornerstoneConflictError, RdrValueError
from rdrkit.kb import Case
from rdrkit.syntax import bundled_kb


def trainer(agent: str, user: str | None, **kw) -> Trainer:
    return make_trainer(ExperimentSpec("T", MC, agent, user, **kw), 0)


def steps(t: Trainer, n: int):
    return [t.step() for _ in range(n)]


def test_non_persistent_agents_interact_at_the_users_availability() -> None:
    for agent, user, availability in (
        ("npi", "informative-realistic", 0.47316),
        ("npe", "evaluative-pessimistic", 0.1343),
    ):
        records = steps(trainer(agent, user, max_steps=500), 3000)
        share = sum(r.advice is not None for r in records) / len(records)
        assert share == pytest.approx(availability, abs=0.03)


def test_persistent_agents_interact_on_a_small_fraction_of_steps() -> None:
    t = trainer("pi", "informative-optimistic")
    records = steps(t, 5000)
    advised = [r.state for r in records if r.advice is not None]
    assert len(advised) == len(set(advised)) == t.interactions  # never the same state twice
    assert t.interactions < 0.1 * len(records)
    pe = trainer("pe", "evaluative-optimistic")
    pairs = [(r.state, r.action) for r in steps(pe, 5000) if r.advice is not None]
    assert len(pairs) == len(set(pairs))


def test_a_recommended_action_is_taken_on_the_step_it_is_given() -> None:
    for agent, user in (
        ("npi", "informative-pessimistic"),
        ("pi", "informative-realistic"),
        ("rdr", "rules:mc_half"),
    ):
        advised = [r for r in steps(trainer(agent, user), 2000) if r.advice is not None]
        assert advised and all(r.action == r.advice.action for r in advised)
        assert any(r.chosen_by == "user" for r in advised)


def test_persistent_informative_agent_reuses_advice_with_the_ppr_probability() -> None:
    t = trainer("pi", "informative-optimistic")
    records = steps(t, 3000)  # all in the first episodes: p is 0.8 * 0.95**e
    retained = [r for r in records if r.advice is None and r.chosen_by == "advice"]
    assert retained
    assert all(t.retained_action[r.state] == r.action for r in retained)
    no_ppr = trainer("pi-noppr", "informative-realistic")
    reused = 0
    for _ in range(3000):
        before = no_ppr.retained_action.copy()
        r = no_ppr.step()
        if r.advice is None and before[r.state] >= 0:
            assert (r.chosen_by, r.action) == ("advice", before[r.state])  # always, without PPR
            reused += 1
    assert reused > 100


def test_persistent_evaluative_agent_replays_its_stored_evaluations() -> None:
    t = trainer("pe", "evaluative-optimistic")
    records = steps(t, 4000)
    replayed = [r for r in records if r.advice is None and r.supplementary != 0.0]
    assert replayed
    assert all(r.supplementary == t.retained_evaluation[r.state, r.action] for r in replayed)
    npe = trainer("npe", "evaluative-realistic")
    assert all((r.supplementary != 0.0) == (r.advice is not None) for r in steps(npe, 2000))


def test_rdr_agent_grows_its_tree_by_the_papers_insertion() -> None:
    t = trainer("rdr", "rules:mc_full")
    assert [n.conclusion for _, n in t.kb.nodes()] == ["EXPLORE"]
    records = steps(t, 3000)
    added = [r for r in records if r.rule_path is not None]
    assert 1 <= len(added) == t.interactions <= 2
    for r in added:
        node = t.kb.node_at(r.rule_path)
        assert node.cornerstone == r.case  # the case it was added for
        assert node.provenance.by == "sim:MC-FULL" and (node.provenance.episode, node.provenance.step) == (
            r.episode,
            r.step,
        )
        assert classify(t.kb, r.case).classification_path == r.rule_path
    if len(added) == 2:  # both rules handed over: the agent now advises as its user does
        user = bundled_kb("mc_full")
        rng = np.random.default_rng(0)
        for _ in range(200):
            case = Case.of(position=float(rng.uniform(-1.2, 0.6)), velocity=float(rng.uniform(-0.07, 0.07)))
            assert classify(t.kb, case).conclusion == classify(user, case).conclusion


def test_rdr_agent_takes_its_models_advice_with_the_ppr_probability() -> None:
    t = trainer("rdr", "rules:mc_full")
    records = steps(t, 3000)
    by_model = [r for r in records if r.chosen_by == "advice"]
    assert by_model
    assert all(t.schema.conclusion_of(r.action) == classify(t.kb, r.case).conclusion for r in by_model)


class _Scripted:
    """An advisor that hands over one fixed rule on the first step (like a person at the TUI)."""

    kind = "rules"
    name = "user:test"

    def __init__(self, condition, conclusion: str) -> None:
        self.rule = (condition, conclusion)
        self.seen: list[Opportunity] = []

    def advise(self, opportunity: Opportunity) -> Advice | None:
        self.seen.append(opportunity)
        if len(self.seen) > 1:
            return None
        return Advice(action=0, condition=self.rule[0], conclusion=self.rule[1])


def _kb_with_a_cornerstone():
    first = Compare(Feature("position"), "<", Number(0.6))
    kb = initial_kb(MC)
    from rdrkit.engine import add_rule

    return add_rule(kb, Case.of(position=-0.5, velocity=0.0), first, "GO RIGHT").kb


def test_a_rule_that_also_holds_on_the_cornerstone_is_accepted_with_a_note() -> None:
    broad = Compare(Feature("position"), "<", Number(0.5))  # holds on the cornerstone (-0.5, 0) as well
    t = Trainer(MC, "rdr", _Scripted(broad, "GO LEFT"), kb=_kb_with_a_cornerstone())
    record = t.step()
    assert record.rule_path == "TT" and record.action == 0
    assert t.kb.node_at("TT").provenance.note == CONFLICT_NOTE
    assert t.advisor.seen[0].classification.conclusion == "GO RIGHT"
    strict = Trainer(MC, "rdr", _Scripted(broad, "GO LEFT"), kb=_kb_with_a_cornerstone(), on_conflict="raise")
    with pytest.raises(CornerstoneConflictError):
        strict.step()


def test_episodes_and_counters() -> None:
    t = trainer("q", None, max_steps=50)
    assert t.run_episode() == (50, -50.0)
    t.run_episode()
    assert t.episode == 2 and t.episode_steps == [50, 50] and t.interactions == 0


def test_advisor_kind_must_suit_the_agent() -> None:
    ev = make_trainer(ExperimentSpec("T", MC, "npe", "evaluative-optimistic"), 0).advisor
    with pytest.raises(RdrValueError, match="needs a informative advisor"):
        Trainer(MC, "pi", ev)
    with pytest.raises(RdrValueError, match="takes no advisor"):
        Trainer(MC, "q", ev)
