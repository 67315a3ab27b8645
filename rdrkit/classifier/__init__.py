"""Compiled classification: the one condition compiler, one case fast, many cases at once.

``rdrkit.engine.classify`` is the reference (pure, with the trace); everything here gives
what it gives, built from the tree as data once, with no generated source:

- ``compile_condition`` (``conditions``): a condition as a function of feature columns;
- ``compile_kb`` / ``CompiledKB`` (``single``): one case at near hand-written speed;
- ``BatchClassifier`` / ``route`` (``batch``, NumPy): many cases, with per-rule counts;
- ``MultiBatchClassifier`` (``multiple``, NumPy): many cases of a ``@kind multiple`` tree.

Importing this package loads nothing; NumPy loads with the batch classifier only, so the
check and lint paths may use the rest.
"""

from __future__ import annotations

from rdrkit._lazy import lazy_exports

__all__ = [
    "compile_condition",
    "CompiledKB",
    "compile_kb",
    "BatchClassifier",
    "MultiBatchClassifier",
    "Routing",
    "route",
    "feature_columns",
]

_LAZY = {
    "compile_condition": "rdrkit.classifier.conditions",
    "CompiledKB": "rdrkit.classifier.single",
    "compile_kb": "rdrkit.classifier.single",
    "BatchClassifier": "rdrkit.classifier.batch",
    "MultiBatchClassifier": "rdrkit.classifier.multiple",
    "Routing": "rdrkit.classifier.batch",
    "route": "rdrkit.classifier.batch",
    "feature_columns": "rdrkit.classifier.batch",
}

__getattr__, __dir__ = lazy_exports("rdrkit.classifier", globals(), _LAZY)
