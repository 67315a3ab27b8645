"""The batch engine gives the reference loop's arrays, bit for bit, for every agent kind."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.agents import ExperimentSpec, RunResults, run_reference
from rdrkit.agents.batch import run_batch, run_batches
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID as CAR
from tests.profiles import examples

CASES = [
    (MC, "q", None),
    (MC, "npe", "evaluative-realistic"),
    (MC, "pe", "evaluative-optimistic"),
    (MC, "npi", "informative-pessimistic"),
    (MC, "pi", "informative-realistic"),
    (MC, "pi-noppr", "informative-realistic"),
    (MC, "state", "state:MC-QUARTER"),
    (MC, "rdr", "rules:mc_full"),
    (MC, "rdr", "rules:mc_half"),
    (MC, "rdr", "rules:mc_middle"),
    (CAR, "q", None),
    (CAR, "state", "state:SC-AVOID"),
    (CAR, "rdr", "rules:sc_avoid"),
]


def _reference(spec: ExperimentSpec, runs: list[int]) -> RunResults:
    return RunResults.concat([run_reference(spec, r) for r in runs])


@pytest.mark.parametrize(("env", "agent", "user"), CASES)
def test_batch_equals_reference(env: str, agent: str, user: str | None) -> None:
    spec = ExperimentSpec("T", env, agent, user, runs=3, episodes=3, seed=7, max_steps=250)
    batch = run_batch(spec, [0, 1, 2])
    assert batch.same_as(_reference(spec, [0, 1, 2]))
    assert batch.steps.shape == (3, 3)
    if user is not None and env == MC:
        assert batch.interactions.sum() > 0


def test_experiments_sharing_a_batch_equal_each_alone() -> None:
    specs = [
        ExperimentSpec("A", MC, "q", episodes=3, max_steps=200),
        ExperimentSpec("B", MC, "pe", "evaluative-realistic", episodes=2, max_steps=300, seed=4),
        ExperimentSpec("C", MC, "rdr", "rules:mc_quarter", episodes=4, max_steps=150, ppr_schedule="linear"),
        ExperimentSpec("D", MC, "state", "state:MC-MIDDLE", episodes=3, alpha=0.5, epsilon=0.2),
    ]
    together = run_batches([(s, range(3)) for s in specs])
    for spec, result in zip(specs, together, strict=False):
        assert result.same_as(run_batch(spec, range(3)))
        assert result.steps.shape == (3, spec.episodes)


def test_a_subset_of_runs_gives_the_same_rows() -> None:
    spec = ExperimentSpec("T", MC, "pi", "informative-realistic", episodes=2, seed=3, max_steps=200)
    whole = run_batch(spec, range(4))
    part = run_batch(spec, [3, 2])
    assert np.array_equal(whole.steps[[3, 2]], part.steps)
    assert np.array_equal(whole.interactions[[3, 2]], part.interactions)


def test_same_seed_same_arrays_and_other_seed_differs() -> None:
    spec = ExperimentSpec("T", MC, "npi", "informative-realistic", episodes=2, seed=11, max_steps=300)
    first = run_batch(spec, range(3))
    assert first.same_as(run_batch(spec, range(3)))
    assert not np.array_equal(first.interactions, run_batch(spec.with_(seed=12), range(3)).interactions)


PAIRS = [(a, u) for _, a, u in CASES if _ == MC]


@settings(max_examples=examples(0.24))
@given(
    pair=st.sampled_from(PAIRS),
    seed=st.integers(0, 2**31),
    alpha=st.sampled_from([None, 0.1, 0.6]),
    gamma=st.sampled_from([None, 0.5, 0.99]),
    epsilon=st.sampled_from([None, 0.0, 0.3]),
    schedule=st.sampled_from(["multiplicative", "linear"]),
    decay=st.sampled_from([0.05, 0.3]),
    max_steps=st.integers(20, 200),
)
def test_batch_equals_reference_for_any_parameters(
    pair, seed, alpha, gamma, epsilon, schedule, decay, max_steps
) -> None:
    agent, user = pair
    spec = ExperimentSpec(
        "P",
        MC,
        agent,
        user,
        runs=2,
        episodes=3,
        seed=seed,
        alpha=alpha,
        gamma=gamma,
        epsilon=epsilon,
        ppr_schedule=schedule,
        ppr_decay=decay,
        max_steps=max_steps,
    )
    assert run_batch(spec, [0, 1]).same_as(_reference(spec, [0, 1]))


KNOB_CASES = [
    (MC, "pi", "informative-realistic", {"q_init": -10.0}),
    (
        MC,
        "npi",
        "informative-optimistic",
        {"goal_reward": 0.0, "epsilon_schedule": "decaying", "epsilon_decay": 0.3},
    ),
    (MC, "state", "state:MC-HALF", {"mc_start": "paper"}),
    (MC, "pi", "informative-realistic", {"retention": "floor", "reuse_floor": 0.9}),
    (MC, "pe", "evaluative-optimistic", {"retention": "floor", "reuse_floor": 0.9}),
    (MC, "pi", "informative-realistic", {"retention": "q-init"}),
    (MC, "rdr", "rules:mc_full", {"retention": "q-init", "retention_bonus": 0.5}),
    (MC, "pi", "informative-optimistic", {"retention": "per-visit", "ppr_decay": 0.2}),
    (MC, "pe", "evaluative-realistic", {"retention": "per-visit", "ppr_schedule": "linear"}),
    (MC, "rdr", "rules:mc_full", {"retention": "per-visit"}),
    (CAR, "rdr", "rules:sc_avoid", {"car_start_velocity": "random", "retention": "q-init"}),
]


@pytest.mark.parametrize(("env", "agent", "user", "knobs"), KNOB_CASES)
def test_batch_equals_reference_for_every_knob(env: str, agent: str, user: str, knobs: dict) -> None:
    spec = ExperimentSpec("K", env, agent, user, runs=2, episodes=3, seed=5, max_steps=200, **knobs)
    batch = run_batch(spec, [0, 1])
    assert batch.same_as(_reference(spec, [0, 1]))
    default = run_batch(
        ExperimentSpec("D", env, agent, user, runs=2, episodes=3, seed=5, max_steps=200), [0, 1]
    )
    assert not batch.same_as(default)  # the knob does something here


def test_knobs_sharing_a_batch_equal_each_alone() -> None:
    specs = [
        ExperimentSpec(f"S{i}", MC, a, u, episodes=2, max_steps=200, **k)
        for i, (_, a, u, k) in enumerate(KNOB_CASES)
        if _ == MC
    ]
    together = run_batches([(s, range(2)) for s in specs])
    for spec, result in zip(specs, together, strict=True):
        assert result.same_as(run_batch(spec, range(2)))


def test_goal_reward_counts_in_the_episode_reward() -> None:
    spec = ExperimentSpec("G", MC, "npi", "informative-optimistic", episodes=2, seed=1)
    paper = run_batch(spec.with_(goal_reward=0.0), [0])
    today = run_batch(spec, [0])
    assert np.array_equal(paper.steps, today.steps)
    assert np.array_equal(paper.reward, today.reward + (today.steps < 1000))


@pytest.mark.slow
@pytest.mark.parametrize(("env", "agent", "user", "knobs"), KNOB_CASES)
def test_batch_equals_reference_for_every_knob_longer(env: str, agent: str, user: str, knobs: dict) -> None:
    spec = ExperimentSpec("K", env, agent, user, runs=4, episodes=12, seed=9, **knobs)
    assert run_batch(spec, range(4)).same_as(_reference(spec, list(range(4))))
