"""Lint ``.rdr`` knowledge bases: exact reasoning over rules, one rule per module, many formats.

The public surface is small and loaded on first use::

    from rdrkit.lint import lint_text, lint_file, RULES
    findings = lint_text(text, "kb.rdr", env_id="rdrkit/MountainCar-v0")

``rdrkit.lint.reasoning`` decides satisfiability, implication and witness cases exactly;
``rdrkit.lint.rules`` lists the rules; ``rdrkit.lint.output``/``rdrkit.lint.sarif`` render
findings; ``rdrkit.lint.coverage`` (used by ``validate --env``) is the only part that imports
gymnasium.
"""

from __future__ import annotations

from rdrkit._lazy import lazy_exports

__all__ = [
    "lint_text",
    "lint_file",
    "Finding",
    "Fix",
    "Edit",
    "Rule",
    "RULES",
    "rule_by",
    "LintConfig",
    "is_satisfiable",
    "implies",
    "witness",
]


_LAZY = {
    "lint_text": "rdrkit.lint.runner",
    "lint_file": "rdrkit.lint.runner",
    "Finding": "rdrkit.lint.finding",
    "Fix": "rdrkit.lint.finding",
    "Edit": "rdrkit.lint.finding",
    "Rule": "rdrkit.lint.rule",
    "RULES": "rdrkit.lint.rules",
    "rule_by": "rdrkit.lint.rules",
    "LintConfig": "rdrkit.lint.config",
    "is_satisfiable": "rdrkit.lint.reasoning",
    "implies": "rdrkit.lint.reasoning",
    "witness": "rdrkit.lint.reasoning",
}


__getattr__, __dir__ = lazy_exports("rdrkit.lint", globals(), _LAZY)
