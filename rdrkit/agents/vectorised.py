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
from collections.abc import Callable, Collection, Sequence

import numpy as np

from rdrkit.conditions import (
    And,
    Compare,
    Condition,
    Feature,
    FeatureTest,
    Group,
    Not,
    Number,
    Or,
    Truth,
    features_read,
)
from rdrkit.envs.schemas import EnvSchema
from rdrkit.errors import MissingFeatureError, RdrValueError
from rdrkit.kb import KnowledgeBase

__all__ = [
    "ConditionSet",
    "MAX_CONDITIONS",
    "action_table",
    "compile_condition",
    "evaluate_batch",
    "feature_columns",
    "tree_table",
]

#: Patterns are 2**k table rows; beyond this many distinct conditions the tables get large.
MAX_CONDITIONS = 14

_OPS = {
    "<": operator.lt,
    "<=": operator.le,
    ">": operator.gt,
    ">=": operator.ge,
    "==": operator.eq,
    "!=": operator.ne,
}

Columns = dict[str, np.ndarray]


def feature_columns(schema: EnvSchema, obs: np.ndarray) -> Columns:
    """Each feature as a column, valued as ``EnvSchema.case_from_observation`` values it."""
    values = np.asarray(obs, dtype=np.float64)
    return {
        f.name: values[:, i] >= 0.5 if f.type == "bool" else values[:, i]
        for i, f in enumerate(schema.features)
    }


Compiled = Callable[[Columns], "np.ndarray | np.bool_"]


def compile_condition(condition: Condition, features: Collection[str] | None = None) -> Compiled:
    """A function of the columns that evaluates ``condition`` (a constant gives a NumPy scalar).

    Done once per condition, so a step pays for NumPy operations only, not for dispatching on
    the condition's structure. With ``features``, a feature the columns will not have is an
    error now rather than a KeyError mid-run.
    """
    if features is not None:
        for name in features_read(condition):
            if name not in features:
                raise MissingFeatureError(name, tuple(features))
    c = condition
    while isinstance(c, Group):
        c = c.inner
    if isinstance(c, Compare):
        op = _OPS[c.op]
        left, right = c.left, c.right
        if isinstance(left, Number) and isinstance(right, Number):
            value = np.bool_(op(left.value, right.value))
            return lambda cols: value
        if isinstance(left, Feature) and isinstance(right, Number):
            name, number = left.name, right.value
            return lambda cols: op(cols[name], number)
        if isinstance(left, Number) and isinstance(right, Feature):
            name, number = right.name, left.value
            return lambda cols: op(number, cols[name])
        lname, rname = left.name, right.name  # type: ignore[union-attr]
        return lambda cols: op(cols[lname], cols[rname])
    if isinstance(c, FeatureTest):
        name = c.name
        return lambda cols: cols[name] != 0  # bool(value), for Boolean and number columns alike
    if isinstance(c, Truth):
        value = np.bool_(c.value)
        return lambda cols: value
    if isinstance(c, Not):
        inner = compile_condition(c.operand)
        return lambda cols: ~inner(cols)
    if isinstance(c, (And, Or)):
        first, *rest = [compile_condition(o) for o in c.operands]
        join = operator.and_ if isinstance(c, And) else operator.or_

        def combined(cols: Columns) -> np.ndarray | np.bool_:
            out = first(cols)
            for part in rest:
                out = join(out, part(cols))
            return out

        return combined
    raise TypeError(f"not a condition: {c!r}")


def evaluate_batch(condition: Condition, cols: Columns, n: int) -> np.ndarray:
    """``rdrkit.conditions.evaluate`` on ``n`` cases at once: a Boolean array."""
    return np.broadcast_to(compile_condition(condition)(cols), (n,))


class ConditionSet:
    """Distinct conditions, evaluated together into one pattern (bit ``j``: condition ``j`` held)."""

    def __init__(self, conditions: Sequence[Condition], features: Collection[str] | None = None) -> None:
        self.features = features
        self.conditions: list[Condition] = []
        self.index: dict[Condition, int] = {}
        self._compiled: list[Compiled] = []
        for c in conditions:
            self.add(c)

    def add(self, condition: Condition) -> int:
        if condition not in self.index:
            if len(self.conditions) == MAX_CONDITIONS:
                raise RdrValueError(
                    f"the batch engine handles trees of at most {MAX_CONDITIONS} distinct rules"
                )
            self.index[condition] = len(self.conditions)
            self.conditions.append(condition)
            self._compiled.append(compile_condition(condition, self.features))
        return self.index[condition]

    def patterns(self, cols: Columns, n: int) -> np.ndarray:
        out = np.zeros(n, dtype=np.int64)
        for j, compiled in enumerate(self._compiled):
            out |= np.left_shift(compiled(cols), j, dtype=np.int64)
        return out


def tree_table(kb: KnowledgeBase, conditions: ConditionSet) -> tuple[list[str], np.ndarray]:
    """(node paths, the classification node's index in them for every pattern; -1: none held).

    The paper's walk, done for all patterns at once: each node sees the patterns that reach
    it, sends those where its rule holds to its TRUE child and the rest to its FALSE child.
    Parents come before children in ``kb.nodes()``, so the deepest rule that held wins.
    """
    patterns = np.arange(1 << len(conditions.conditions))
    out = np.full(patterns.size, -1, dtype=np.int64)
    reach = {"": np.ones(patterns.size, dtype=bool)}
    paths: list[str] = []
    for i, (path, node) in enumerate(kb.nodes()):
        paths.append(path)
        here = reach.pop(path)
        held = here & ((patterns >> conditions.index[node.condition]) & 1).astype(bool)
        out[held] = i
        reach[path + "T"], reach[path + "F"] = held, here & ~held
    return paths, out


def action_table(kb: KnowledgeBase, conditions: ConditionSet, schema: EnvSchema) -> np.ndarray:
    """For every pattern, the action ``kb`` advises (-1: no advice), as int8."""
    paths, node = tree_table(kb, conditions)
    actions = [
        -1 if c == kb.no_advice else schema.action_of(c) for c in (kb.node_at(p).conclusion for p in paths)
    ]
    return np.append(np.array(actions, dtype=np.int8), np.int8(-1))[node]
