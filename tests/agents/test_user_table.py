"""``user_table``: one table of every run's user, read by the kernel (equal to the one-run users: test_kernel_equals_trainer)."""

from __future__ import annotations

import numpy as np

from rdrkit.agents.user_table import EVALUATIVE, INFORMATIVE, NONE, RULES, UserMemory, user_table
from rdrkit.agents.users import user_profile
from rdrkit.conditions import Truth, evaluate
from rdrkit.engine import classify
from rdrkit.envs import schema_for
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.syntax import bundled_kb

USERS = [None, "evaluative-realistic", "informative-realistic+repeat", "state:MC-HALF", "rules:mc_half+leaf"]


def _table(persistent):
    return user_table(USERS, MC, persistent=np.array(persistent))


def test_each_run_reads_its_profile() -> None:
    t = _table([True] * 5)
    assert t.kind.tolist() == [NONE, EVALUATIVE, INFORMATIVE, INFORMATIVE, RULES]
    assert t.accuracy[1] == user_profile("evaluative-realistic", MC).accuracy
    assert t.remembers.tolist() == [True, True, False, True, True]  # +repeat: it may repeat itself
    assert t.limit.tolist() == [-1, -1, -1, 0, -1]  # only MC-HALF's user knows part of the space
    assert t.limits == (user_profile("state:MC-HALF", MC).limit,)
    assert t.rule_user.tolist() == [1, 1, 1, 1, 0]
    assert not _table([False] * 5).remembers.any()  # a non-persistent agent: asked afresh


def test_the_rule_users_table_is_its_tree_and_the_memory_starts_empty() -> None:
    t = _table([True] * 5)
    conditions = t.conditions[0]  # its patterns are over its own conditions, TRUE first
    assert conditions.conditions[0] == Truth(True) and len(t.conditions) == 2
    kb = bundled_kb("mc_half")
    schema = schema_for(MC)
    rng = np.random.default_rng(0)
    for _ in range(200):
        case = schema.case_from_observation(np.array([rng.uniform(-1.2, 0.6), rng.uniform(-0.07, 0.07)]))
        pattern = sum(1 << j for j, c in enumerate(conditions.conditions) if evaluate(c, case))
        path = classify(kb, case).classification_path
        assert t.paths[0][t.node[0, pattern]] == path
        advice = classify(kb, case).advice
        assert t.action[0, pattern] == (-1 if advice is None else schema.action_of(advice))
    memory = UserMemory.fresh(t, 400, 3)
    assert memory.handed[:, :-1].sum() == 0 and memory.handed[:, -1].all()
