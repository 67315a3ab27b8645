"""The batch engine gives the reference loop's arrays, bit for bit, for every agent kind."""

from __future__ import annotations

import numpy as np
import pytest

from rdrkit.agents import ExperimentSpec, RunResults, run_batch, run_reference

MC = "rdrkit/MountainCar-v0"

CASES = [
    ("q", None),
    ("npe", "evaluative-realistic"),
    ("pe", "evaluative-optimistic"),
    ("npi", "informative-pessimistic"),
    ("pi", "informative-realistic"),
    ("pi-noppr", "informative-realistic"),
    ("state", "state:MC-QUARTER"),
]


def _reference(spec: ExperimentSpec, runs: list[int]) -> RunResults:
    return RunResults.concat([run_reference(spec, r) for r in runs])


@pytest.mark.parametrize(("agent", "user"), CASES)
def test_batch_equals_reference(agent: str, user: str | None) -> None:
    spec = ExperimentSpec("T", MC, agent, user, runs=3, episodes=3, seed=7, max_steps=250)
    batch = run_batch(spec, [0, 1, 2])
    reference = _reference(spec, [0, 1, 2])
    assert batch.same_as(reference)
    assert batch.steps.shape == (3, 3)
    if user is not None:
        assert batch.interactions.sum() > 0


def test_a_subset_of_runs_gives_the_same_rows() -> None:
    spec = ExperimentSpec("T", MC, "pi", "informative-realistic", episodes=2, seed=3, max_steps=200)
    whole = run_batch(spec, range(4))
    part = run_batch(spec, [2, 3])
    assert np.array_equal(whole.steps[2:], part.steps)
    assert np.array_equal(whole.interactions[2:], part.interactions)


def test_same_seed_same_arrays_and_other_seed_differs() -> None:
    spec = ExperimentSpec("T", MC, "npi", "informative-realistic", episodes=2, seed=11, max_steps=300)
    assert run_batch(spec, range(3)).same_as(run_batch(spec, range(3)))
    other = run_batch(spec.with_(seed=12), range(3))
    assert not np.array_equal(run_batch(spec, range(3)).interactions, other.interactions)


@pytest.mark.parametrize("user", ["rules:mc_full", "rules:mc_half", "rules:mc_middle"])
def test_rdr_agent_batch_equals_reference(paper_kbs: None, user: str) -> None:
    spec = ExperimentSpec("T", MC, "rdr", user, runs=4, episodes=3, seed=5, max_steps=300)
    batch = run_batch(spec, range(4))
    assert batch.same_as(_reference(spec, list(range(4))))
    assert 0 < batch.interactions.sum(axis=1).max() <= 3
