"""Small RDR trees as lookup tables over condition patterns, for the compiled kernel.

A rule-based user's conditions (one set per user, ``UserTable.conditions``) are evaluated
on each case by the kernel and packed into one integer: the case's *pattern* (bit ``j``:
condition ``j`` held). A tree whose conditions are all in the set is then a lookup table
from pattern to classification, built once per tree by the one batch classifier's walk
(``rdrkit.classifier.route``) over all the patterns, each rule's test reading its
condition's bit. The trees involved (a simulated user's, and the RDR agent's, which only
ever holds the user's rules) have a handful of nodes, so the tables are small.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence

import numpy as np

from rdrkit.classifier.batch import Step, route
from rdrkit.classifier.conditions import Test, check_features
from rdrkit.conditions import Condition
from rdrkit.envs.schemas import EnvSchema
from rdrkit.errors import RdrValueError
from rdrkit.kb import KnowledgeBase

__all__ = ["ConditionSet", "MAX_CONDITIONS", "action_table", "tree_table"]

#: Patterns are 2**k table rows; beyond this many distinct conditions the tables get large.
#: The kernel holds one set per rule-based user (``UserTable.conditions``), so this bounds one
#: user's tree and the rules it hands over, not a batch.
MAX_CONDITIONS = 14


class ConditionSet:
    """Distinct conditions, in the order their bits take in a pattern.

    With ``features``, a condition reading any other feature is refused when added
    (``MissingFeatureError``).
    """

    def __init__(self, conditions: Sequence[Condition], features: Collection[str] | None = None) -> None:
        self.features = None if features is None else {name: i for i, name in enumerate(features)}
        self.conditions: list[Condition] = []
        self.index: dict[Condition, int] = {}
        for c in conditions:
            self.add(c)

    def add(self, condition: Condition) -> int:
        if condition not in self.index:
            if len(self.conditions) == MAX_CONDITIONS:
                raise RdrValueError(
                    f"the compiled engine handles a user's tree and handed rules of at most "
                    f"{MAX_CONDITIONS} distinct conditions"
                )
            if self.features is not None:
                check_features(condition, self.features)
            self.index[condition] = len(self.conditions)
            self.conditions.append(condition)
        return self.index[condition]


def tree_table(kb: KnowledgeBase, conditions: ConditionSet) -> tuple[list[str], np.ndarray]:
    """(node paths, the classification node's index in them for every pattern; -1: none held).

    The paper's walk, done for all patterns at once by the batch classifier: each rule sees
    the patterns that reach it and sends those with its condition's bit set to its TRUE child,
    the rest to its FALSE child, so the deepest rule that held wins.
    """
    n = 1 << len(conditions.conditions)
    patterns = np.arange(n)
    bits = {f"#{j}": ((patterns >> j) & 1).astype(bool) for j in range(len(conditions.conditions))}
    nodes = list(kb.nodes())
    where = {p: i for i, (p, _) in enumerate(nodes)}
    steps = []
    for path, node in nodes:
        bit = f"#{conditions.index[node.condition]}"
        steps.append(Step(_column(bit), (bit,), where.get(path + "T", -1), where.get(path + "F", -1)))
    return [p for p, _ in nodes], route(steps, bits, n).node.astype(np.int64)


def _column(name: str) -> Test:
    return lambda cols: cols[name]


def action_table(kb: KnowledgeBase, conditions: ConditionSet, schema: EnvSchema) -> np.ndarray:
    """For every pattern, the action ``kb`` advises (-1: no advice), as int8."""
    paths, node = tree_table(kb, conditions)
    actions = [
        -1 if c == kb.no_advice else schema.action_of(c) for c in (kb.node_at(p).conclusion for p in paths)
    ]
    return np.append(np.array(actions, dtype=np.int8), np.int8(-1))[node]
