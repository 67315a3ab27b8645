"""Many cases of a ``@kind multiple`` tree at once (NumPy): which rules give each row a conclusion.

Each rule's condition is compiled once over the feature columns (``compile_condition``); then,
parents before children, a rule is *satisfied* on the rows where its parent is and its own
condition holds (the root: where it holds), and it *gives* its conclusion on the rows where it
is satisfied and none of its children is (a stopping rule gives none). That is
``rdrkit.multiple.classify_all`` row by row (docs/language.md, "Multiple classification"), and
tests/classifier/test_multiple_batch.py holds the two equal on random trees.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from rdrkit.classifier.conditions import Categories, compile_condition
from rdrkit.conditions import features_read, resolve_categories
from rdrkit.errors import RdrValueError
from rdrkit.kb import KnowledgeBase
from rdrkit.multiple import STOP, child_paths

__all__ = ["MultiBatchClassifier"]


class MultiBatchClassifier:
    """``kb`` (``@kind multiple``) compiled for batches of rows of ``features`` columns.

    ``paths`` are its rules' paths in file order; ``gives(X)`` is a (rows, rules) Boolean
    array, true where the rule gives its conclusion for the row; ``first(X)`` the index in
    ``paths`` of the first such rule of each row among ``eligible`` ones (-1: none).
    """

    def __init__(
        self, kb: KnowledgeBase, features: Sequence[str] | None = None, categories: Categories | None = None
    ) -> None:
        if not kb.header.multiple:
            raise RdrValueError(
                f"{kb.source} is not @kind multiple: rdrkit.classifier.BatchClassifier reads it"
            )
        nodes = list(kb.nodes())
        # A category feature's column holds its values' codes, as for the single-classification batch.
        if categories is None:
            categories = {f.name: f.categories for f in kb.header.features if f.categories is not None}
        if features is None:
            features = tuple(
                dict.fromkeys(
                    f for _, n in nodes for f in features_read(resolve_categories(n.condition, categories))
                )
            )
        self.features = tuple(features)
        self.paths = tuple(p for p, _ in nodes)
        self.conclusions = tuple(n.conclusion for _, n in nodes)
        where = {p: i for i, p in enumerate(self.paths)}
        self._tests = [compile_condition(n.condition, self.features, categories) for _, n in nodes]
        self._children = [[where[c] for c, _ in child_paths(p, n)] for p, n in nodes]
        # Parents come before their children in file order, except a next sibling's parent,
        # which is the same as the sibling before it: so one pass in file order settles all.
        self._parent = [-1] * len(nodes)
        for i, kids in enumerate(self._children):
            for k in kids:
                self._parent[k] = i
        self._stop = np.array([c == STOP for c in self.conclusions])

    def gives(self, X: Any) -> np.ndarray:
        rows = np.asarray(X, dtype=np.float64)
        cols = {name: rows[:, i] for i, name in enumerate(self.features)}
        n = len(rows)
        satisfied = np.zeros((n, len(self.paths)), dtype=bool)
        for i, test in enumerate(self._tests):
            held = np.broadcast_to(np.asarray(test(cols), dtype=bool), (n,))
            parent = self._parent[i]
            satisfied[:, i] = held if parent < 0 else held & satisfied[:, parent]
        out = satisfied.copy()
        for i, kids in enumerate(self._children):
            if kids:
                out[:, i] &= ~satisfied[:, kids].any(axis=1)
        out[:, self._stop] = False
        return out

    def first(self, X: Any, eligible: Sequence[bool] | None = None) -> np.ndarray:
        """The first rule (file order) giving each row a conclusion, among ``eligible`` rules."""
        g = self.gives(X)
        if eligible is not None:
            g &= np.asarray(eligible, dtype=bool)
        found = g.any(axis=1)
        return np.where(found, g.argmax(axis=1), -1)
