"""How a batch is laid out: each run's parameters as arrays, its schedules, its results.

A batch holds its jobs' runs one after the other, in job order; the kernel's records
(``rdrkit.agents.kernel_records``) are built from these arrays.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from functools import partial

import numpy as np

from rdrkit.agents.kinds import AgentKind, agent_kind
from rdrkit.agents.knobs import TRIAL_MARGINS, Knobs, epsilon_at, mc_start_bounds, reuse_probability
from rdrkit.agents.spec import ExperimentSpec, RunResults

__all__ = ["Job", "RunParams", "Schedules", "epsilon_table", "results_of", "reuse_table", "run_params"]

Job = tuple[ExperimentSpec, Sequence[int]]


def epsilon_table(epsilon: float, knobs: Knobs, episodes: int) -> np.ndarray:
    """``epsilon_at`` for episodes ``0 .. episodes - 1``, as the kernel looks it up."""
    return np.array([epsilon_at(epsilon, knobs, e) for e in range(episodes)], dtype=np.float64)


def reuse_table(kind: AgentKind, knobs: Knobs, length: int) -> np.ndarray:
    """``reuse_probability`` for counts ``0 .. length - 1`` of what the retention counts
    (episodes, visits with "per-visit", steps with ``ppr_clock = "step"``), as the kernel looks it up."""
    if knobs.retention == "per-visit":
        values = [reuse_probability(kind, knobs, 0, v) for v in range(length)]
    elif knobs.ppr_clock == "step":
        values = [reuse_probability(kind, knobs, 0, 0, t) for t in range(length)]
    else:
        values = [reuse_probability(kind, knobs, e, 0) for e in range(length)]
    return np.array(values, dtype=np.float64)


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


@dataclass(frozen=True)
class RunParams:
    """Each run's constants, one row per run.

    ``epsilon_at``/``reuse_at`` are offsets into ``Schedules``' flat tables: run ``i``'s
    epsilon in episode ``e`` is ``Schedules.epsilon[epsilon_at[i] + e]``, and its reuse
    probability at count ``c`` (the episode, or the state's visits for "per-visit")
    ``Schedules.reuse[reuse_at[i] + c]``.
    """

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
    per_step: np.ndarray  # reuse counts the episode's steps (ppr_clock "step")
    explore_only: np.ndarray  # kept advice replaces only exploring choices (advice_branch "explore")
    q_init_from_advice: np.ndarray  # retention "q-init"
    trial: (
        np.ndarray
    )  # retention "trial" or "trial-recheck": each unit of advice followed by its arm (rdrkit.agents.trial)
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
        per_visit = knobs.retention == "per-visit" and kind.uses_ppr
        per_step = knobs.ppr_clock == "step" and kind.uses_ppr and not per_visit
        # one more entry than episodes: a finished run still looks its next episode up
        length = spec.episodes * p.max_steps + 1 if per_visit else spec.episodes + 1
        length = p.max_steps + 1 if per_step else length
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
            "per_step": per_step,
            "explore_only": knobs.advice_branch == "explore",
            "q_init_from_advice": knobs.retention == "q-init" and kind.keeps_advice,
            "trial": knobs.retention in TRIAL_MARGINS
            and kind.uses_ppr
            and (kind.keeps_advice or kind.retains_evaluation),
            "retention_bonus": knobs.retention_bonus,
            "goal_reward": knobs.goal_reward,
        }
        for _ in runs:
            for key, value in values.items():
                cols[key].append(value)
            starts.append(mc_start_bounds(knobs))
    arrays = {k: np.array(v) for k, v in cols.items()}
    return RunParams(**arrays), Schedules(np.concatenate(eps_parts), np.concatenate(reuse_parts)), starts
