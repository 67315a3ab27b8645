"""The simulated users of ``rdrkit.agents.users``, answering for every run of a batch at once.

One ``BatchUsers`` serves all runs of a batch, whatever user each run has (state-based with
its accuracy, availability and knowledge limit, rule-based with its tree, or none), so a
step costs the same handful of array operations however many experiments share the batch.
Each decision mirrors the one-run user's, and the state-based users draw their three
uniforms per step as the one-run user does (a run without such a user draws too, from a
stream nobody else reads, so nothing changes).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from rdrkit.agents.handoff import handed_rules, held_chain
from rdrkit.agents.optimal import OPTIMAL_RULES
from rdrkit.agents.streams import UniformBlocks
from rdrkit.agents.users import EVALUATION, handoff_of, load_user_kb, parse_user, rule_user_name, user_profile
from rdrkit.agents.vectorised import Columns, ConditionSet, compile_condition, tree_table
from rdrkit.conditions import Condition, Truth, evaluate, features_read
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


def _constant_root(kb: KnowledgeBase) -> KnowledgeBase:
    """``kb`` with a root that holds on every case (the paper's ``1==1``) written ``TRUE``.

    The same tree, one distinct condition fewer: the batch's condition patterns are limited.
    """
    root = kb.root
    if root is not None and not features_read(root.condition) and evaluate(root.condition, {}):
        return replace(kb, root=replace(root, condition=Truth(True)))
    return kb


class BatchUsers:
    """Every run's simulated user; ``users[i]`` is run ``i``'s ``ExperimentSpec.user``."""

    def __init__(
        self,
        users: Sequence[str | None],
        env_id: str,
        *,
        persistent: np.ndarray,
        blocks: UniformBlocks,
        conditions: ConditionSet,
        n_states: int,
    ) -> None:
        n = len(users)
        self.env_id = env_id
        self._schema = schema_for(env_id)
        n_actions = self._schema.n_actions
        self._blocks = blocks
        self.persistent = np.asarray(persistent, dtype=bool)
        # state-based users: per-run accuracy, availability, kind and knowledge limit
        self.state_based = np.array([u is not None and not u.startswith("rules:") for u in users])
        self.evaluative = np.zeros(n, dtype=bool)
        self.accuracy = np.zeros(n)
        self.availability = np.zeros(n)
        self._limits: list[Condition] = []
        self.limit_id = np.zeros(n, dtype=np.int64)
        self.repeats = np.zeros(n, dtype=bool)
        for i, name in enumerate(users):
            if self.state_based[i]:
                profile = user_profile(name, env_id)  # type: ignore[arg-type]  # state_based[i]: name is a user name, not None
                self.repeats[i] = profile.repeats
                self.evaluative[i] = profile.kind == "evaluative"
                self.accuracy[i], self.availability[i] = profile.accuracy, profile.availability
                if profile.limit not in self._limits:
                    self._limits.append(profile.limit)
                self.limit_id[i] = self._limits.index(profile.limit)
        self._optimal = [(compile_condition(c), a) for c, a in reversed(OPTIMAL_RULES[env_id])]
        self._limit_tests = [compile_condition(c) for c in self._limits]
        self._segments = self._limited_segments()
        self._n_actions = n_actions
        self._advised_state = np.zeros((n, n_states), dtype=bool)
        self._advised_pair = np.zeros((n, n_states, n_actions), dtype=bool)
        self._wrong = np.array([[a for a in range(n_actions) if a != o] for o in range(n_actions)])
        # rule-based users: one tree per distinct user (options included), a pattern -> node
        # table for each, and what the user hands over for each node (rdrkit.agents.handoff)
        names = sorted({u for u in users if u is not None and u.startswith("rules:")})
        bases = [parse_user(u)[0][len("rules:") :] for u in names]
        self.kbs: list[KnowledgeBase] = [_constant_root(load_user_kb(b)) for b in bases]
        self.names = [rule_user_name(b) for b in bases]
        handoffs = [handoff_of(u) for u in names]
        self._handed = [handed_rules(kb, h) for kb, h in zip(self.kbs, handoffs, strict=True)]
        for kb, handed in zip(self.kbs, self._handed, strict=True):
            for _, node in kb.nodes():
                conditions.add(node.condition)
            for rule in handed.values():  # the agent's tree will hold these
                conditions.add(rule.condition)
        self._conditions = conditions
        self.rule_user = np.array(
            [names.index(u) if u in names else len(names) for u in users], dtype=np.int64
        )
        self._paths: list[list[str]] = []
        n_patterns = 1 << len(conditions.conditions)
        width = max([len(kb) for kb in self.kbs], default=0) + 1  # last column: "no node"
        self._node = np.full((len(names) + 1, n_patterns), width - 1, dtype=np.int64)
        self._action = np.full((len(names) + 1, n_patterns), -1, dtype=np.int64)
        depth = max([len(p) for kb in self.kbs for p, _ in kb.nodes()], default=0) + 1
        # per user and node: the nodes it hands over for a case classified there, in order
        # ("no node" pads; that column counts as handed, so a padded slot is never chosen)
        self._chain = np.full((len(names) + 1, width, depth), width - 1, dtype=np.int64)
        for k, kb in enumerate(self.kbs):
            paths, node_of = tree_table(kb, conditions)  # each pattern's node (-1: none)
            self._paths.append(paths)
            for i, path in enumerate(paths):
                chain = held_chain(path) if handoffs[k] == "path" else ([path] if path else [])
                self._chain[k, i, : len(chain)] = [paths.index(c) for c in chain]
            concl = [kb.node_at(p).conclusion for p in paths]
            acts = np.array([-1 if c == kb.no_advice else self._schema.action_of(c) for c in concl] + [-1])
            self._node[k] = np.where(node_of >= 0, node_of, width - 1)
            self._action[k] = acts[node_of]
        self._given_rules = np.zeros((n, width), dtype=bool)
        self._given_rules[:, width - 1] = True
        self._last_node = np.zeros(n, dtype=np.int64)
        self.any_rules = bool(self.kbs)
        self.any_state_based = bool(self.state_based.any())

    def _limited_segments(self) -> list[tuple[int, int, int]]:
        """(start, stop, limit) of each stretch of runs whose user knows only part of the space.

        The batch sorts runs by user, so a stretch is usually one experiment's runs and a
        knowledge limit is evaluated on those rows only.
        """
        limited = [j for j, c in enumerate(self._limits) if c != Truth(True)]
        ids = np.where(self.state_based & np.isin(self.limit_id, limited), self.limit_id, -1)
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
        known_all = self.state_based.copy()  # where each run's user gives advice
        for a, b, j in self._segments:
            known_all[a:b] = self._limit_tests[j]({name: column[a:b] for name, column in cols.items()})
        # evaluative then informative rows are adjacent: the user's side is computed once
        rows = slice(kinds.evaluative.start, kinds.informative.stop)
        if rows.start != rows.stop:
            here_cols = {name: column[rows] for name, column in cols.items()}
            optimal = np.full(rows.stop - rows.start, -1, dtype=np.int64)
            for test, act in self._optimal:  # reversed: the first rule that holds is written last
                optimal = np.where(test(here_cols), act, optimal)
            ask = known_all[rows] & (u[rows, 0] < self.availability[rows]) & (optimal >= 0) & active[rows]
            n_wrong = self._wrong.shape[1]
            k = np.minimum((u[rows, 2] * n_wrong).astype(np.int64), n_wrong - 1)
            target = np.where(
                u[rows, 1] < self.accuracy[rows], optimal, self._wrong[np.maximum(optimal, 0), k]
            )
            for here_rows, evaluative in ((kinds.evaluative, True), (kinds.informative, False)):
                part = slice(here_rows.start - rows.start, here_rows.stop - rows.start)  # within ``rows``
                if here_rows.start == here_rows.stop:
                    continue
                flat = flat_state[here_rows]
                key = flat * self._n_actions + intended[here_rows] if evaluative else flat
                memory = self._advised_pair if evaluative else self._advised_state
                once = self.persistent[here_rows] & ~self.repeats[here_rows]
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
            who = self.rule_user[rows]
            node = self._node[who, rule_patterns]
            ract = self._action[who, rule_patterns]
            chain = self._chain[who, node]  # (rows, depth): what it would hand over, in order
            here = np.arange(len(node))
            handed = self._given_rules[rows][here[:, None], chain]
            first = chain[here, np.argmin(handed, axis=1)]  # the first not yet handed over
            answer = (ract >= 0) & (ract != intended[rows]) & ~handed.all(axis=1) & active[rows]
            self._given_rules[rows][here[answer], first[answer]] = True
            self._last_node[rows] = first
            rule[rows] = answer
            given[rows] = answer
            action[rows] = np.where(answer, ract, -1)
        return Responses(given, action, evaluation, rule)

    def rule_for(self, run: int) -> tuple[str, Condition, str]:
        """(the user's name, condition, conclusion) of the rule handed to ``run`` this step."""
        k = int(self.rule_user[run])
        rule = self._handed[k][self._paths[k][int(self._last_node[run])]]
        return self.names[k], rule.condition, rule.conclusion

    def compact(self, keep: np.ndarray) -> None:
        """Keep only the runs in ``keep``."""
        for name in (
            "persistent",
            "state_based",
            "evaluative",
            "accuracy",
            "availability",
            "limit_id",
            "repeats",
            "_advised_state",
            "rule_user",
            "_given_rules",
            "_last_node",
        ):
            setattr(self, name, getattr(self, name)[keep])
        self._advised_pair = self._advised_pair[keep]
        self._blocks.compact(keep)
        self._segments = self._limited_segments()
