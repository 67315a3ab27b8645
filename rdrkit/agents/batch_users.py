"""The simulated users of a batch answering for every run at once: ``UserTable``'s step, in NumPy.

One ``BatchUsers`` serves all runs of a batch, whatever user each run has (state-based with
its accuracy, availability and knowledge limit, rule-based with its tree, or none), so a
step costs the same handful of array operations however many experiments share the batch.
What each user does is ``rdrkit.agents.user_table``'s (the table, and the step its docstring
states); this is its vectorised reading, the compiled engine's kernel the scalar one. The
state-based users draw their three uniforms per step as the one-run user does (a run
without such a user draws too, from a stream nobody else reads, so nothing changes).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from rdrkit.agents.streams import UniformBlocks
from rdrkit.agents.user_table import EVALUATIVE, INFORMATIVE, RULES, UserMemory, user_table
from rdrkit.agents.users import EVALUATION
from rdrkit.agents.vectorised import Columns, action_table, compile_condition
from rdrkit.conditions import Condition
from rdrkit.envs.schemas import schema_for
from rdrkit.kb import KnowledgeBase

__all__ = ["BatchUsers", "Kinds", "Responses"]


@dataclass(frozen=True)
class Kinds:
    """The contiguous rows of a batch's runs by the advice they get."""

    evaluative: slice
    persistent_evaluative: slice
    informative: slice
    rules: slice


@dataclass(frozen=True)
class Responses:
    """Per run: advised?, recommended action (-1: none), evaluation (0: none), rule handed over?"""

    given: np.ndarray
    action: np.ndarray
    evaluation: np.ndarray
    rule: np.ndarray


class BatchUsers:
    """Every run's simulated user, answering for all runs at once: ``UserTable``'s step, vectorised.

    ``users[i]`` is run ``i``'s ``ExperimentSpec.user``; the table (``self.table``) and the
    memory (``self.memory``) are the compiled engine's too.
    """

    def __init__(
        self,
        users: Sequence[str | None],
        env_id: str,
        *,
        persistent: np.ndarray,
        blocks: UniformBlocks,
        n_states: int,
    ) -> None:
        self.table = user_table(users, env_id, persistent=persistent)
        self._schema = schema_for(env_id)
        n_actions = self._schema.n_actions
        self.memory = UserMemory.fresh(self.table, n_states, n_actions)
        self._n_actions = n_actions
        self._blocks = blocks
        # reversed: in ``respond`` the first rule that holds is written last
        self._optimal = [(compile_condition(c), a) for c, a in reversed(self.table.optimal)]
        self._limit_tests = [compile_condition(c) for c in self.table.limits]
        self._segments = self._limited_segments()
        self._rule_segments = self._rules_segments()

    def _rules_segments(self) -> list[tuple[int, int, int]]:
        """(start, stop, rule user) of each stretch of runs advised by one rule-based user."""
        ids = np.where(self.table.kind == RULES, self.table.rule_user, -1)
        edges = (
            np.flatnonzero(np.diff(ids, prepend=-2, append=-2)) if len(ids) else np.zeros(1, dtype=np.int64)
        )
        return [(int(a), int(b), int(ids[a])) for a, b in itertools.pairwise(edges) if ids[a] >= 0]

    def patterns(self, cols: Columns, rows: slice) -> np.ndarray:
        """The condition patterns of the runs ``rows``, each over its rule user's conditions."""
        out = np.zeros(rows.stop - rows.start, dtype=np.int64)
        for a, b, k in self._rule_segments:
            lo, hi = max(a, rows.start), min(b, rows.stop)
            if lo < hi:
                here = {name: column[lo:hi] for name, column in cols.items()}
                out[lo - rows.start : hi - rows.start] = self.table.conditions[k].patterns(here, hi - lo)
        return out

    def action_table(self, kb: KnowledgeBase, run: int) -> np.ndarray:
        """``action_table`` of ``kb`` over run ``run``'s patterns, as wide as the users' tables."""
        conditions = self.table.conditions[int(self.table.rule_user[run])]
        out = np.full(self.table.node.shape[1], -1, dtype=np.int8)
        table = action_table(kb, conditions, self._schema)
        out[: len(table)] = table
        return out

    def _limited_segments(self) -> list[tuple[int, int, int]]:
        """(start, stop, limit) of each stretch of runs whose user knows only part of the space.

        The batch sorts runs by user, so a stretch is usually one experiment's runs and a
        knowledge limit is evaluated on those rows only.
        """
        ids = self.table.limit
        edges = (
            np.flatnonzero(np.diff(ids, prepend=-2, append=-2)) if len(ids) else np.zeros(1, dtype=np.int64)
        )
        return [(int(a), int(b), int(ids[a])) for a, b in itertools.pairwise(edges) if ids[a] >= 0]

    def respond(
        self,
        cols: Columns,
        rule_patterns: np.ndarray | None,
        flat_state: np.ndarray,
        intended: np.ndarray,
        active: np.ndarray,
        kinds: Kinds,
    ) -> Responses:
        """This step's answers for every run.

        ``flat_state`` is ``run * n_states + state``; ``kinds`` says which contiguous rows hold
        evaluative, informative and rule-advised runs (the batch keeps runs sorted by kind, so
        each kind's work touches its own rows only); ``rule_patterns`` are the condition
        patterns of the rule-advised rows.
        """
        n = flat_state.shape[0]
        u = self._blocks.next()
        given = np.zeros(n, dtype=bool)
        action = np.full(n, -1, dtype=np.int64)
        evaluation = np.zeros(n)
        t, mem = self.table, self.memory
        known_all = (t.kind == EVALUATIVE) | (t.kind == INFORMATIVE)  # where a user may advise
        for a, b, j in self._segments:
            known_all[a:b] = self._limit_tests[j]({name: column[a:b] for name, column in cols.items()})
        # evaluative then informative rows are adjacent: the user's side is computed once
        rows = slice(kinds.evaluative.start, kinds.informative.stop)
        if rows.start != rows.stop:
            here_cols = {name: column[rows] for name, column in cols.items()}
            optimal = np.full(rows.stop - rows.start, -1, dtype=np.int64)
            for test, act in self._optimal:  # reversed: the first rule that holds is written last
                optimal = np.where(test(here_cols), act, optimal)
            ask = known_all[rows] & (u[rows, 0] < t.availability[rows]) & (optimal >= 0) & active[rows]
            n_wrong = t.wrong.shape[1]
            k = np.minimum((u[rows, 2] * n_wrong).astype(np.int64), n_wrong - 1)
            target = np.where(u[rows, 1] < t.accuracy[rows], optimal, t.wrong[np.maximum(optimal, 0), k])
            for here_rows, evaluative in ((kinds.evaluative, True), (kinds.informative, False)):
                part = slice(here_rows.start - rows.start, here_rows.stop - rows.start)  # within ``rows``
                if here_rows.start == here_rows.stop:
                    continue
                flat = flat_state[here_rows]
                key = flat * self._n_actions + intended[here_rows] if evaluative else flat
                memory = mem.advised_pair if evaluative else mem.advised_state
                once = t.remembers[here_rows]
                answer = ask[part] & ~(once & memory.ravel()[key])
                memory.ravel()[key[answer]] = True
                given[here_rows] = answer
                if evaluative:
                    right = intended[here_rows] == target[part]
                    evaluation[here_rows] = np.where(answer, np.where(right, EVALUATION, -EVALUATION), 0.0)
                else:
                    action[here_rows] = np.where(answer, target[part], -1)
        rows = kinds.rules
        rule = np.zeros(n, dtype=bool)
        if rows.start != rows.stop:
            assert rule_patterns is not None
            who = t.rule_user[rows]
            node = t.node[who, rule_patterns]
            ract = t.action[who, rule_patterns]
            chain = t.chain[who, node]  # (rows, depth): what it would hand over, in order
            here = np.arange(len(node))
            handed = mem.handed[rows][here[:, None], chain]
            first = chain[here, np.argmin(handed, axis=1)]  # the first not yet handed over
            answer = (ract >= 0) & (ract != intended[rows]) & ~handed.all(axis=1) & active[rows]
            mem.handed[rows][here[answer], first[answer]] = True
            mem.last[rows] = first
            rule[rows] = answer
            given[rows] = answer
            action[rows] = np.where(answer, ract, -1)
        return Responses(given, action, evaluation, rule)

    def rule_for(self, run: int) -> tuple[str, Condition, str]:
        """(the user's name, condition, conclusion) of the rule handed to ``run`` this step."""
        return self.table.rule_for(int(self.table.rule_user[run]), int(self.memory.last[run]))

    def compact(self, keep: np.ndarray) -> None:
        """Keep only the runs in ``keep``."""
        self.table = self.table.take(keep)
        self.memory = self.memory.take(keep)
        self._blocks.compact(keep)
        self._segments = self._limited_segments()
        self._rule_segments = self._rules_segments()
