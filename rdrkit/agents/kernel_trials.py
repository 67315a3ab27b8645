""" "trial" retention for the compiled kernel: the Python side, between a run's episodes.

The kernel marks which units of advice applied and reads each unit's arm (the ``Trials``
record); everything else is ``rdrkit.agents.trial.RuleTrials``, the Trainer's own code, run
here when a "trial" run stops at the end of an episode (``EPISODE_ENDED``, or ``RULE_GIVEN``
on an episode's last step: the rule is inserted first, as the Trainer inserts it before the
episode ends). So both engines judge with the same floats in the same order.

Unit ``k`` of a run is the ``k``-th it made: for an RDR model, its rules in the order they
went in (the kernel's ``unit`` table maps each condition pattern to the unit of the rule that
classifies it); for a state-based advisor, unit 0.
"""

from __future__ import annotations

import numpy as np

from rdrkit.agents.kernel_records import Trials
from rdrkit.agents.knobs import TRIAL_GROWTH, TRIAL_STEP
from rdrkit.agents.trial import ACTIONS, EVALUATIONS, RuleTrials
from rdrkit.agents.vectorised import ConditionSet, tree_table
from rdrkit.errors import RdrValueError
from rdrkit.kb import KnowledgeBase

__all__ = ["KernelTrials"]


class KernelTrials:
    """The "trial" (and "trial-recheck") runs of a batch: their ``RuleTrials`` (with each run's
    margin, ``TRIAL_MARGINS``) and the kernel's ``Trials`` record."""

    def __init__(
        self,
        trial: np.ndarray,
        margin: np.ndarray,
        rdr: np.ndarray,
        retains_action: np.ndarray,
        patterns: int,
        units: int,
    ) -> None:
        n = len(trial)
        self.capacity = max(1, units)
        self.record = Trials(
            np.ones((n, self.capacity), dtype=np.bool_),
            np.zeros((n, self.capacity), dtype=np.bool_),
            np.full((n, patterns), -1, dtype=np.int64),
        )
        self.runs: dict[int, RuleTrials] = {}
        self.seen = np.zeros(n, dtype=np.int64)  # episodes judged so far
        for i in np.flatnonzero(trial):
            self.runs[int(i)] = t = RuleTrials(TRIAL_GROWTH, TRIAL_STEP, float(margin[i]))
            if not rdr[i]:
                t.unit(ACTIONS if retains_action[i] else EVALUATIONS)
            t.plan()

    def rule_added(self, i: int, kb: KnowledgeBase, path: str, conditions: ConditionSet) -> None:
        """Run ``i`` took a rule at ``path`` into ``kb``: a new unit (followed), and its table."""
        t = self.runs.get(i)
        if t is None:
            return
        if kb.node_at(path).conclusion != kb.no_advice:
            t.unit(path)
            if len(t.units) > self.capacity:  # pragma: no cover - sized from the users' trees
                raise RdrValueError(f"run {i}: more rules than its user's tree holds")
        keys = list(t.units)
        paths, node = tree_table(kb, conditions)
        unit = [keys.index(p) if p in t.units else -1 for p in paths] + [-1]
        self.record.unit[i, : len(node)] = np.array(unit, dtype=np.int64)[node]

    def end_episodes(self, runs: np.ndarray, episode: np.ndarray, reward_out: np.ndarray) -> None:
        """Judge every run of ``runs`` whose episode ended since it was last judged."""
        follow, fired = self.record.follow, self.record.fired
        for i in runs:
            t = self.runs.get(int(i))
            if t is None or episode[i] == self.seen[i]:
                continue
            records = list(t.units.values())
            for k, record in enumerate(records):
                record.fired = bool(fired[i, k])
            t.end_episode(float(reward_out[i, episode[i] - 1]))
            for k, record in enumerate(records):
                follow[i, k], fired[i, k] = record.follows, False
            self.seen[i] = episode[i]
