"""The agent-kind table is what the Trainer, the spec and the batch layout go by."""

from __future__ import annotations

import numpy as np
import pytest

from rdrkit.agents import AGENTS, ExperimentSpec, Trainer
from rdrkit.agents.batch_layout import run_params
from rdrkit.agents.kinds import KINDS, agent_kind, user_kind
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.errors import RdrValueError


def test_the_table_is_consistent() -> None:
    assert tuple(KINDS) == AGENTS
    for kind in KINDS.values():
        assert (kind.advice is None) == (kind.advisor_kinds == ())
        assert kind.persistent == (kind.retains_action or kind.retains_evaluation or kind.rdr_model)
        assert kind.advice is None or kind.advisor_kinds[0] == kind.advice
    assert [k for k in AGENTS if not KINDS[k].uses_ppr] == ["pi-noppr"]


def test_unknown_agent_names_the_close_one() -> None:
    with pytest.raises(RdrValueError, match="did you mean 'pi-noppr'"):
        agent_kind("pi-nopr")


def test_user_kinds() -> None:
    assert [user_kind(u) for u in ("rules:mc_full", "state:MC-HALF", "evaluative-realistic")] == [
        "rules",
        "informative",
        "evaluative",
    ]


def test_spec_pairing_and_trainer_advisor_come_from_the_table() -> None:
    with pytest.raises(RdrValueError, match="needs a evaluative user"):
        ExperimentSpec("X", MC, "pe", "informative-realistic").check_pairing()
    ExperimentSpec("Y", MC, "rdr", "rules:mc_full").check_pairing()

    class Person:
        kind = "evaluative"

        def advise(self, opportunity):  # pragma: no cover - never asked
            return None

    with pytest.raises(RdrValueError, match="needs a rules or informative advisor"):
        Trainer(MC, "rdr", Person())


def test_batch_layout_reads_the_table() -> None:
    specs = [
        ExperimentSpec(a, MC, a, None if a == "q" else u)
        for a, u in [("pi-noppr", "informative-realistic"), ("pe", "evaluative-realistic"), ("q", None)]
    ]
    par, schedules, _ = run_params([(s, [0]) for s in specs])
    assert par.retains_action.tolist() == [True, False, False]
    assert par.retains_evaluation.tolist() == [False, True, False]
    assert schedules.reuse[par.reuse_at[0] + np.arange(3)].tolist() == [1.0, 1.0, 1.0]
    assert schedules.reuse[par.reuse_at[1] + 1] == 0.8 * 0.95
