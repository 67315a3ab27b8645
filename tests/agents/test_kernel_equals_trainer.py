"""The compiled kernel gives the reference ``Trainer``'s arrays, bit for bit.

For every agent kind, every knob, every kind of simulated user and every retention strategy
(each read from its one table, so a new entry there without a case here fails
``test_the_cases_cover_every_table``), on the same seeds: ``run_batches`` (the kernel)
against ``run_reference`` (one ``Trainer`` per run).
"""

from __future__ import annotations

from dataclasses import fields

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.agents import ExperimentSpec, RunResults, run_batch, run_batches, run_reference
from rdrkit.agents.kinds import KINDS, user_kind
from rdrkit.agents.knobs import Knobs
from rdrkit.agents.spec import RETENTIONS
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID as CAR
from tests.profiles import examples

#: (env, agent, user, knobs): every kind, user kind, handoff, knob and retention at least once.
CASES = [
    (MC, "q", None, {}),
    (MC, "q", None, {"q_init": -2.0, "epsilon_schedule": "decaying", "epsilon_decay": 0.3}),
    (MC, "npe", "evaluative-optimistic", {"goal_reward": 0.0}),
    (MC, "npe", "evaluative-pessimistic", {}),
    (MC, "pe", "evaluative-optimistic", {}),
    (MC, "pe", "evaluative-realistic+repeat", {"retention": "per-visit", "ppr_schedule": "linear"}),
    (MC, "pe", "evaluative-optimistic", {"retention": "floor", "reuse_floor": 0.9}),
    (MC, "npi", "informative-pessimistic", {"mc_start": "paper"}),
    (MC, "pi", "informative-realistic", {"retention": "q-init", "retention_bonus": 0.5}),
    (MC, "pi", "informative-realistic+repeat", {"ppr_initial": 0.5, "ppr_decay": 0.2}),
    (MC, "pi", "informative-optimistic", {"retention": "per-visit", "ppr_decay": 0.2}),
    (MC, "pi-noppr", "informative-realistic", {}),
    (MC, "state", "state:MC-QUARTER", {"retention": "floor", "reuse_floor": 0.95}),
    (MC, "state", "state:MC-HALF", {"mc_start": "paper"}),
    (MC, "rdr", "rules:mc_full", {}),
    (MC, "rdr", "rules:mc_half", {"retention": "q-init"}),
    (MC, "rdr", "rules:mc_middle", {"retention": "per-visit"}),
    (MC, "rdr", "rules:mc_quarter+leaf", {}),
    (MC, "rdr", "rules:mc_half+scoped", {"retention": "floor", "reuse_floor": 0.95}),
    (CAR, "q", None, {}),
    (CAR, "state", "state:SC-AVOID", {"car_start_velocity": "random"}),
    (CAR, "rdr", "rules:sc_avoid", {"retention": "q-init"}),
    (CAR, "rdr", "rules:sc_avoid", {"car_start_velocity": "random", "retention": "per-visit"}),
    (MC, "rdr", "rules:mc_full", {"retention": "always"}),
    (MC, "pi", "informative-pessimistic", {"retention": "trial"}),
    (MC, "pe", "evaluative-realistic", {"retention": "trial"}),
    (MC, "state", "state:MC-HALF", {"retention": "trial"}),
    (MC, "rdr", "rules:mc_full", {"retention": "trial"}),
    (MC, "rdr", "rules:mc_middle", {"retention": "trial"}),
    (CAR, "rdr", "rules:sc_avoid", {"retention": "trial"}),
    (MC, "pi", "informative-pessimistic", {"retention": "trial-recheck"}),
    (MC, "state", "state:MC-HALF", {"retention": "trial-recheck"}),
    (MC, "rdr", "rules:mc_full", {"retention": "trial-recheck"}),
    (CAR, "rdr", "rules:sc_avoid", {"retention": "trial-recheck"}),
    # issue 22's readings
    (MC, "pi", "informative-realistic", {"goal_position": "paper", "bins": "offset"}),
    (MC, "npi", "informative-realistic", {"zero_velocity": "right", "wrong_advice": "opposite"}),
    (MC, "pe", "evaluative-realistic", {"unavailable": "lost"}),
    (MC, "pi", "informative-pessimistic", {"unavailable": "lost", "wrong_advice": "opposite"}),
    (MC, "pi", "informative-pessimistic+accumulate", {}),
    (MC, "pe", "evaluative-realistic+accumulate", {}),
    (MC, "pe", "evaluative-realistic", {"ppr_clock": "step"}),
    (MC, "pi", "informative-realistic", {"ppr_clock": "step", "advice_branch": "explore"}),
    (MC, "rdr", "rules:mc_half", {"advice_branch": "explore", "bins": "offset"}),
    (MC, "state", "state:MC-FULL", {"zero_velocity": "right", "goal_position": "paper"}),
    # the car restarts after a collision and the episode goes on (its starts from a pool)
    (CAR, "q", None, {"car_collision": "resets"}),
    (CAR, "state", "state:SC-AVOID", {"car_collision": "resets", "car_start_velocity": "random"}),
    (CAR, "rdr", "rules:sc_avoid", {"car_collision": "resets", "retention": "trial"}),
]


def _reference(spec: ExperimentSpec, runs: list[int]) -> RunResults:
    return RunResults.concat([run_reference(spec, r) for r in runs])


def _spec(env: str, agent: str, user: str | None, knobs: dict, **more: object) -> ExperimentSpec:
    base = {"runs": 3, "episodes": 3, "seed": 7, "max_steps": 250}
    return ExperimentSpec("K", env, agent, user, **{**base, **more, **knobs})  # type: ignore[arg-type]  # the fields are checked by ExperimentSpec itself


@pytest.mark.parametrize(("env", "agent", "user", "knobs"), CASES)
def test_kernel_equals_trainer(env: str, agent: str, user: str | None, knobs: dict) -> None:
    spec = _spec(env, agent, user, knobs)
    got = run_batch(spec, [0, 1, 2])
    assert got.same_as(_reference(spec, [0, 1, 2]))
    assert got.steps.shape == (3, 3)
    if user is not None and env == MC:
        assert got.interactions.sum() > 0  # the user took part


def test_the_cases_cover_every_table() -> None:
    """Every agent kind, retention, knob field and kind of user has a case above."""
    assert {agent for _, agent, _, _ in CASES} == set(KINDS)
    assert {k.get("retention", Knobs().retention) for *_, k in CASES} == set(RETENTIONS)
    assert {name for *_, k in CASES for name in k} | {"reuse_floor"} >= {f.name for f in fields(Knobs)}
    assert {user_kind(u) for _, _, u, _ in CASES if u} == {"evaluative", "informative", "rules"}
    assert {u.split("+")[-1] for _, _, u, _ in CASES if u and "+" in u} == {
        "repeat",
        "accumulate",
        "leaf",
        "scoped",
    }


def test_experiments_sharing_a_batch_equal_each_alone_and_refill_their_draws() -> None:
    specs = [_spec(env, a, u, k, episodes=3, max_steps=None) for env, a, u, k in CASES if env == MC]
    jobs = [(s, [4, 1]) for s in specs]  # > 1024 steps per run: the random blocks are refilled
    shared = list(zip(jobs, run_batches(jobs), strict=True))
    for (spec, runs), got in shared:
        assert got.same_as(run_batch(spec, runs))
    # and against the reference, for a few of them (the reference is slow)
    for (spec, runs), got in shared[::5]:
        assert got.same_as(_reference(spec, list(runs)))


@pytest.mark.parametrize("retention", ["trial", "trial-recheck"])
@pytest.mark.parametrize("user", ["rules:mc_mixed", "rules:mc_reversed"])
def test_kernel_equals_trainer_where_trial_drops_rules(user: str, retention: str) -> None:
    """Over enough episodes for trials, drops and re-trials (a wrong rule is dropped)."""
    from rdrkit.agents.reference import make_trainer

    spec = _spec(MC, "rdr", user, {"retention": retention}, episodes=12, max_steps=300)
    assert run_batch(spec, [0, 1]).same_as(_reference(spec, [0, 1]))
    trainer = make_trainer(spec, 0)
    for _ in range(12):
        trainer.run_episode()
    assert trainer.trials is not None
    units = trainer.trials.units.values()
    assert len(units) == 2 and any(not r.follows for r in units)
    assert all(r.on_episodes and r.off_episodes for r in units)  # both arms of both rules tried


@pytest.mark.parametrize("user", ["rules:mc_full", "state:MC-HALF"])
def test_kernel_equals_trainer_where_trial_recheck_re_tries(user: str) -> None:
    """Where "trial-recheck" re-tries a unit "trial" would leave settled, the runs differ
    from "trial"'s, and the two engines still agree bit for bit."""
    agent = "rdr" if user.startswith("rules:") else "state"
    recheck = _spec(MC, agent, user, {"retention": "trial-recheck"}, episodes=12, max_steps=300, seed=9)
    plain = _spec(MC, agent, user, {"retention": "trial"}, episodes=12, max_steps=300, seed=9)
    got = run_batch(recheck, [0, 1, 2])
    assert not got.same_as(run_batch(plain, [0, 1, 2]))
    assert got.same_as(_reference(recheck, [0, 1, 2]))


PAIRS = [(a, u) for env, a, u, _ in CASES if env == MC]


@settings(max_examples=examples(0.24))
@given(
    pair=st.sampled_from(PAIRS),
    seed=st.integers(0, 2**31),
    alpha=st.sampled_from([None, 0.1, 0.6]),
    gamma=st.sampled_from([None, 0.5, 0.99]),
    epsilon=st.sampled_from([None, 0.0, 0.3]),
    retention=st.sampled_from(RETENTIONS),
    decay=st.sampled_from([0.05, 0.3]),
    max_steps=st.integers(20, 200),
)
def test_kernel_equals_trainer_for_any_parameters(
    pair, seed, alpha, gamma, epsilon, retention, decay, max_steps
) -> None:
    agent, user = pair
    knobs = {"alpha": alpha, "gamma": gamma, "epsilon": epsilon, "retention": retention}
    spec = _spec(MC, agent, user, {**knobs, "ppr_decay": decay}, runs=2, seed=seed, max_steps=max_steps)
    assert run_batch(spec, [0, 1]).same_as(_reference(spec, [0, 1]))


def test_every_knob_changes_something_somewhere() -> None:
    """The knob cases are not vacuous: each differs from the same spec with default knobs."""
    for env, agent, user, knobs in CASES:
        if knobs:
            longer = {"runs": 4, "episodes": 6, "max_steps": None}
            spec, default = _spec(env, agent, user, knobs, **longer), _spec(env, agent, user, {}, **longer)
            assert not run_batch(spec, range(4)).same_as(run_batch(default, range(4))), (agent, user, knobs)


def test_a_subset_of_runs_gives_the_same_rows_and_seeds_matter() -> None:
    spec = _spec(MC, "pi", "informative-realistic", {}, episodes=2, seed=3, max_steps=200)
    whole = run_batch(spec, range(4))
    part = run_batch(spec, [3, 2])
    assert np.array_equal(whole.steps[[3, 2]], part.steps)
    assert np.array_equal(whole.interactions[[3, 2]], part.interactions)
    assert not np.array_equal(whole.interactions, run_batch(spec.with_(seed=4), range(4)).interactions)


def test_goal_reward_counts_in_the_episode_reward() -> None:
    spec = ExperimentSpec("G", MC, "npi", "informative-optimistic", episodes=2, seed=1)
    paper = run_batch(spec.with_(goal_reward=0.0), [0])
    today = run_batch(spec, [0])
    assert np.array_equal(paper.steps, today.steps)
    assert np.array_equal(paper.reward, today.reward + (today.steps < 1000))


@pytest.mark.parametrize("user_agent", [("q", None), ("state", "state:SC-AVOID")])
@pytest.mark.parametrize("ahead", [0, 3])
def test_a_car_that_restarts_refills_its_pool_of_starts_and_stays_equal(
    monkeypatch, ahead: int, user_agent: tuple
) -> None:
    """The kernel returns to Python for more starts when a run's pool runs low (here after
    every few collisions); the numbers are the Trainer's and those of the default pool."""
    from rdrkit.agents import fast, kernel_starts

    spec = _spec(CAR, user_agent[0], user_agent[1], {"car_collision": "resets"}, runs=2, max_steps=1000)
    spec = spec.with_(episodes=4)
    whole = run_batch(spec, [0, 1])
    built: list[kernel_starts.CarStarts] = []
    real = fast.world_record

    def spy(*args: object) -> object:
        world, pool = real(*args)  # type: ignore[arg-type]  # world_record's own arguments
        built.append(pool)
        return world, pool

    monkeypatch.setattr(kernel_starts, "RESTARTS_AHEAD", ahead)
    monkeypatch.setattr(fast, "world_record", spy)
    got = run_batch(spec, [0, 1])
    assert built[0].size == spec.episodes + max(ahead, 2) and built[0].refills >= 4
    assert got.same_as(whole) and got.same_as(_reference(spec, [0, 1]))


def test_a_car_that_resets_keeps_its_episode_going_after_a_collision() -> None:
    """With "resets" a collision costs -100 and puts the car at a new start (1 m/s), and the
    episode runs on to its step cap; "ends" stops the episode there."""
    from rdrkit.agents.reference import make_trainer

    spec = _spec(CAR, "q", None, {"car_collision": "resets"}, runs=1, episodes=2, max_steps=500)
    trainer = make_trainer(spec, 0)
    records = [trainer.step() for _ in range(500)]
    crashes = [k for k, r in enumerate(records) if r.reward == -100.0]
    assert len(crashes) >= 2 and trainer.episode_steps == [500]
    assert all(not records[k].terminated and records[k].episode == 0 for k in crashes)
    assert all(records[k + 1].case["velocity"] == 1.0 for k in crashes if k + 1 < 500)
    got = run_batch(spec, [0])
    ends = run_batch(spec.with_(car_collision="ends"), [0])
    assert got.steps.tolist() == [[500, 500]] and ends.steps[0, 0] == crashes[0] + 1
    assert got.reward[0, 0] == sum(r.reward for r in records)


@pytest.mark.slow
def test_a_car_that_resets_for_long_uses_its_default_pool_up_and_stays_equal(monkeypatch) -> None:
    """A run long enough to crash more often than its first pool holds (the default size:
    this one crashes ~1,040 times in 40 episodes of 3000 steps)."""
    from rdrkit.agents import fast, kernel_starts

    pools: list = []
    real = fast.world_record
    monkeypatch.setattr(fast, "world_record", lambda *a: pools.append(real(*a)) or pools[-1])
    spec = _spec(CAR, "q", None, {"car_collision": "resets"}, runs=1, episodes=40, seed=9, max_steps=None)
    got = run_batch(spec, [0])
    world, pool = pools[0]
    assert pool.size == 40 + kernel_starts.RESTARTS_AHEAD and pool.refills >= 1
    assert world.taken[0] > pool.size and got.steps.min() == 3000
    assert got.same_as(_reference(spec, [0]))


@pytest.mark.slow
@pytest.mark.parametrize(("env", "agent", "user", "knobs"), CASES)
def test_kernel_equals_trainer_longer(env: str, agent: str, user: str | None, knobs: dict) -> None:
    spec = _spec(env, agent, user, knobs, runs=4, episodes=12, seed=9, max_steps=None)
    assert run_batch(spec, range(4)).same_as(_reference(spec, list(range(4))))


_STRIPES = """@env rdrkit/MountainCar-v0
@feature position number [-1.2, 0.6]
@feature velocity number [-0.07, 0.07]
@conclusion GO LEFT -> 0
@conclusion DO NOTHING -> 1
@conclusion GO RIGHT -> 2
@conclusion EXPLORE
@no-advice EXPLORE
IF 1==1 : EXPLORE
  IF position < -0.55: GO RIGHT
    NO TRUE NODE
    IF position < -0.45: GO LEFT
      NO TRUE NODE
      IF velocity > 0.001: GO RIGHT
  NO FALSE NODE
"""


def test_a_batch_may_hold_more_distinct_conditions_than_one_users_limit(tmp_path) -> None:
    from rdrkit.agents.user_table import user_table
    from rdrkit.agents.vectorised import MAX_CONDITIONS

    (tmp_path / "stripes.rdr").write_text(_STRIPES)
    users = [f"rules:mc_{k}" for k in ("full", "half", "quarter", "middle")] + ["rules:mc_half+scoped"]
    users.append(f"rules:{tmp_path / 'stripes.rdr'}")
    table = user_table(users, MC, persistent=np.ones(len(users), dtype=bool))
    assert len({c for own in table.conditions for c in own.conditions}) > MAX_CONDITIONS  # once refused
    specs = [ExperimentSpec(f"R{i}", MC, "rdr", u, episodes=2, max_steps=300) for i, u in enumerate(users)]
    jobs = [(s, [0, 1]) for s in specs]
    for (spec, runs), got in zip(jobs, run_batches(jobs), strict=True):
        assert got.same_as(_reference(spec, list(runs)))
        assert got.interactions.sum() > 0  # every user handed rules over


def test_generic_envs_run_through_the_trainer() -> None:
    spec = ExperimentSpec("UQL", "FrozenLake-v1", "q", runs=2, episodes=3)
    assert run_batch(spec, [1, 0]).same_as(_reference(spec, [1, 0]))


def test_every_compiled_function_caches_its_compilation() -> None:
    """So only the first process compiles (numba's ``cache=True``, beside the modules)."""
    from numba.core.caching import NullCache
    from numba.core.registry import CPUDispatcher

    from rdrkit.agents import kernel, kernel_users
    from rdrkit.classifier import programs_kernel
    from rdrkit.envs import compiled

    dispatchers = [
        f for m in (kernel, kernel_users, programs_kernel, compiled) for f in vars(m).values()
        if isinstance(f, CPUDispatcher)
    ]  # fmt: skip
    assert len(dispatchers) >= 15  # every @compiled one (rdrkit._jit)
    assert not [d for d in dispatchers if isinstance(d._cache, NullCache)]
