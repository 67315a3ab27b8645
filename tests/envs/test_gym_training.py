"""The tabular agents and the rule-based users on gymnasium's own envs, from the schema alone."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdrkit.agents import ExperimentSpec, Trainer, run_batches, run_reference
from rdrkit.agents.users import RuleUser, load_user_kb
from rdrkit.experiments.config import ConfigError, parse_config

KBS = Path(__file__).resolve().parents[2] / "knowledge_bases" / "gym"


@pytest.mark.parametrize("env_id", ["FrozenLake-v1", "Taxi-v3"])
def test_the_same_seed_gives_the_same_episodes(env_id):
    def episodes(seed: int) -> tuple[list[int], list[float]]:
        trainer = Trainer(env_id, agent="q", seed=seed)
        for _ in range(2):
            trainer.run_episode()
        return trainer.episode_steps, trainer.episode_rewards

    assert episodes(1) == episodes(1)
    assert episodes(1) != episodes(2)


def test_a_rule_user_hands_its_rules_to_the_rdr_agent():
    kb = load_user_kb(str(KBS / "frozenlake.rdr"))
    trainer = Trainer("FrozenLake-v1", "rdr", RuleUser(kb, "FrozenLake-v1", "FL"), seed=0)
    for _ in range(20):
        trainer.run_episode()
    added = [n for p, n in trainer.kb.nodes() if p]
    assert added and {n.provenance.by for n in added} == {"sim:FL"}
    assert trainer.interactions == len(added)  # each rule is handed over once
    assert sum(trainer.episode_rewards) > 0  # it reached the goal at least once


def test_run_batches_runs_generic_envs_on_the_reference_trainer():
    spec = ExperimentSpec("UQL", "FrozenLake-v1", "q", runs=2, episodes=3)
    (batched,) = run_batches([(spec, [0, 1])])
    assert batched.same_as(run_reference(spec, 0).concat([run_reference(spec, 0), run_reference(spec, 1)]))
    assert spec.resolved().max_steps == 100  # FrozenLake's own cap


def test_configs_take_generic_env_ids():
    text = '[defaults]\nenv = "CartPole-v1"\n[experiments.UQL]\nagent = "q"\n'
    assert parse_config(text).specs[0].env == "CartPole-v1"
    with pytest.raises(ConfigError, match="did you mean 'CartPole-v1'"):
        parse_config(text.replace("CartPole-v1", "CartPol-v1"))


@pytest.mark.parametrize("config", sorted((KBS.parents[1] / "experiments" / "gym").glob("*.toml")))
def test_the_bundled_gym_configs_parse(config):
    from rdrkit.experiments.config import load_config

    specs = load_config(config).specs
    assert [s.agent for s in specs] == ["q", "rdr"]
