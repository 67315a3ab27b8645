"""How a batch is laid out: per-run parameter arrays and the order of runs.

The batch engine keeps its runs sorted by kind of advice (``AgentKind.batch_rank``) and then by user, so
each kind's work, and each knowledge limit, touches contiguous rows only (slices cost
nothing; masks and fancy indexing cost per row).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rdrkit.agents.batch_users import Kinds
from rdrkit.agents.kinds import agent_kind
from rdrkit.agents.ppr import ppr_schedule
from rdrkit.agents.spec import ExperimentSpec

__all__ = ["Job", "kinds_of", "per_run", "sort_key"]

Job = tuple[ExperimentSpec, Sequence[int]]


def sort_key(spec: ExperimentSpec) -> tuple[int, str]:
    """Runs are kept in this order, so each kind of advice works on contiguous rows."""
    return agent_kind(spec.agent).batch_rank, spec.user or ""


def per_run(jobs: Sequence[Job]) -> dict[str, np.ndarray]:
    """The per-run parameter arrays of a batch, from each run's spec."""
    cols: dict[str, list] = {k: [] for k in ("alpha", "gamma", "epsilon", "max_steps", "episodes", "agent")}
    for spec, runs in jobs:
        p = spec.resolved()
        for _ in runs:
            for key, value in (
                ("alpha", p.alpha),
                ("gamma", p.gamma),
                ("epsilon", p.epsilon),
                ("max_steps", p.max_steps),
                ("episodes", spec.episodes),
                ("agent", spec.agent),
            ):
                cols[key].append(value)
    arrays = {k: np.array(v) for k, v in cols.items()}
    kinds = [agent_kind(a) for a in arrays.pop("agent")]
    arrays["retains"] = np.array([k.retains_action for k in kinds], dtype=bool)
    arrays["rdr"] = np.array([k.rdr_model for k in kinds], dtype=bool)
    arrays["pe"] = np.array([k.retains_evaluation for k in kinds], dtype=bool)
    arrays["persistent"] = np.array([k.persistent for k in kinds], dtype=bool)
    arrays["rank"] = np.array([k.batch_rank for k in kinds], dtype=np.int64)
    longest = int(arrays["episodes"].max())
    table = []
    for spec, runs in jobs:
        if not agent_kind(spec.agent).uses_ppr:
            row = np.ones(spec.episodes)
        else:
            row = ppr_schedule(spec.episodes, spec.ppr_initial, spec.ppr_decay, spec.ppr_schedule)
        table += [np.concatenate([row, np.zeros(longest + 1 - spec.episodes)])] * len(runs)
    arrays["ppr"] = np.array(table)
    return arrays


def kinds_of(rank: np.ndarray) -> Kinds:
    """Where each kind of run sits in a batch sorted by ``AgentKind.batch_rank``."""
    b = np.searchsorted(rank, np.arange(1, 6))
    return Kinds(slice(b[0], b[2]), slice(b[1], b[2]), slice(b[2], b[3]), slice(b[3], b[4]))
