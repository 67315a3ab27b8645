"""The simulated users of ``rdrkit.agents.users``, answering for every run of a batch at once.

Each class mirrors its one-run twin decision for decision and draw for draw (a test runs
both on the same seeds); see ``users.py`` for what the users do and why.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rdrkit.envs.schemas import schema_for
from rdrkit.kb import KnowledgeBase

from rdrkit.agents.optimal import OPTIMAL_RULES
from rdrkit.agents.streams import USER_DRAWS, UniformBlocks
from rdrkit.agents.users import EVALUATION, UserProfile
from rdrkit.agents.vectorised import Columns, ConditionSet, evaluate_batch, tree_table

__all__ = ["BatchRuleUsers", "BatchSimulatedUsers", "Responses"]


@dataclass(frozen=True)
class Responses:
    """Per run: whether the user advised, the recommended action (-1: none), the evaluation."""

    given: np.ndarray
    action: np.ndarray
    evaluation: np.ndarray


class BatchSimulatedUsers:
    """``SimulatedUser`` for every run: accuracy, availability, knowledge limit, memory."""

    def __init__(
        self, profile: UserProfile, env_id: str, *, persistent: bool, blocks: UniformBlocks, n_runs: int, n_states: int
    ) -> None:
        self.profile, self.env_id, self.persistent = profile, env_id, persistent
        self.kind = profile.kind
        self._blocks = blocks
        n_actions = schema_for(env_id).n_actions
        shape = (n_runs, n_states) if self.kind == "informative" else (n_runs, n_states, n_actions)
        self._advised = np.zeros(shape, dtype=bool)
        # wrong[o, k]: the k-th action other than o, in increasing order (as the one-run user lists them)
        self._wrong = np.array([[a for a in range(n_actions) if a != o] for o in range(n_actions)])
        self._runs = np.arange(n_runs)

    def respond(self, cols: Columns, states: np.ndarray, intended: np.ndarray) -> Responses:
        n = states.shape[0]
        u = self._blocks.next()
        optimal = np.full(n, -1, dtype=np.int64)
        for condition, action in reversed(OPTIMAL_RULES[self.env_id]):  # the first rule that holds wins
            optimal[evaluate_batch(condition, cols, n)] = action
        key = (self._runs, states) if self.kind == "informative" else (self._runs, states, intended)
        given = (optimal >= 0) & evaluate_batch(self.profile.limit, cols, n) & (u[:, 0] < self.profile.availability)
        if self.persistent:
            given &= ~self._advised[key]
        n_wrong = self._wrong.shape[1]
        k = np.minimum((u[:, 2] * n_wrong).astype(np.int64), n_wrong - 1)
        safe = np.maximum(optimal, 0)
        target = np.where(u[:, 1] < self.profile.accuracy, optimal, self._wrong[safe, k])
        if self.persistent:
            self._advised[key] |= given
        if self.kind == "informative":
            return Responses(given, np.where(given, target, -1), np.zeros(n))
        evaluation = np.where(intended == target, EVALUATION, -EVALUATION)
        return Responses(given, np.full(n, -1), np.where(given, evaluation, 0.0))


class BatchRuleUsers:
    """``RuleUser`` for every run: one tree, and per run the set of rules handed over."""

    kind = "rules"

    def __init__(self, kb: KnowledgeBase, env_id: str, conditions: ConditionSet, n_runs: int, name: str) -> None:
        self.kb = kb
        self.name = f"sim:{name}"
        schema = schema_for(env_id)
        self.paths = [p for p, _ in kb.nodes()]
        node_of = {p: i for i, p in enumerate(self.paths)}
        for _, node in kb.nodes():
            conditions.add(node.condition)
        self._conditions = conditions
        self._n_patterns = 1 << len(conditions.conditions)
        paths, conclusions = tree_table(kb, conditions)
        self._node = np.array([-1 if p is None else node_of[p] for p in paths], dtype=np.int64)
        self._action = np.array(
            [-1 if c is None or c == kb.no_advice else schema.action_of(c) for c in conclusions], dtype=np.int64
        )
        self._given = np.zeros((n_runs, len(self.paths) + 1), dtype=bool)  # last column: "no node"
        self._runs = np.arange(n_runs)

    def respond(self, patterns: np.ndarray, intended: np.ndarray, active: np.ndarray) -> Responses:
        node = self._node[patterns]
        action = self._action[patterns]
        given = (action >= 0) & (action != intended) & ~self._given[self._runs, node] & active
        self._given[self._runs[given], node[given]] = True
        return Responses(given, np.where(given, action, -1), np.zeros(patterns.shape[0]))

    def rule_for(self, patterns: np.ndarray, run: int) -> tuple[str, object, str]:
        """(path, condition, conclusion) of the rule run ``run`` was just handed."""
        path = self.paths[int(self._node[patterns[run]])]
        node = self.kb.node_at(path)
        return path, node.condition, node.conclusion
