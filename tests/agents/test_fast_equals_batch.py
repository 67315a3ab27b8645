"""The compiled engine gives the NumPy batch engine's arrays (and so the reference's), bit for bit."""

from __future__ import annotations

import pytest

from rdrkit.agents import ExperimentSpec, batch
from rdrkit.agents.batch import run_batch

pytest.importorskip("numba")
from rdrkit.agents import fast
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID as CAR

CASES = [
    (MC, "q", None, {}),
    (MC, "npe", "evaluative-realistic", {}),
    (MC, "pe", "evaluative-optimistic", {"retention": "per-visit"}),
    (MC, "npi", "informative-pessimistic", {"epsilon_schedule": "decaying", "goal_reward": 0.0}),
    (MC, "pi", "informative-realistic", {"q_init": -5.0, "retention": "q-init"}),
    (MC, "pi-noppr", "informative-realistic", {}),
    (MC, "state", "state:MC-QUARTER", {"mc_start": "paper", "retention": "floor"}),
    (MC, "rdr", "rules:mc_middle", {}),
    (MC, "rdr", "rules:mc_half", {"retention": "q-init"}),
    (MC, "rdr", "rules:mc_quarter+leaf", {}),
    (MC, "rdr", "rules:typeset/mc_half+scoped", {}),
    (MC, "pi", "informative-realistic+repeat", {}),
    (MC, "pe", "evaluative-realistic+repeat", {}),
    (CAR, "q", None, {}),
    (CAR, "state", "state:SC-AVOID", {"car_start_velocity": "random"}),
    (CAR, "rdr", "rules:sc_avoid", {"retention": "per-visit"}),
]


@pytest.mark.parametrize(("env", "agent", "user", "knobs"), CASES)
def test_fast_equals_numpy(env: str, agent: str, user: str | None, knobs: dict) -> None:
    spec = ExperimentSpec("F", env, agent, user, runs=3, episodes=4, seed=3, max_steps=250, **knobs)
    got = fast.run_batches([(spec, [0, 1, 2])])[0]
    assert got.same_as(run_batch(spec, [0, 1, 2]))
    if user is not None:
        assert got.interactions.sum() > 0


def test_fast_shares_a_batch_across_experiments_and_refills_its_draws() -> None:
    specs = [
        ExperimentSpec(f"S{i}", env, a, u, episodes=3, **k)
        for i, (env, a, u, k) in enumerate(CASES)
        if env == MC
    ]
    jobs = [(s, [4, 1]) for s in specs]  # > 1024 steps per run: the random blocks are refilled
    for got, want in zip(fast.run_batches(jobs), batch.run_batches(jobs), strict=True):
        assert got.same_as(want)


@pytest.mark.slow
def test_fast_equals_numpy_on_the_paper_experiments() -> None:
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
    from bench_learning import paper_car_jobs, paper_mc_jobs

    for jobs in (paper_mc_jobs(6, 20), paper_car_jobs(6, 20)):
        for got, want in zip(fast.run_batches(jobs), batch.run_batches(jobs), strict=True):
            assert got.same_as(want)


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
    import numpy as np

    from rdrkit.agents import RunResults
    from rdrkit.agents.reference import run_reference
    from rdrkit.agents.user_table import user_table
    from rdrkit.agents.vectorised import MAX_CONDITIONS

    (tmp_path / "stripes.rdr").write_text(_STRIPES)
    users = [f"rules:mc_{k}" for k in ("full", "half", "quarter", "middle")] + ["rules:mc_half+scoped"]
    users.append(f"rules:{tmp_path / 'stripes.rdr'}")
    table = user_table(users, MC, persistent=np.ones(len(users), dtype=bool))
    assert len({c for own in table.conditions for c in own.conditions}) > MAX_CONDITIONS  # once refused
    specs = [ExperimentSpec(f"R{i}", MC, "rdr", u, episodes=2, max_steps=300) for i, u in enumerate(users)]
    jobs = [(s, [0, 1]) for s in specs]
    for (spec, _), got, want in zip(jobs, fast.run_batches(jobs), batch.run_batches(jobs), strict=True):
        assert got.same_as(want)
        assert want.same_as(RunResults.concat([run_reference(spec, 0), run_reference(spec, 1)]))
        assert want.interactions.sum() > 0  # every user handed rules over
