"""Authoring knowledge bases like code: tests, semantic diff, fitting from cases, pictures.

``rdrkit test``, ``rdrkit diff``, ``rdrkit fit`` and ``rdrkit show --format dot`` are thin
commands over this package. The ``Expert`` protocol (also ``rdrkit.Expert``) is how
``fit`` asks for rules: the automatic expert, the simulated users' adapters and a person
all answer the same ``Query``. Loaded lazily: the diff and test paths import no numpy.
"""

from __future__ import annotations

from rdrkit._lazy import lazy_exports

__all__ = [
    "Answer",
    "AutoExpert",
    "Change",
    "Expert",
    "FitReport",
    "LabelledCase",
    "Query",
    "TestOutcome",
    "expert_for",
    "fit",
    "parse_cases",
    "read_cases",
    "run_tests",
    "semantic_diff",
]

_LAZY = {
    "Answer": "rdrkit.authoring.expert",
    "AutoExpert": "rdrkit.authoring.expert",
    "Expert": "rdrkit.authoring.expert",
    "Query": "rdrkit.authoring.expert",
    "Change": "rdrkit.authoring.semdiff",
    "semantic_diff": "rdrkit.authoring.semdiff",
    "FitReport": "rdrkit.authoring.fit",
    "fit": "rdrkit.authoring.fit",
    "LabelledCase": "rdrkit.authoring.cases",
    "parse_cases": "rdrkit.authoring.cases",
    "read_cases": "rdrkit.authoring.cases",
    "TestOutcome": "rdrkit.authoring.testing",
    "run_tests": "rdrkit.authoring.testing",
    "expert_for": "rdrkit.authoring.simulated",
}

__getattr__, __dir__ = lazy_exports("rdrkit.authoring", globals(), _LAZY)
