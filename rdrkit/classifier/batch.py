"""The one batch classifier: a tree over many cases at once, with NumPy, counting per rule.

``BatchClassifier(kb, features)`` classifies the rows of a float array (one column per
feature, Booleans 0/1) or a mapping of columns. It walks the tree as ``rdrkit.engine.classify``
does, but with a set of rows where the engine has one case: each rule gets the rows that reach
it, tests its condition on them (compiled once by ``compile_condition``), and hands the rows
where it held to its TRUE child and the rest to its FALSE child. So each row costs one test per
rule on its path, and the walk yields, beside each row's classification node, how many rows
each rule was evaluated on and fired on: the counts of ``rdrkit.engine.classify``'s traces.

``route`` is that walk over any per-rule tests; the agents' batch engine (``tree_table`` in
``rdrkit.agents.vectorised``) runs it over condition patterns rather than feature values.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from rdrkit.classifier.conditions import Categories, Test, always, compile_condition, never
from rdrkit.conditions import features_read, resolve_categories
from rdrkit.errors import MissingFeatureError, RdrValueError
from rdrkit.kb import FeatureSpec, KnowledgeBase

__all__ = ["Routing", "Step", "BatchClassifier", "route", "feature_columns"]

#: Rows classified together: large enough that NumPy's per-call cost is spread thin.
BLOCK = 1 << 17


@dataclass(frozen=True)
class Routing:
    """Where a batch of rows went: per row its classification node, per rule its counts.

    ``node[r]`` is the index (file order) of row ``r``'s classification node, -1 where no rule
    held; ``evaluated[i]`` and ``fired[i]`` count the rows rule ``i`` was tested on and held on.
    """

    node: np.ndarray
    evaluated: np.ndarray
    fired: np.ndarray

    @property
    def answered(self) -> np.ndarray:
        """Per rule, the rows it classified (it was the last rule on their path that held)."""
        return np.bincount(self.node[self.node >= 0], minlength=len(self.evaluated))


@dataclass(frozen=True)
class Step:
    """One rule of a routed tree: its test, the columns it reads, its children (-1: none)."""

    test: Test
    reads: tuple[str, ...]
    true: int
    false: int


Program = list[tuple[Test, tuple[str, ...], int, int]]


def route(steps: Sequence[Step], cols: Mapping[str, np.ndarray], n: int, block: int = BLOCK) -> Routing:
    """Walk ``n`` rows of ``cols`` through the tree ``steps`` (``steps[0]`` is the root)."""
    node = np.full(n, -1, dtype=np.int32)
    evaluated, fired = [0] * len(steps), [0] * len(steps)
    program = _program(steps)
    for start in range(0, n if steps else 0, block):
        here = {name: column[start : start + block] for name, column in cols.items()}
        _walk(program, here, node[start : start + block], evaluated, fired)
    return Routing(node, np.array(evaluated, dtype=np.int64), np.array(fired, dtype=np.int64))


def _program(steps: Sequence[Step]) -> Program:
    return [(s.test, s.reads, s.true, s.false) for s in steps]


def _walk(
    program: Program, here: Mapping[str, np.ndarray], res: np.ndarray, evaluated: list[int], fired: list[int]
) -> None:
    """Route one block: ``res[r]`` becomes row ``r``'s classification node; counts are added."""
    block = len(res)
    stack: list[tuple[int, np.ndarray | None]] = [(0, None)]  # None: all rows of the block
    while stack:
        i, rows = stack.pop()
        test, reads, true, false = program[i]
        size = block if rows is None else len(rows)
        evaluated[i] += size
        if test is always or test is never:
            if rows is None:
                rows = np.arange(size)
            hit, miss = (rows, None) if test is always else (rows[:0], rows)
        else:
            if rows is None:  # the block's first rule: its columns need no gathering
                held = test(here)
                rows = np.arange(size)
            elif len(reads) == 1:
                held = test({reads[0]: here[reads[0]].take(rows)})
            elif len(reads) == 2:
                a, b = reads
                held = test({a: here[a].take(rows), b: here[b].take(rows)})
            else:
                held = test({f: here[f].take(rows) for f in reads})
            hit = rows[held]
            miss = rows[~held] if false >= 0 and len(hit) < size else None
        n_hit = len(hit)
        fired[i] += n_hit
        if n_hit:
            res[hit] = i
            if true >= 0:
                stack.append((true, hit))
        if miss is not None and false >= 0 and len(miss):
            stack.append((false, miss))


def feature_columns(features: Sequence[FeatureSpec], values: np.ndarray) -> dict[str, np.ndarray]:
    """Each feature of ``values`` (rows of cases, one column per feature) as the rules see it.

    Numbers as float64 (so comparisons with a rule's numbers are exactly the one-case ones),
    Booleans as ``value >= 0.5``, which is how ``EnvSchema.case_from_observation`` reads them,
    and a category as its values' codes (compile the rules with its categories).
    """
    values = np.asarray(values, dtype=np.float64)
    return {f.name: values[:, i] >= 0.5 if f.type == "bool" else values[:, i] for i, f in enumerate(features)}


class BatchClassifier:
    """``kb`` compiled for classifying many cases at once; ``features`` orders array columns.

    ``paths`` are the tree's node paths and ``conclusions`` its conclusions (both in file
    order). ``route(data)`` gives a ``Routing``; ``node_index(X)`` the index in ``paths`` of
    each row's classification node, ``classify(X)`` the index in ``conclusions`` of its
    conclusion (both -1 where no rule held). A rule that reads a feature not in ``features``
    is refused here (``MissingFeatureError``).
    """

    def __init__(
        self,
        kb: KnowledgeBase,
        features: Sequence[str] | None = None,
        block: int = BLOCK,
        categories: Categories | None = None,
    ) -> None:
        from rdrkit.multiple import require_single

        require_single(kb, "the batch classifier")
        nodes = list(kb.nodes())
        # A category feature's column holds its values' codes (their positions): the header's
        # categories unless the caller's schema gives them.
        if categories is None:
            categories = {f.name: f.categories for f in kb.header.features if f.categories is not None}
        self.categories = categories
        if features is None:
            features = tuple(
                dict.fromkeys(
                    f
                    for _, node in nodes
                    for f in features_read(resolve_categories(node.condition, categories))
                )
            )
        self.features = tuple(features)
        if len(set(self.features)) != len(self.features):
            raise RdrValueError(f"features must be distinct: {self.features}")
        self.paths = tuple(p for p, _ in nodes)
        self.conclusions = kb.conclusions()
        self.block = block
        where = {p: i for i, p in enumerate(self.paths)}
        self.steps = tuple(
            Step(
                compile_condition(node.condition, self.features, categories),
                features_read(resolve_categories(node.condition, categories)),
                where.get(path + "T", -1),
                where.get(path + "F", -1),
            )
            for path, node in nodes
        )
        self._program = _program(self.steps)
        # The last entry answers for -1 (no rule held).
        self._conclusion_of = np.array(
            [self.conclusions.index(node.conclusion) for _, node in nodes] + [-1], dtype=np.int32
        )

    def route(self, data: np.ndarray | Mapping[str, np.ndarray]) -> Routing:
        """Classify the rows of ``data`` (an array ordered as ``features``, or named columns)."""
        if isinstance(data, Mapping):
            cols, n = self._columns(data)
            return route(self.steps, cols, n, self.block)
        X = self._array(data)
        node = np.full(len(X), -1, dtype=np.int32)
        evaluated, fired = [0] * len(self.steps), [0] * len(self.steps)
        program = self._program
        for start in range(0, len(X) if self.steps else 0, self.block):
            # One block's columns, contiguous: the rules' tests then read memory in order.
            block = np.ascontiguousarray(X[start : start + self.block].T)
            here = dict(zip(self.features, block, strict=True))
            _walk(program, here, node[start : start + self.block], evaluated, fired)
        return Routing(node, np.array(evaluated, dtype=np.int64), np.array(fired, dtype=np.int64))

    def node_index(self, X: np.ndarray | Mapping[str, np.ndarray]) -> np.ndarray:
        """Per row, the index in ``paths`` of the classification node (-1: no rule held)."""
        return self.route(X).node

    def classify(self, X: np.ndarray | Mapping[str, np.ndarray]) -> np.ndarray:
        """Per row, the index in ``conclusions`` of its conclusion (-1 where no rule held)."""
        return self._conclusion_of[self.node_index(X)]

    def _columns(self, data: Mapping[str, np.ndarray]) -> tuple[dict[str, np.ndarray], int]:
        for name in self.features:
            if name not in data:
                raise MissingFeatureError(name, tuple(data))
        cols = {name: np.asarray(data[name]) for name in self.features}
        sizes = {len(np.asarray(c)) for c in data.values()}
        if len(sizes) > 1:
            raise RdrValueError(f"the columns differ in length: {sorted(sizes)}")
        return cols, sizes.pop() if sizes else 0

    def _array(self, data: np.ndarray) -> np.ndarray:
        X = np.asarray(data, dtype=np.float64)
        if X.ndim != 2 or X.shape[1] != len(self.features):
            raise RdrValueError(
                f"expected an array of shape (n, {len(self.features)}) for features "
                f"{', '.join(self.features)}, got shape {X.shape}"
            )
        return X
