"""The kernel's conditions (compiled programs) and pattern tables equal one-case evaluation."""

from __future__ import annotations

import numpy as np
import pytest

from rdrkit.agents.optimal import KNOWLEDGE_LIMITS, OPTIMAL_RULES
from rdrkit.agents.vectorised import ConditionSet, tree_table
from rdrkit.classifier.programs import compile_programs
from rdrkit.classifier.programs_kernel import holds
from rdrkit.conditions import evaluate
from rdrkit.engine import classify
from rdrkit.envs import schema_for
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID as CAR
from rdrkit.errors import MissingFeatureError
from rdrkit.syntax import bundled_kb, parse_condition


def _observations(env: str, n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    if env == MC:
        obs = np.c_[rng.uniform(-1.3, 0.7, n), rng.uniform(-0.08, 0.08, n)]
        obs[: n // 10, 1] = 0.0  # at rest, as at every episode's start
    else:
        obs = np.c_[rng.integers(0, 2, (n, 8)), rng.choice(np.arange(1.0, 5.5, 0.5), n)]
    return obs.astype(np.float32).astype(np.float64)


@pytest.mark.parametrize(
    ("env", "kbs"), [(MC, ("mc_full", "mc_half", "mc_quarter", "mc_middle")), (CAR, ("sc_avoid",))]
)
def test_conditions_and_trees_evaluate_as_one_case_at_a_time(env: str, kbs: tuple[str, ...]) -> None:
    schema = schema_for(env)
    obs = _observations(env, 400)
    cases = [schema.case_from_observation(o) for o in obs]
    conditions = ConditionSet([c for c, _ in OPTIMAL_RULES[env]], schema.feature_names)
    for limit_env, limit in KNOWLEDGE_LIMITS.values():
        if limit_env == env:
            conditions.add(limit)
    trees = [bundled_kb(k) for k in kbs]
    for kb in trees:
        for _, node in kb.nodes():
            conditions.add(node.condition)
    programs = compile_programs(conditions.conditions, schema.feature_names)
    stack = np.empty(programs.depth, dtype=np.bool_)
    patterns = []
    for o, case in zip(obs, cases, strict=True):
        truth = [
            holds(programs.code, programs.consts, programs.start, j, o, stack)
            for j in range(len(conditions.conditions))
        ]
        assert truth == [evaluate(c, case) for c in conditions.conditions]
        patterns.append(sum(1 << j for j, t in enumerate(truth) if t))
    for kb in trees:
        paths, node = tree_table(kb, conditions)
        for case, p in zip(cases, patterns, strict=False):
            assert (paths[node[p]] if node[p] >= 0 else None) == classify(kb, case).classification_path


def test_a_condition_on_an_unknown_feature_is_refused_when_compiled() -> None:
    with pytest.raises(MissingFeatureError):
        ConditionSet([parse_condition("speed > 3")], schema_for(MC).feature_names)
