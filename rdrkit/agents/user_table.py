"""The simulated users of a batch as one table, and their step: the one definition the kernel runs.

``user_table`` reads each run's ``ExperimentSpec.user`` (``rdrkit.agents.users``: profiles,
trees, handoffs) once and gives a ``UserTable``: per run what kind of user it has and that
user's numbers, and per rule-based user its tree as lookup tables over condition patterns.
The compiled kernel (``rdrkit.agents.kernel_users``, one run at a time) reads this table
and the step below, written nowhere else; ``tests/agents/`` holds it equal to the one-run
users (``SimulatedUser``, ``RuleUser``) through the ``Trainer``, bit for bit.

**The step**, at each of a run's opportunities (``intended`` is the agent's action, ``s`` its
state, ``u`` the user's ``USER_DRAWS`` uniforms, drawn by state-based users on every step):

- ``EVALUATIVE`` / ``INFORMATIVE`` (state-based): ``optimal`` is the action of the first of
  ``optimal`` whose condition holds (-1: none); the user knows the case when ``limit`` is
  -1 or ``limits[limit]`` holds; it is *asked* when it knows the case, ``u[0] <
  availability`` and ``optimal >= 0``. Its target is ``optimal`` when ``u[1] < accuracy``,
  else ``wrong[optimal, min(int(u[2] * n_wrong), n_wrong - 1)]``. Asked, it answers unless
  it ``remembers`` and has answered the same key before (``s`` informative, ``(s,
  intended)`` evaluative); answering marks the key. An evaluative answer is ``+EVALUATION``
  when ``intended`` is the target, else ``-EVALUATION``; an informative one recommends the
  target.
- ``RULES``: the case's pattern over the user's own conditions (``conditions[rule_user]``,
  bit ``j``: its condition ``j`` held) gives the user's classification node
  ``node[rule_user, pattern]`` and its action ``action[...]`` (-1: no advice). The rule to
  hand over is the first of ``chain[rule_user, node]`` not handed over yet (the handoff,
  ``rdrkit.agents.handoff``; the padding column counts as handed). The user answers when
  it advises, its action differs from ``intended`` and such a rule remains: it recommends
  its action and hands that rule over (``rule_for``), marking it handed.
- ``NONE``: never answers.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from rdrkit.agents.handoff import Handed, handed_rules, held_chain
from rdrkit.agents.kinds import USER_KINDS
from rdrkit.agents.knobs import Knobs
from rdrkit.agents.optimal import optimal_rules, wrong_actions
from rdrkit.agents.users import handoff_of, load_user_kb, parse_user, rule_user_name, user_profile
from rdrkit.agents.vectorised import ConditionSet, tree_table
from rdrkit.conditions import Condition, Truth, evaluate, features_read
from rdrkit.envs.schemas import schema_for
from rdrkit.kb import KnowledgeBase

__all__ = ["EVALUATIVE", "INFORMATIVE", "NONE", "RULES", "UserMemory", "UserTable", "user_table"]

#: A run's kind of user (``UserTable.kind``): the codes of ``rdrkit.agents.kinds.USER_KINDS``.
NONE = 0
EVALUATIVE, INFORMATIVE, RULES = (USER_KINDS[k] for k in ("evaluative", "informative", "rules"))


@dataclass(frozen=True)
class UserTable:
    """Every run's simulated user (see the module docstring for how a step reads it).

    Per run (first axis): ``kind``, ``accuracy``, ``availability``, ``remembers`` (a
    persistent agent's user that is not ``+repeat``), ``loses`` (one that remembers and
    loses a key it was unavailable for), ``accumulates`` (an ``+accumulate`` user), ``limit`` (index in ``limits``, -1:
    knows every case) and ``rule_user`` (index of its rule-based user; ``len(names)`` for
    none). Per rule-based user ``k`` (a last row serves runs without one): ``conditions[k]``
    the distinct conditions its tree tests and its handed rules hold (``TRUE`` first: the
    agent's untaught root), which the patterns of its runs are over (so a batch may hold
    any number of users, each within ``MAX_CONDITIONS``); ``node[k, p]`` the
    classification node (index in ``paths[k]``) of pattern ``p`` (``width - 1``: none),
    ``action[k, p]`` its action (-1: no advice), ``chain[k, node]`` the nodes it hands over
    for that node, in order, padded with ``width - 1``.
    """

    kind: np.ndarray
    accuracy: np.ndarray
    availability: np.ndarray
    remembers: np.ndarray
    loses: np.ndarray
    accumulates: np.ndarray
    limit: np.ndarray
    rule_user: np.ndarray
    conditions: tuple[ConditionSet, ...]
    optimal: tuple[tuple[Condition, int], ...]
    limits: tuple[Condition, ...]
    wrong: np.ndarray
    node: np.ndarray
    action: np.ndarray
    chain: np.ndarray
    names: tuple[str, ...]
    kbs: tuple[KnowledgeBase, ...]
    paths: tuple[tuple[str, ...], ...]
    handed: tuple[dict[str, Handed], ...]

    @property
    def width(self) -> int:
        """Nodes per rule-based user, the padding column included."""
        return int(self.chain.shape[1])

    def rule_for(self, rule_user: int, node: int) -> tuple[str, Condition, str]:
        """(the user's name, condition, conclusion) of the rule it hands over for ``node``."""
        rule = self.handed[rule_user][self.paths[rule_user][node]]
        return self.names[rule_user], rule.condition, rule.conclusion


@dataclass(frozen=True)
class UserMemory:
    """What the users remember, per run: answered states and state-actions, rules handed over.

    ``last`` is the node whose rule the run's rule-based user handed over (or would have).
    """

    advised_state: np.ndarray
    advised_pair: np.ndarray
    handed: np.ndarray
    last: np.ndarray

    @classmethod
    def fresh(cls, table: UserTable, n_states: int, n_actions: int) -> UserMemory:
        n = len(table.kind)
        handed = np.zeros((n, table.width), dtype=bool)
        handed[:, -1] = True  # the padding column: never chosen
        return cls(
            np.zeros((n, n_states), dtype=bool),
            np.zeros((n, n_states, n_actions), dtype=bool),
            handed,
            np.zeros(n, dtype=np.int64),
        )


def _constant_root(kb: KnowledgeBase) -> KnowledgeBase:
    """``kb`` with a root that holds on every case (the paper's ``1==1``) written ``TRUE``.

    The same tree, one distinct condition fewer: the batch's condition patterns are limited.
    """
    root = kb.root
    if root is not None and not features_read(root.condition) and evaluate(root.condition, {}):
        return replace(kb, root=replace(root, condition=Truth(True)))
    return kb


def _state_users(users: Sequence[str | None], env_id: str) -> tuple:
    """The state-based users' columns: kind, accuracy, availability, repeats, accumulates,
    limit (index in the limits), and the distinct limits."""
    n = len(users)
    kind = np.zeros(n, dtype=np.int64)
    accuracy, availability = np.zeros(n), np.zeros(n)
    repeats, accumulates = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    limits: list[Condition] = []
    limit = np.full(n, -1, dtype=np.int64)
    for i, name in enumerate(users):
        if name is None or name.startswith("rules:"):
            continue
        profile = user_profile(name, env_id)
        kind[i] = USER_KINDS[profile.kind]
        accuracy[i], availability[i], repeats[i] = profile.accuracy, profile.availability, profile.repeats
        accumulates[i] = profile.accumulates
        if profile.limit != Truth(True):
            if profile.limit not in limits:
                limits.append(profile.limit)
            limit[i] = limits.index(profile.limit)
    return kind, accuracy, availability, repeats, accumulates, limit, limits


def user_table(
    users: Sequence[str | None],
    env_id: str,
    *,
    persistent: np.ndarray,
    knobs: Knobs | None = None,
    loses: np.ndarray | None = None,
) -> UserTable:
    """The table of ``users`` (run ``i``'s ``ExperimentSpec.user``) for agents ``persistent``.

    ``knobs``' ``zero_velocity`` and ``wrong_advice`` are the batch's (``WORLD_KNOBS``);
    ``loses`` is each run's ``unavailable == "lost"``.
    """
    knobs = Knobs() if knobs is None else knobs
    n = len(users)
    schema = schema_for(env_id)
    n_actions = schema.n_actions
    kind, accuracy, availability, repeats, accumulates, limit, limits = _state_users(users, env_id)
    # rule-based users: one tree per distinct user (options included), a pattern -> node
    # table for each, and what the user hands over for each node (rdrkit.agents.handoff)
    names = sorted({u for u in users if u is not None and u.startswith("rules:")})
    bases = [parse_user(u)[0][len("rules:") :] for u in names]
    kbs = [_constant_root(load_user_kb(b)) for b in bases]
    handoffs = [handoff_of(u) for u in names]
    handed = [handed_rules(kb, h) for kb, h in zip(kbs, handoffs, strict=True)]
    sets = []
    for kb, rules in zip(kbs, handed, strict=True):
        own = ConditionSet([Truth(True)], schema.feature_names)
        for _, node in kb.nodes():
            own.add(node.condition)
        for rule in rules.values():  # the agent's tree will hold these
            own.add(rule.condition)
        sets.append(own)
    sets.append(ConditionSet([Truth(True)], schema.feature_names))  # runs without a rule user
    rule_user = np.array([names.index(u) if u in names else len(names) for u in users], dtype=np.int64)
    kind[rule_user < len(names)] = RULES
    n_patterns = 1 << max(len(c.conditions) for c in sets)
    width = max([len(kb) for kb in kbs], default=0) + 1  # last column: "no node"
    node_of = np.full((len(names) + 1, n_patterns), width - 1, dtype=np.int64)
    action_of = np.full((len(names) + 1, n_patterns), -1, dtype=np.int64)
    depth = max([len(p) for kb in kbs for p, _ in kb.nodes()], default=0) + 1
    chain = np.full((len(names) + 1, width, depth), width - 1, dtype=np.int64)
    paths: list[tuple[str, ...]] = []
    for k, kb in enumerate(kbs):
        here, reached = tree_table(kb, sets[k])  # each pattern's node (-1: none)
        paths.append(tuple(here))
        for i, path in enumerate(here):
            held = held_chain(path) if handoffs[k] == "path" else ([path] if path else [])
            chain[k, i, : len(held)] = [here.index(c) for c in held]
        concl = [kb.node_at(p).conclusion for p in here]
        acts = np.array([-1 if c == kb.no_advice else schema.action_of(c) for c in concl] + [-1])
        node_of[k, : len(reached)] = np.where(reached >= 0, reached, width - 1)
        action_of[k, : len(reached)] = acts[reached]
    return UserTable(
        kind=kind,
        accuracy=accuracy,
        availability=availability,
        remembers=np.asarray(persistent, dtype=bool) & ~repeats,
        loses=np.asarray(persistent, dtype=bool)
        & ~repeats
        & (np.zeros(n, dtype=bool) if loses is None else np.asarray(loses, dtype=bool)),
        accumulates=accumulates,
        limit=limit,
        rule_user=rule_user,
        conditions=tuple(sets),
        optimal=tuple(optimal_rules(env_id, knobs.zero_velocity)),
        limits=tuple(limits),
        wrong=np.array([wrong_actions(env_id, o, n_actions, knobs.wrong_advice) for o in range(n_actions)]),
        node=node_of,
        action=action_of,
        chain=chain,
        names=tuple(rule_user_name(b) for b in bases),
        kbs=tuple(kbs),
        paths=tuple(paths),
        handed=tuple(handed),
    )
