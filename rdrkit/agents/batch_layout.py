"""How a batch is laid out: per-run parameter arrays, the order of runs, the state index.

The batch engine keeps its runs sorted by kind of advice (``RANK``) and then by user, so
each kind's work, and each knowledge limit, touches contiguous rows only (slices cost
nothing; masks and fancy indexing cost per row).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rdrkit.agents.batch_users import Kinds
from rdrkit.agents.ppr import ppr_schedule
from rdrkit.agents.spec import ExperimentSpec
from rdrkit.agents.trainer import PERSISTENT
from rdrkit.envs import Discretiser
from rdrkit.errors import RdrValueError

__all__ = ["RANK", "Job", "StateIndex", "check_pairing", "kinds_of", "per_run"]

Job = tuple[ExperimentSpec, Sequence[int]]

#: Runs are kept in this order, so each kind of advice works on contiguous rows.
RANK = {"q": 0, "npe": 1, "pe": 2, "npi": 3, "pi": 3, "pi-noppr": 3, "state": 3, "rdr": 4}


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
    agent = arrays.pop("agent")
    arrays["retains"] = np.isin(agent, ("pi", "pi-noppr", "state"))
    arrays["rdr"] = agent == "rdr"
    arrays["pe"] = agent == "pe"
    arrays["persistent"] = np.isin(agent, tuple(PERSISTENT))
    arrays["rank"] = np.array([RANK[a] for a in agent], dtype=np.int64)
    longest = int(arrays["episodes"].max())
    table = []
    for spec, runs in jobs:
        if spec.agent == "pi-noppr":
            row = np.ones(spec.episodes)
        else:
            row = ppr_schedule(spec.episodes, spec.ppr_initial, spec.ppr_decay, spec.ppr_schedule)
        table += [np.concatenate([row, np.zeros(longest + 1 - spec.episodes)])] * len(runs)
    arrays["ppr"] = np.array(table)
    return arrays


class StateIndex:
    """``Discretiser.index`` for a batch, with its constants held as arrays.

    The same float64 operations as ``Discretiser.index`` (subtract, divide, floor, clip), then
    the mixed-radix sum as one integer product with the place values (exact in int64).
    """

    def __init__(self, disc: Discretiser) -> None:
        self.lows, self.widths = np.array(disc.lows), np.array(disc.widths)
        self.top = np.array(disc.radices) - 1
        places = np.cumprod((disc.radices[1:] + (1,))[::-1])[::-1]
        self.places = places.astype(np.int64)

    def __call__(self, values: np.ndarray) -> np.ndarray:
        """State indices of float64 observations (one row per run)."""
        bins = np.minimum(np.maximum(np.floor((values - self.lows) / self.widths), 0), self.top)
        return bins.astype(np.int64) @ self.places


def kinds_of(rank: np.ndarray) -> Kinds:
    """Where each kind of run sits in a batch sorted by ``RANK``."""
    b = np.searchsorted(rank, np.arange(1, 6))
    return Kinds(slice(b[0], b[2]), slice(b[1], b[2]), slice(b[2], b[3]), slice(b[3], b[4]))


def check_pairing(spec: ExperimentSpec) -> None:
    """The batch engine's agent/user pairs (the Trainer also lets a person advise an RDR agent)."""
    user, agent = spec.user, spec.agent
    if user is None:
        return
    kind = (
        "rules"
        if user.startswith("rules:")
        else "informative"
        if user.startswith("state:")
        else user.split("-")[0]
    )
    wanted = {"npe": "evaluative", "pe": "evaluative", "rdr": "rules"}.get(agent, "informative")
    if kind != wanted:
        raise RdrValueError(f"{spec.name}: agent {agent!r} needs a {wanted} user, not {user!r}")
