"""Conditions and small RDR trees evaluated on a whole batch of cases with NumPy.

The batch engine turns observations into feature columns (float64, so comparisons with a
rule's numbers are exactly the one-case comparisons), evaluates every distinct condition
once per step, and packs the results into one integer per case: its *pattern*. A tree whose
conditions are all in the set is then a lookup table from pattern to classification, built
once per tree by walking the tree with the pattern's truth values. The trees involved here
(a simulated user's, and the RDR agent's, which only ever holds the user's rules) have a
handful of nodes, so the tables are tiny.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence

import numpy as np

from rdrkit.conditions import And, Compare, Condition, Feature, FeatureTest, Group, Not, Number, Or, Truth
from rdrkit.envs.schemas import EnvSchema
from rdrkit.errors import MissingFeatureError, RdrValueError
from rdrkit.kb import KnowledgeBase

__all__ = ["ConditionSet", "MAX_CONDITIONS", "evaluate_batch", "feature_columns", "tree_table"]

#: Patterns are 2**k table rows; beyond this many distinct conditions the tables get large.
MAX_CONDITIONS = 16

_OPS = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge, "==": operator.eq, "!=": operator.ne}

Columns = dict[str, np.ndarray]


def feature_columns(schema: EnvSchema, obs: np.ndarray) -> Columns:
    """Each feature as a column, valued as ``EnvSchema.case_from_observation`` values it."""
    values = np.asarray(obs, dtype=np.float64)
    return {
        f.name: values[:, i] >= 0.5 if f.type == "bool" else values[:, i] for i, f in enumerate(schema.features)
    }


def _column(cols: Columns, name: str) -> np.ndarray:
    try:
        return cols[name]
    except KeyError:
        raise MissingFeatureError(name, tuple(cols)) from None


def evaluate_batch(condition: Condition, cols: Columns, n: int) -> np.ndarray:
    """``rdrkit.conditions.evaluate`` on ``n`` cases at once: a Boolean array."""
    c = condition
    while isinstance(c, Group):
        c = c.inner
    if isinstance(c, Compare):
        left = c.left.value if isinstance(c.left, Number) else _column(cols, c.left.name)
        right = c.right.value if isinstance(c.right, Number) else _column(cols, c.right.name)
        return np.broadcast_to(_OPS[c.op](left, right), (n,))
    if isinstance(c, FeatureTest):
        return _column(cols, c.name).astype(bool)
    if isinstance(c, Truth):
        return np.full(n, c.value)
    if isinstance(c, Not):
        return ~evaluate_batch(c.operand, cols, n)
    if isinstance(c, (And, Or)):
        parts = [evaluate_batch(o, cols, n) for o in c.operands]
        return np.logical_and.reduce(parts) if isinstance(c, And) else np.logical_or.reduce(parts)
    raise TypeError(f"not a condition: {c!r}")


class ConditionSet:
    """Distinct conditions, evaluated together into one pattern (bit ``j``: condition ``j`` held)."""

    def __init__(self, conditions: Sequence[Condition]) -> None:
        self.conditions: list[Condition] = []
        self.index: dict[Condition, int] = {}
        for c in conditions:
            self.add(c)

    def add(self, condition: Condition) -> int:
        if condition not in self.index:
            if len(self.conditions) == MAX_CONDITIONS:
                raise RdrValueError(f"the batch engine handles trees of at most {MAX_CONDITIONS} distinct rules")
            self.index[condition] = len(self.conditions)
            self.conditions.append(condition)
        return self.index[condition]

    def patterns(self, cols: Columns, n: int) -> np.ndarray:
        out = np.zeros(n, dtype=np.int64)
        for j, c in enumerate(self.conditions):
            out |= evaluate_batch(c, cols, n).astype(np.int64) << j
        return out


def tree_table(kb: KnowledgeBase, conditions: ConditionSet) -> tuple[list[str | None], list[str | None]]:
    """For every pattern: (classification path, conclusion) of ``kb``, by the paper's walk."""
    paths: list[str | None] = []
    conclusions: list[str | None] = []
    for pattern in range(1 << len(conditions.conditions)):
        node, path = kb.root, ""
        found_path: str | None = None
        found: str | None = None
        while node is not None:
            if pattern >> conditions.index[node.condition] & 1:
                found_path, found = path, node.conclusion
                node, path = node.true, path + "T"
            else:
                node, path = node.false, path + "F"
        paths.append(found_path)
        conclusions.append(found)
    return paths, conclusions
