"""Learning agents, simulated users, the per-run ``Trainer`` and the batched experiment engine.

The public surface (docs/architecture.md, "Agents and users"; docs/agents.md): the advice
interface (``Opportunity``, ``Advice``, ``Advisor``), ``Trainer``/``StepRecord``, the
simulated users, ``ExperimentSpec``/``RunResults``, and ``run_batch``/``run_batches``/
``run_reference``. Importing it loads numpy, not gymnasium (that loads when an env is made).

The engine has two forms: the ``Trainer``, the readable reference (any gymnasium env, the
teaching session), and the compiled kernel (``rdrkit.agents.fast``, numba), the one batched
form, behind ``run_batch``/``run_batches`` for the paper's environments (any other env runs
through the Trainer); tests hold the two equal, bit for bit.
"""

from __future__ import annotations

from rdrkit.agents.advice import Advice, Advisor, Opportunity
from rdrkit.agents.fast import run_batch, run_batches
from rdrkit.agents.ppr import ppr_probability
from rdrkit.agents.rdr_model import initial_kb
from rdrkit.agents.reference import make_trainer, run_reference
from rdrkit.agents.spec import AGENTS, ExperimentSpec, RunResults, paper_params
from rdrkit.agents.trainer import StepRecord, Trainer
from rdrkit.agents.users import USER_LEVELS, RuleUser, SimulatedUser, make_user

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
