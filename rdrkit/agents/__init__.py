"""Learning agents, simulated users, the per-run ``Trainer`` and the batched experiment engine.

The public surface (docs/architecture.md, "Agents and users"; docs/agents.md): the advice
interface (``Opportunity``, ``Advice``, ``Advisor``), ``Trainer``/``StepRecord``, the
simulated users, ``ExperimentSpec``/``RunResults``, and ``run_batch``/``run_batches``/
``run_reference``. Importing it is cheap: each name loads its module on first use (numpy with
most; numba with the kernel; gymnasium when an env is made), so the CLI can read the kinds'
and knobs' tables (pure Python) without loading the engine.

The engine has two forms: the ``Trainer``, the readable reference (any gymnasium env, the
teaching session), and the compiled kernel (``rdrkit.agents.fast``, numba), the one batched
form, behind ``run_batch``/``run_batches`` for the paper's environments (any other env runs
through the Trainer); tests hold the two equal, bit for bit.
"""

from __future__ import annotations

from rdrkit._lazy import lazy_exports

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
    "make_trainer",
    "make_user",
    "paper_params",
    "ppr_probability",
    "run_batch",
    "run_batches",
    "run_reference",
]

_LAZY = {
    "AGENTS": "rdrkit.agents.spec",
    "Advice": "rdrkit.agents.advice",
    "Advisor": "rdrkit.agents.advice",
    "ExperimentSpec": "rdrkit.agents.spec",
    "Opportunity": "rdrkit.agents.advice",
    "RuleUser": "rdrkit.agents.users",
    "RunResults": "rdrkit.agents.spec",
    "SimulatedUser": "rdrkit.agents.users",
    "StepRecord": "rdrkit.agents.trainer",
    "Trainer": "rdrkit.agents.trainer",
    "USER_LEVELS": "rdrkit.agents.users",
    "initial_kb": "rdrkit.agents.rdr_model",
    "make_trainer": "rdrkit.agents.reference",
    "make_user": "rdrkit.agents.users",
    "paper_params": "rdrkit.agents.spec",
    "ppr_probability": "rdrkit.agents.ppr",
    "run_batch": "rdrkit.agents.fast",
    "run_batches": "rdrkit.agents.fast",
    "run_reference": "rdrkit.agents.reference",
}

__getattr__, __dir__ = lazy_exports("rdrkit.agents", globals(), _LAZY)
