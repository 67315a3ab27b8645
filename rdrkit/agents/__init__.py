"""Learning agents, simulated users, the per-run ``Trainer`` and the batched experiment engine.

The public surface (docs/architecture.md, "Agents and users"): the advice interface
(``Opportunity``, ``Advice``, ``Advisor``), ``Trainer``/``StepRecord``, the simulated users,
``ExperimentSpec``/``RunResults``, and ``run_batch``/``run_reference``. numpy and gymnasium
load only when something that needs them is used.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = [
    "AGENTS",
    "Advice",
    "Advisor",
    "ExperimentSpec",
    "Opportunity",
    "RuleUser",
    "RunResults",
    "SimulatedUser",
    "StepRecord",
    "Trainer",
    "USER_LEVELS",
    "initial_kb",
    "make_user",
    "paper_params",
    "ppr_probability",
    "run_batch",
    "run_reference",
]

_LAZY = {
    "AGENTS": "rdrkit.agents.spec",
    "ExperimentSpec": "rdrkit.agents.spec",
    "RunResults": "rdrkit.agents.spec",
    "paper_params": "rdrkit.agents.spec",
    "Advice": "rdrkit.agents.advice",
    "Advisor": "rdrkit.agents.advice",
    "Opportunity": "rdrkit.agents.advice",
    "RuleUser": "rdrkit.agents.users",
    "SimulatedUser": "rdrkit.agents.users",
    "USER_LEVELS": "rdrkit.agents.users",
    "make_user": "rdrkit.agents.users",
    "StepRecord": "rdrkit.agents.trainer",
    "Trainer": "rdrkit.agents.trainer",
    "initial_kb": "rdrkit.agents.rdr_model",
    "ppr_probability": "rdrkit.agents.ppr",
    "run_batch": "rdrkit.agents.batch",
    "run_reference": "rdrkit.agents.reference",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'rdrkit.agents' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
