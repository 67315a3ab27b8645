"""How a batch is laid out: each run's parameters as arrays, its schedules, the order of runs.

The batch engine keeps its runs sorted by kind of advice (``AgentKind.batch_rank``) and then
by user, so each kind's work, and each knowledge limit, touches contiguous rows only (slices
cost nothing; masks and fancy indexing cost per row).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from functools import partial

import numpy as np

from rdrkit.agents.batch_users import Kinds
from rdrkit.agents.kinds import agent_kind
from rdrkit.agents.knobs import epsilon_table, mc_start_bounds, reuse_table
from rdrkit.agents.spec import ExperimentSpec, RunResults
from rdrkit.errors import RdrValueError

__all__ = ["Job", "RunParams", "Schedules", "kinds_of", "results_of", "run_params", "sort_key", "take"]

Job = tuple[ExperimentSpec, Sequence[int]]


def results_of(
    jobs: Sequence[Job], steps: np.ndarray, reward: np.ndarray, interactions: np.ndarray
) -> list[RunResults]:
    """Each job's rows of a batch's (run, episode) outputs, in job order: both engines end so."""
    out, start = [], 0
    for spec, runs in jobs:
        rows = slice(start, start + len(runs))
        start += len(runs)
        e = spec.episodes
        out.append(
            RunResults(
                tuple(runs), steps[rows, :e].copy(), reward[rows, :e].copy(), interactions[rows, :e].copy()
            )
        )
    return out


def sort_key(spec: ExperimentSpec) -> tuple[int, str]:
    """Runs are kept in this order, so each kind of advice works on contiguous rows."""
    return agent_kind(spec.agent).batch_rank, spec.user or ""


def take(value: object, keep: np.ndarray) -> object:
    """A dataclass of per-run arrays (first axis: runs) with only the rows in ``keep``; None stays None."""
    changes = {f.name: getattr(value, f.name) for f in fields(value)}  # type: ignore[arg-type]  # value is a dataclass instance, typed object
    return replace(value, **{k: v if v is None else v[keep] for k, v in changes.items()})  # type: ignore[type-var]  # value is a dataclass instance, typed object


@dataclass(frozen=True)
class RunParams:
    """Each run's constants, one row per run (compacted with the batch).

    ``epsilon_at``/``reuse_at`` are offsets into ``Schedules``' flat tables: run ``i``'s
    epsilon in episode ``e`` is ``Schedules.epsilon[epsilon_at[i] + e]``, and its reuse
    probability at count ``c`` (the episode, or the state's visits for "per-visit")
    ``Schedules.reuse[reuse_at[i] + c]``.
    """

    row: np.ndarray  # the run's row in the output arrays
    rank: np.ndarray
    alpha: np.ndarray
    gamma: np.ndarray
    max_steps: np.ndarray
    episodes: np.ndarray
    persistent: np.ndarray
    retains_action: np.ndarray
    retains_evaluation: np.ndarray
    epsilon_at: np.ndarray
    reuse_at: np.ndarray
    per_visit: np.ndarray  # reuse counts the state's visits, not episodes
    q_init_from_advice: np.ndarray  # retention "q-init"
    retention_bonus: np.ndarray
    goal_reward: np.ndarray


@dataclass(frozen=True)
class Schedules:
    """Every distinct schedule of a batch, concatenated (shared by the runs that use it)."""

    epsilon: np.ndarray
    reuse: np.ndarray


def run_params(jobs: Sequence[Job]) -> tuple[RunParams, Schedules, list[tuple[float, float]]]:
    """The batch's per-run parameters, its schedule tables, and Mountain Car's start ranges."""
    cols: dict[str, list] = {f.name: [] for f in fields(RunParams)}
    eps_tables: dict[tuple, int] = {}
    reuse_tables: dict[tuple, int] = {}
    eps_parts: list[np.ndarray] = []
    reuse_parts: list[np.ndarray] = []
    starts: list[tuple[float, float]] = []

    def offset(tables: dict[tuple, int], parts: list[np.ndarray], key: tuple, make) -> int:
        if key not in tables:
            tables[key] = sum(len(p) for p in parts)
            parts.append(make())
        return tables[key]

    for spec, runs in jobs:
        p, kind, knobs = spec.resolved(), agent_kind(spec.agent), spec.knobs()
        if knobs.retention == "trial":  # judged between episodes (rdrkit.agents.trial)
            raise RdrValueError(
                f"{spec.name}: retention 'trial' runs in the reference Trainer only "
                "(rdrkit.agents.run_reference), not yet in the batch engines"
            )
        per_visit = knobs.retention == "per-visit" and kind.uses_ppr
        # one more entry than episodes: a finished run still looks its next episode up
        length = spec.episodes * p.max_steps + 1 if per_visit else spec.episodes + 1
        eps = offset(
            eps_tables,
            eps_parts,
            (p.epsilon, knobs, spec.episodes),
            partial(epsilon_table, p.epsilon, knobs, spec.episodes + 1),
        )
        reuse = offset(
            reuse_tables, reuse_parts, (kind, knobs, length), partial(reuse_table, kind, knobs, length)
        )
        values = {
            "rank": kind.batch_rank,
            "alpha": p.alpha,
            "gamma": p.gamma,
            "max_steps": p.max_steps,
            "episodes": spec.episodes,
            "persistent": kind.persistent,
            "retains_action": kind.retains_action,
            "retains_evaluation": kind.retains_evaluation,
            "epsilon_at": eps,
            "reuse_at": reuse,
            "per_visit": per_visit,
            "q_init_from_advice": knobs.retention == "q-init" and kind.keeps_advice,
            "retention_bonus": knobs.retention_bonus,
            "goal_reward": knobs.goal_reward,
        }
        for _ in runs:
            cols["row"].append(len(cols["row"]))
            for key, value in values.items():
                cols[key].append(value)
            starts.append(mc_start_bounds(knobs))
    arrays = {k: np.array(v) for k, v in cols.items()}
    return RunParams(**arrays), Schedules(np.concatenate(eps_parts), np.concatenate(reuse_parts)), starts


def kinds_of(rank: np.ndarray) -> Kinds:
    """Where each kind of run sits in a batch sorted by ``AgentKind.batch_rank``."""
    b = np.searchsorted(rank, np.arange(1, 6))
    return Kinds(slice(b[0], b[2]), slice(b[1], b[2]), slice(b[2], b[3]), slice(b[3], b[4]))
