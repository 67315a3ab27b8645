"""RuleAdvice and RulePolicy: a .rdr file's advice in anyone's gymnasium loop."""

from __future__ import annotations

import warnings
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rdrkit
from rdrkit.errors import RdrValueError
from rdrkit.policy import NO_ADVICE, RulePolicy
from rdrkit.syntax import bundled_kb, parse
from rdrkit.wrappers import RuleAdvice

KBS = Path(__file__).resolve().parents[1] / "knowledge_bases" / "gym"
FIVE = {
    "CartPole-v1": "cartpole",
    "Acrobot-v1": "acrobot",
    "MountainCar-v0": "mountaincar",
    "FrozenLake-v1": "frozenlake",
    "Taxi-v3": "taxi",
}


@pytest.mark.parametrize("env_id", FIVE)
def test_rule_advice_passes_gymnasiums_env_checker(env_id):
    env = RuleAdvice(gymnasium.make(env_id), KBS / f"{FIVE[env_id]}.rdr")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # gymnasium warns about wrappers and unbounded boxes
        check_env(env, skip_render_check=True)
    obs, info = env.reset(seed=3)
    assert set(info) >= {"advice", "rule"}
    for _ in range(20):
        advice, line = env.policy.advise(obs)
        assert (info["advice"], info["rule"]) == (advice, line)
        assert advice is None or env.action_space.contains(advice)
        obs, _, terminated, truncated, info = env.step(
            env.action_space.sample() if advice is None else advice
        )
        if terminated or truncated:
            obs, info = env.reset()


def test_the_advice_and_the_rule_line_are_the_trees():
    env = RuleAdvice(gymnasium.make("CartPole-v1"), KBS / "cartpole.rdr")
    text = (KBS / "cartpole.rdr").read_text().splitlines()
    _, info = env.reset(seed=0)
    line = text[info["rule"] - 1]
    assert ("PUSH RIGHT" if info["advice"] == 1 else "PUSH LEFT") in line


def test_a_rule_policy_balances_cartpole_far_longer_than_chance():
    policy = RulePolicy(KBS / "cartpole.rdr")
    env = gymnasium.make("CartPole-v1")
    lengths = []
    for seed in range(5):
        obs, _ = env.reset(seed=seed)
        for t in range(500):  # noqa: B007  (t is the episode length after the loop)
            obs, _, terminated, truncated, _ = env.step(policy(obs))
            if terminated or truncated:
                break
        lengths.append(t + 1)
    assert np.mean(lengths) > 100  # a random policy averages about 22 steps


@pytest.mark.parametrize("env_id", ["CartPole-v1", "Taxi-v3"])
def test_batch_equals_one_at_a_time(env_id):
    policy = RulePolicy(KBS / f"{FIVE[env_id]}.rdr")
    space = gymnasium.make(env_id).observation_space
    space.seed(0)
    obs = np.array([space.sample() for _ in range(300)])
    one = [NO_ADVICE if (a := policy(o)) is None else a for o in obs]
    assert policy.batch(obs).tolist() == one
    assert any(a != NO_ADVICE for a in one)


def test_the_paper_knowledge_bases_work_with_their_builtin_schema():
    policy = RulePolicy(bundled_kb("mc_full"))  # its header declares velocity only
    assert policy(np.array([-0.5, 0.01])) == 2 and policy(np.array([-0.5, -0.01])) == 0


def test_a_tree_for_another_env_is_refused():
    with pytest.raises(RdrValueError, match=r"2 actions, the env's space is Discrete\(3\)"):
        RuleAdvice(gymnasium.make("MountainCar-v0"), KBS / "cartpole.rdr")
    two = parse(
        "@env Mine-v0\n@feature x number [0, 1]\n@feature y number [0, 1]\n"
        "@conclusion A -> 0\n@conclusion B -> 1\nIF TRUE : EXPLORE\n"
    )
    with pytest.raises(RdrValueError, match="2 features, the env observes"):
        RuleAdvice(gymnasium.make("CartPole-v1"), two)
    kb = parse("@env CartPole-v1\nIF TRUE : EXPLORE\n  IF pole-angle > 0 : GO RIGHT\n")
    with pytest.raises(RdrValueError, match="'GO RIGHT' is not one of CartPole-v1's"):
        RulePolicy(kb)


def test_rulepolicy_is_public():
    assert rdrkit.RulePolicy is RulePolicy


def test_rule_advice_reads_a_tuple_of_discrete_observations():
    # Blackjack observes (player-sum, dealer-card, usable-ace): one feature per component.
    kb = parse("@env Blackjack-v1\nIF TRUE: EXPLORE\n  IF player-sum < 17 AND NOT usable-ace: HIT\n")
    env = RuleAdvice(gymnasium.make("Blackjack-v1"), kb)
    seen = set()
    for seed in range(30):
        obs, info = env.reset(seed=seed)
        want = 1 if obs[0] < 17 and not obs[2] else None
        assert info["advice"] == want, (obs, info)
        seen.add(want)
    assert seen == {1, None}
    three = parse(
        "@env Mine-v0\n@feature x number [0, 1]\n@conclusion A -> 0\n@conclusion B -> 1\nIF TRUE : EXPLORE\n"
    )
    with pytest.raises(RdrValueError, match="1 feature"):
        RuleAdvice(gymnasium.make("Blackjack-v1"), three)
